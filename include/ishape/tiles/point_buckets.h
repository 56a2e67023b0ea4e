// include/ishape/tiles/point_buckets.h
#pragma once
#include <array>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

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

// The points in a fine grid of buckets (about `per_bucket` points each on average over the
// bounding box), each bucket with the tight box of its points, and a k-d tree over them: what the
// tiles' halo certification asks, "which points may lie in this ball, which are nearest, which
// is the best beyond this plane?", answered conservatively without scanning every point.
class PointBuckets {
 public:
  PointBuckets(std::span<const Point3> points, double per_bucket = 16);
  ~PointBuckets();
  PointBuckets(const PointBuckets&) = delete;
  PointBuckets& operator=(const PointBuckets&) = delete;

  const Box3& box() const { return box_; }
  // The k points nearest to `center`, nearest first (ties by id), into ids and squared
  // distances, leaving out the points inside `skip` (closed) when given; returns how many (fewer
  // than k only when there are fewer such points). A k-d tree whose nodes keep the tight box of
  // their points, so a tile skips the whole part of it that lies in its halo box (points it
  // holds) instead of visiting them one by one. Thread-safe: tiles ask it concurrently.
  std::size_t nearest(const std::array<double, 3>& center, std::size_t k, VertexId* ids, double* d2,
                      const Box3* skip = nullptr) const;
  // The k points nearest to `center` at squared distance at most r2 that accept(id) takes,
  // outside `skip` (closed) when given, nearest first (ties by id); returns how many. accept is
  // asked only of points that may still be among them, nearest first as far as the k-d tree's
  // order allows: one search where a growing k-nearest query would start again.
  template <class F>
  std::size_t nearest_accepted(const std::array<double, 3>& center, double r2, std::size_t k, VertexId* ids, double* d2,
                               F&& accept, const Box3* skip = nullptr) const {
    return nearest_accepted_impl(center, r2, k, ids, d2, &call<std::remove_reference_t<F>>, &accept, skip);
  }
  // Calls f(id) for every point inside `b` (closed).
  template <class F>
  void for_each_in(const Box3& b, F&& f) const;

  // A branch-and-bound search of the same k-d tree, for queries whose value is not a distance
  // (the point a hull facet's global neighbour would be). A node is entered unless bound(its
  // tight box) is +∞ or exceeds limit() (so a NaN enters it), the child of smaller bound first;
  // visit(id, point) is called for the points of entered leaves outside `skip`, and returning true
  // ends the search. bound must not exceed the value of any point in the box that may count, and
  // +∞ leaves the box out. While limit() is +∞ nothing but such boxes is left out.
  struct Search {
    virtual double bound(const Box3& box) const = 0;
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
      double bound(const Box3& box) const override { return b(box); }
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
  static bool call(void* f, VertexId id) { return (*static_cast<F*>(f))(id); }
  std::size_t nearest_accepted_impl(const std::array<double, 3>& center, double r2, std::size_t k, VertexId* ids,
                                    double* d2, bool (*accept)(void*, VertexId), void* f, const Box3* skip) const;
  std::array<int, 3> cell_of(const std::array<double, 3>& p) const;
  std::size_t bucket_index(int i, int j, int k) const { return (std::size_t(i) * dims_[1] + j) * dims_[2] + k; }

  std::span<const Point3> points_;
  Box3 box_;
  std::array<int, 3> dims_{1, 1, 1};
  std::array<double, 3> step_{};
  std::vector<std::uint32_t> begin_;  // CSR over buckets
  std::vector<VertexId> ids_;
  std::vector<Box3> tight_;            // per bucket (empty buckets: lo > hi)
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

// A k-d tree (nanoflann) over some of the points, for nearest-point queries among them alone
// (a tile's point spacing, for its first halo).
class PointSubsetTree {
 public:
  PointSubsetTree(std::span<const Point3> points, std::vector<VertexId> ids);
  ~PointSubsetTree();
  PointSubsetTree(const PointSubsetTree&) = delete;
  PointSubsetTree& operator=(const PointSubsetTree&) = delete;
  // As PointBuckets::nearest, among the subset (ids are the points' own ids).
  std::size_t nearest(const std::array<double, 3>& center, std::size_t k, VertexId* ids, double* d2) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

template <class F>
void PointBuckets::for_each_in(const Box3& b, F&& f) const {
  const auto lo = cell_of(b.lo), hi = cell_of(b.hi);
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const std::size_t q = bucket_index(i, j, k);
        for (std::uint32_t s = begin_[q]; s < begin_[q + 1]; ++s)
          if (b.contains(points_[ids_[s]])) f(ids_[s]);
      }
}

}  // namespace ishape
