// include/ishape/tiles/point_index.h
#pragma once
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "ishape/core/point_stream.h"
#include "ishape/core/types.h"

namespace ishape {

// An axis-aligned box.
struct Box3 {
  std::array<double, 3> lo{}, hi{};
  bool contains(const Box3& b) const {
    for (int k = 0; k < 3; ++k)
      if (b.lo[k] < lo[k] || b.hi[k] > hi[k]) return false;
    return true;
  }
  bool contains(const Point3& p) const {
    return p.x >= lo[0] && p.x <= hi[0] && p.y >= lo[1] && p.y <= hi[1] && p.z >= lo[2] && p.z <= hi[2];
  }
  Box3 grown(double h) const {
    Box3 b = *this;
    for (int k = 0; k < 3; ++k) b.lo[k] -= h, b.hi[k] += h;
    return b;
  }
  double diagonal() const;
};
Box3 bounding_box(std::span<const Point3> points);
Box3 bounding_box(const PointStream& points);  // one pass

// A k-d tree over the points whose nodes keep the tight box of their points: what the tiles'
// halo certification asks, "which points lie in this box, which may lie in this ball, which are
// nearest, which is the best beyond this plane?", answered conservatively without scanning every
// point. It keeps its own copy of the points in its leaves' order (41-46 bytes a point: 32 for the
// copy, 136-byte nodes, one per 10-15 points).
class PointIndex {
 public:
  explicit PointIndex(std::span<const Point3> points);
  // The same queries, with the same answers, over a forest: one such k-d tree per group of
  // points (a tile's own points, which must stay alive while the index is built), under a tree of
  // the groups' tight boxes. The trees keep their nodes and ids; their copies of the points are
  // gathered a page (a subtree of at most 2 048 points) at a time when a query first reaches it,
  // and the least recently used pages are dropped when those in memory exceed cache_bytes (0:
  // never). So the index holds about 16 bytes a point and the pages near the tiles in flight,
  // instead of 41-46 bytes a point (docs/tiles.md, session 21). Each point in at most one group.
  PointIndex(std::span<const Point3> points, std::span<const std::span<const VertexId>> groups,
             std::size_t cache_bytes);
  // The same forest without the whole input: read_group(g, out) gives group g's points in the
  // order of its ids (called once per group, from several threads), and the pages are read from a
  // file of them in the trees' order, created in `page_dir` (empty: /tmp) and unlinked at once, so
  // it goes with the index however the process ends (24 bytes a point on disk). OutputError
  // when that file cannot be written or read.
  using GroupReader = std::function<void(std::size_t group, std::span<Point3> out)>;
  PointIndex(std::span<const std::span<const VertexId>> groups, const GroupReader& read_group,
             std::size_t cache_bytes, const std::string& page_dir);
  // A forest's group g: its points in the order of its ids (ascending), into `out`.
  void group_points(std::size_t group, std::span<Point3> out) const;
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  const Box3& box() const { return box_; }
  // A forest's pages: gathered (a page again after a drop counts again), the points in them,
  // the most bytes of pages in memory at once, and the bytes held besides them (the trees' nodes
  // and ids); all zero for one tree.
  struct CacheStats {
    std::size_t pages_gathered = 0, points_gathered = 0, peak_bytes = 0, resident_bytes = 0;
  };
  CacheStats cache_stats() const;
  // The k points nearest to `center`, nearest first (ties by id), into ids and squared
  // distances, leaving out the points inside `skip` (closed) when given; returns how many (fewer
  // than k only when there are fewer such points). A k-d tree whose nodes keep the tight box of
  // their points, so a tile skips the whole part of it that lies in its halo box (points it
  // holds) instead of visiting them one by one. Thread-safe: tiles ask it concurrently.
  std::size_t nearest(const std::array<double, 3>& center, std::size_t k, VertexId* ids, double* d2,
                      const Box3* skip = nullptr) const;
  // The k points nearest to `center` at squared distance at most r2 that accept(id) (or
  // accept(id, point)) takes, outside `skip` (closed) when given, nearest first (ties by id), with
  // their points into `points` when given; returns how many. accept is asked only of points that
  // may still be among them, nearest first as far as the k-d tree's order allows: one search where
  // a growing k-nearest query would start again.
  template <class F>
  std::size_t nearest_accepted(const std::array<double, 3>& center, double r2, std::size_t k, VertexId* ids, double* d2,
                               F&& accept, const Box3* skip = nullptr, Point3* points = nullptr) const {
    return nearest_accepted_impl(center, r2, k, ids, d2, points, &call<std::remove_reference_t<F>>, &accept, skip);
  }
  // Calls f(id) (or f(id, point)) for every point inside `b` (closed), in the tree's order.
  template <class F>
  void for_each_in(const Box3& b, F&& f) const;

  // A branch-and-bound search of the same k-d tree, for queries whose value is not a distance
  // (the point a hull facet's global neighbour would be). A node is entered unless bound(its
  // tight box) is +∞ or exceeds limit() (so a NaN enters it), the child of smaller bound first;
  // visit(id, point) is called for the points of entered leaves outside `skip`, and returning true
  // ends the search. bound must not exceed the value of any point in the box that may count, and
  // +∞ leaves the box out. While limit() is +∞ nothing but such boxes is left out.
  //
  // A node of at most a few thousand points also has a slab lo <= n·x <= hi holding them (n a
  // unit vector across their least spread, to a float's precision; no slab: lo = −∞, hi = +∞);
  // bound(box, n, lo, hi) is asked with it, and by default ignores it. A Bound callable with
  // (box, n, lo, hi) gets it.
  struct Search {
    virtual double bound(const Box3& box) const = 0;
    virtual double bound(const Box3& box, const std::array<double, 3>& n, double lo, double hi) const {
      (void)n, (void)lo, (void)hi;
      return bound(box);
    }
    virtual double limit() const = 0;
    virtual bool visit(VertexId id, const Point3& p) = 0;

   protected:
    ~Search() = default;
  };
  void search(Search& s, const Box3* skip = nullptr) const;
  template <class Bound, class Limit, class Visit>
  void search(Bound&& bound, Limit&& limit, Visit&& visit, const Box3* skip = nullptr) const {
    struct Of final : Search {
      Bound& b;
      Limit& l;
      Visit& v;
      Of(Bound& b, Limit& l, Visit& v) : b(b), l(l), v(v) {}
      double bound(const Box3& box) const override {
        if constexpr (std::is_invocable_v<Bound&, const Box3&>)
          return b(box);
        else
          return b(box, std::array<double, 3>{0, 0, 0}, -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity());
      }
      double bound(const Box3& box, const std::array<double, 3>& n, double lo, double hi) const override {
        if constexpr (std::is_invocable_v<Bound&, const Box3&, const std::array<double, 3>&, double, double>)
          return b(box, n, lo, hi);
        else
          return b(box);
      }
      double limit() const override { return l(); }
      bool visit(VertexId id, const Point3& p) override { return v(id, p); }
    } s(bound, limit, visit);
    search(s, skip);
  }

  // Squared distance from c to the box (0 inside), and the largest and smallest n·(x − a) over it.
  static double box_distance2(const Box3& b, const std::array<double, 3>& c);
  static double max_plane_value(const Box3& b, const std::array<double, 3>& a, const std::array<double, 3>& n);
  static double min_plane_value(const Box3& b, const std::array<double, 3>& a, const std::array<double, 3>& n);

 private:
  template <class F>
  static bool call(void* f, VertexId id, const Point3& p) {
    if constexpr (std::is_invocable_v<F&, VertexId, const Point3&>)
      return (*static_cast<F*>(f))(id, p);
    else
      return (*static_cast<F*>(f))(id);
  }
  std::size_t nearest_accepted_impl(const std::array<double, 3>& center, double r2, std::size_t k, VertexId* ids,
                                    double* d2, Point3* points, bool (*accept)(void*, VertexId, const Point3&), void* f,
                                    const Box3* skip) const;

  Box3 box_;
  struct Tree;
  std::unique_ptr<Tree> tree_;
  struct Forest;
  std::unique_ptr<Forest> forest_;
};

// A k-d tree (nanoflann) over some of the points, for nearest-point queries among them alone
// (a tile's point spacing, for its first halo).
class PointSubsetTree {
 public:
  PointSubsetTree(std::span<const Point3> points, std::vector<VertexId> ids);
  ~PointSubsetTree();
  PointSubsetTree(const PointSubsetTree&) = delete;
  PointSubsetTree& operator=(const PointSubsetTree&) = delete;
  // As PointIndex::nearest, among the subset (ids are the points' own ids).
  std::size_t nearest(const std::array<double, 3>& center, std::size_t k, VertexId* ids, double* d2) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

template <class F>
void PointIndex::for_each_in(const Box3& b, F&& f) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  search([&](const Box3& box) {  // 0 where the boxes meet, +∞ (left out) elsewhere
        for (int k = 0; k < 3; ++k)
          if (box.hi[k] < b.lo[k] || box.lo[k] > b.hi[k]) return inf;
        return 0.0;
      },
      [] { return inf; },
      [&](VertexId id, const Point3& p) {
        if (!b.contains(p)) return false;
        if constexpr (std::is_invocable_v<F&, VertexId, const Point3&>)
          f(id, p);
        else
          f(id);
        return false;
      });
}

}  // namespace ishape
