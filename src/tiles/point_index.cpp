#include "ishape/tiles/point_index.h"

#include <nanoflann.hpp>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "ishape/core/scratch_file.h"

namespace ishape {

double Box3::diagonal() const {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  return std::sqrt(s);
}

Box3 bounding_box(std::span<const Point3> points) {
  Box3 b;
  const double inf = std::numeric_limits<double>::infinity();
  b.lo = {inf, inf, inf};
  b.hi = {-inf, -inf, -inf};
  for (const Point3& p : points) {
    const double c[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], c[k]), b.hi[k] = std::max(b.hi[k], c[k]);
  }
  return b;
}

Box3 bounding_box(const PointStream& points) {
  if (!points.resident.empty() || points.count == 0) return bounding_box(points.resident);
  const double inf = std::numeric_limits<double>::infinity();
  Box3 b{{inf, inf, inf}, {-inf, -inf, -inf}};
  points.for_each_block([&](VertexId, std::span<const Point3> block) {
    const Box3 c = bounding_box(block);
    for (int k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], c.lo[k]), b.hi[k] = std::max(b.hi[k], c.hi[k]);
  });
  return b;
}

namespace {
struct SubsetCloud {  // nanoflann's dataset interface over a list of point ids
  std::span<const Point3> points;
  std::vector<VertexId> ids;
  std::size_t kdtree_get_point_count() const { return ids.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t k) const {
    const Point3& p = points[ids[i]];
    return k == 0 ? p.x : k == 1 ? p.y : p.z;
  }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using SubsetKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SubsetCloud>, SubsetCloud, 3, VertexId>;
}  // namespace

// The k-d tree over all points: nodes in preorder (the left child follows its parent), each with
// the tight box of its points, split at the median of the box's widest axis down to leaves of at
// most 32 points (16 was no faster and has twice the nodes). The tree keeps its own copy of the points in leaf order, with their ids: at
// 2·10^7 points, reading them through their ids from the caller's (lexicographic) array missed
// the cache at nearly every point and made a tile's ball searches twice as slow (docs/tiles.md).
// The node layout depends on the number of points alone, so both halves of a node are built in
// parallel into their own ranges of nodes and the tree is the same for any number of threads.
struct PointIndex::Tree {
  static constexpr std::uint32_t kLeafSize = 32;
  struct Node {
    Box3 box;
    // The slab lo <= n·x <= hi (n a unit vector) that holds the node's points, n across the
    // points' least spread: on a surface sample, a thin slab along the surface where the box
    // is a cube around it (none, lo = -inf, above kSlabPoints points).
    double lo, hi;
    // With the slab, the points' extents along u across n (their widest spread) and v = n × u
    // (computed again when needed, the same doubles): the three bound a plate, whose distance
    // bounds a ball's far better than the box's where the ball nearly touches a sampled surface
    // (none: ulo = +inf). On 2·10^6 elephant samples a tile's ball searches entered 8× fewer
    // leaves and half the nodes (docs/tiles.md, session 19).
    double ulo, uhi, vlo, vhi;
    // The directions in floats (a node is 136 bytes, not 160): nearly unit and orthogonal,
    // which the bounds allow for; lo, hi and the extents are those of the floats' values.
    std::array<float, 3> n, u;
    std::uint32_t begin, end;  // range in entries
    std::uint32_t right;       // index of the right child; 0 for a leaf
  };
  static constexpr std::uint32_t kSlabPoints = 4096;
  struct Entry {
    Point3 p;
    VertexId id;
  };
  std::vector<Node> nodes;
  std::vector<Entry> entries;  // empty in a forest: its pages hold them
  // In a forest: the ids in leaf order, the first entry of each page (a subtree of at most
  // kPagePoints points whose parent has more, in preorder, so ascending), and the forest.
  static constexpr std::uint32_t kPagePoints = 2048;
  std::vector<VertexId> ids;
  std::vector<std::uint32_t> page_begin;
  Forest* forest = nullptr;
  std::uint32_t first_page = 0;  // the forest's index of its first page
  std::uint64_t file_offset = 0;  // where its points are in the forest's page file, in leaf order
  // Entries [begin, …) of the page a query is in: data[i − begin] is entry i (none above pages).
  struct Page {
    const Entry* data = nullptr;
    std::uint32_t begin = 0;
  };

  explicit Tree(std::span<const Point3> points) {
    entries.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) entries[i] = {points[i], VertexId(i)};
    build_nodes();
  }
  // Over the points of `ids` only: `points` are all the points, or (own_points) those of `ids`.
  Tree(std::span<const Point3> points, std::span<const VertexId> ids, bool own_points) {
    entries.resize(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) entries[i] = {points[own_points ? i : ids[i]], ids[i]};
    build_nodes();
  }
  void build_nodes() {
    if (entries.empty()) return;
    nodes.resize(node_count(std::uint32_t(entries.size())));
    build(0, 0, std::uint32_t(entries.size()));
  }
  std::size_t bytes() const {
    return entries.size() * sizeof(Entry) + nodes.size() * sizeof(Node) + ids.size() * sizeof(VertexId) +
           page_begin.size() * sizeof(std::uint32_t);
  }
  // Keeps the nodes and the ids in leaf order, and drops the entries: a forest's pages gather
  // them again from the points, or read them from its page file (Forest::page).
  void to_pages(Forest* f, std::uint32_t first) {
    forest = f, first_page = first;
    ids.resize(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) ids[i] = entries[i].id;
    std::vector<Entry>().swap(entries);
    if (!nodes.empty()) collect_pages(0);
  }
  void collect_pages(std::uint32_t at) {
    const Node& node = nodes[at];
    if (node.end - node.begin <= kPagePoints) {
      page_begin.push_back(node.begin);
      return;
    }
    collect_pages(at + 1), collect_pages(node.right);
  }
  // The page of a page root (a node of at most kPagePoints below one of more).
  std::uint32_t page_of(const Node& root) const {
    return std::uint32_t(std::lower_bound(page_begin.begin(), page_begin.end(), root.begin) - page_begin.begin());
  }
  std::uint32_t page_end(std::uint32_t page) const {
    return page + 1 < page_begin.size() ? page_begin[page + 1] : std::uint32_t(ids.size());
  }

  // Nodes of the subtree over m points.
  static std::uint32_t node_count(std::uint32_t m) {
    return m <= kLeafSize ? 1 : 1 + node_count(m / 2) + node_count(m - m / 2);
  }

  void build(std::uint32_t at, std::uint32_t b, std::uint32_t e) {
    const double inf = std::numeric_limits<double>::infinity();
    nodes[at] = {bounding_box_of(b, e), -inf, inf, inf, -inf, inf, -inf, {0, 0, 0}, {0, 0, 0}, b, e, 0};
    static_assert(sizeof(Node) == 136);
    if (e - b <= kSlabPoints) set_slab(nodes[at]);
    if (e - b <= kLeafSize) return;
    const Box3& box = nodes[at].box;
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (box.hi[k] - box.lo[k] > box.hi[axis] - box.lo[axis]) axis = k;
    const std::uint32_t mid = b + (e - b) / 2;
    auto coord = [axis](const Entry& x) { return axis == 0 ? x.p.x : axis == 1 ? x.p.y : x.p.z; };
    std::nth_element(entries.begin() + b, entries.begin() + mid, entries.begin() + e,
                     [&](const Entry& u, const Entry& v) {
                       const double cu = coord(u), cv = coord(v);
                       return cu < cv || (cu == cv && u.id < v.id);
                     });
    const std::uint32_t right = at + 1 + node_count(mid - b);
    nodes[at].right = right;
    if (e - b > (1u << 16))
      tbb::parallel_invoke([&] { build(at + 1, b, mid); }, [&] { build(right, mid, e); });
    else
      build(at + 1, b, mid), build(right, mid, e);
  }

  Box3 bounding_box_of(std::uint32_t b, std::uint32_t e) const {
    const double inf = std::numeric_limits<double>::infinity();
    Box3 box{{inf, inf, inf}, {-inf, -inf, -inf}};
    for (std::uint32_t i = b; i < e; ++i) {
      const Point3& p = entries[i].p;
      box.lo[0] = std::min(box.lo[0], p.x), box.hi[0] = std::max(box.hi[0], p.x);
      box.lo[1] = std::min(box.lo[1], p.y), box.hi[1] = std::max(box.hi[1], p.y);
      box.lo[2] = std::min(box.lo[2], p.z), box.hi[2] = std::max(box.hi[2], p.z);
    }
    return box;
  }

  // The node's slab across the direction of its points' least variance (the eigenvector of the
  // covariance's least eigenvalue, in closed form). Any unit n would be correct: lo and hi are
  // the points' own least and largest n·x, widened by far more than their rounding error.
  void set_slab(Node& node) const {
    const std::uint32_t b = node.begin, e = node.end;
    double m[3] = {0, 0, 0};
    for (std::uint32_t i = b; i < e; ++i) m[0] += entries[i].p.x, m[1] += entries[i].p.y, m[2] += entries[i].p.z;
    for (double& x : m) x /= double(e - b);
    double c00 = 0, c11 = 0, c22 = 0, c01 = 0, c12 = 0, c02 = 0;
    for (std::uint32_t i = b; i < e; ++i) {
      const double x = entries[i].p.x - m[0], y = entries[i].p.y - m[1], z = entries[i].p.z - m[2];
      c00 += x * x, c11 += y * y, c22 += z * z, c01 += x * y, c12 += y * z, c02 += x * z;
    }
    const double off = c01 * c01 + c12 * c12 + c02 * c02, q = (c00 + c11 + c22) / 3;
    const double p2 = (c00 - q) * (c00 - q) + (c11 - q) * (c11 - q) + (c22 - q) * (c22 - q) + 2 * off;
    const double p = std::sqrt(p2 / 6);
    if (!(p > 0)) return;  // one point, or no direction of least spread: no slab
    const double b00 = (c00 - q) / p, b11 = (c11 - q) / p, b22 = (c22 - q) / p, b01 = c01 / p, b12 = c12 / p,
                 b02 = c02 / p;
    const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
    const double phi = std::acos(std::clamp(det / 2, -1.0, 1.0)) / 3;
    const double least = q + 2 * p * std::cos(phi + 2.0943951023931957);  // + 2π/3
    const double most = q + 2 * p * std::cos(phi);
    // A unit eigenvector of the covariance for eigenvalue l (the largest cross product of the
    // rows of C − l I), or zeros.
    auto eigenvector = [&](double l) {
      const std::array<double, 3> r0{c00 - l, c01, c02}, r1{c01, c11 - l, c12}, r2{c02, c12, c22 - l};
      std::array<double, 3> n = cross(r0, r1);
      for (const auto& w : {cross(r0, r2), cross(r1, r2)})
        if (norm2(w) > norm2(n)) n = w;
      const double len = std::sqrt(norm2(n));
      if (!(len > 0) || !std::isfinite(len)) return std::array<double, 3>{0, 0, 0};
      for (double& x : n) x /= len;
      return n;
    };
    const std::array<double, 3> n0 = eigenvector(least);
    if (norm2(n0) == 0) return;
    // u across n along the widest spread (any unit u across n would be correct).
    std::array<double, 3> u0 = eigenvector(most);
    const double un = u0[0] * n0[0] + u0[1] * n0[1] + u0[2] * n0[2];
    for (int k = 0; k < 3; ++k) u0[k] -= un * n0[k];
    if (!(norm2(u0) > 0.25))
      u0 = cross(n0, std::fabs(n0[0]) < 0.6 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0});
    const double ul = std::sqrt(norm2(u0));
    for (double& x : u0) x /= ul;
    for (int k = 0; k < 3; ++k) node.n[k] = float(n0[k]), node.u[k] = float(u0[k]);
    const std::array<double, 3> n = widen(node.n), u = widen(node.u), v = cross(n, u);
    const double inf = std::numeric_limits<double>::infinity();
    double lo = inf, hi = -inf, ulo = inf, uhi = -inf, vlo = inf, vhi = -inf, extent = 0;
    for (std::uint32_t i = b; i < e; ++i) {
      const Point3& x = entries[i].p;
      const double t = n[0] * x.x + n[1] * x.y + n[2] * x.z;
      const double tu = u[0] * x.x + u[1] * x.y + u[2] * x.z, tv = v[0] * x.x + v[1] * x.y + v[2] * x.z;
      lo = std::min(lo, t), hi = std::max(hi, t);
      ulo = std::min(ulo, tu), uhi = std::max(uhi, tu), vlo = std::min(vlo, tv), vhi = std::max(vhi, tv);
      extent = std::max({extent, std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
    }
    const double margin = 1e-12 * extent + 1e-300;  // rounding of n·x is below 1e-15 × extent
    node.lo = lo - margin, node.hi = hi + margin;
    node.ulo = ulo - margin, node.uhi = uhi + margin, node.vlo = vlo - margin, node.vhi = vhi + margin;
  }
  static std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static double norm2(const std::array<double, 3>& a) { return a[0] * a[0] + a[1] * a[1] + a[2] * a[2]; }
  static std::array<double, 3> widen(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

  // A lower bound of the squared distance from c to the node's points: to its box, and to its
  // slab, less the rounding of n·c (c_max: c's largest coordinate magnitude) and n's length.
  // With a plate, the squared distance to it. The frame (n, u, v) is orthonormal up to the
  // floats' rounding (below 10^-7 in each product), so the squared gaps along its axes sum to at
  // most |x − c|² (1 + 10^-6) for any x in it, and one gap squared to at most that too.
  // Past `limit` it may return any value above limit (the caller only compares).
  static inline __attribute__((always_inline)) double lower_bound2(const Node& node, const std::array<double, 3>& c,
                                                                  double c_max, double limit) {
    const double box = PointIndex::box_distance2(node.box, c);
    if (box > limit) return box;
    auto gap = [&](const std::array<double, 3>& a, double lo, double hi) {
      const double t = a[0] * c[0] + a[1] * c[1] + a[2] * c[2];
      const double g = std::max(lo - t, t - hi) - 1e-12 * c_max;
      return g > 0 ? g * g : 0.0;
    };
    const std::array<double, 3> n = widen(node.n);
    const double across = gap(n, node.lo, node.hi), slab = across * (1 - 1e-5);
    if (!(node.ulo <= node.uhi) || slab > limit) return std::max(box, slab);
    const std::array<double, 3> u = widen(node.u);
    const double plate = (across + gap(u, node.ulo, node.uhi) + gap(cross(n, u), node.vlo, node.vhi)) * (1 - 1e-5);
    return std::max(box, plate);
  }

  static double distance2(const Point3& p, const std::array<double, 3>& c) {
    const double dx = p.x - c[0], dy = p.y - c[1], dz = p.z - c[2];
    return dx * dx + dy * dy + dz * dz;
  }

  // The k best so far, sorted by (squared distance, id).
  struct Best {
    std::size_t k, size = 0;
    VertexId* ids;
    double* d2;
    Point3* points;  // or none
    double worst() const { return size < k ? std::numeric_limits<double>::infinity() : d2[size - 1]; }
    void offer(double d, VertexId id, const Point3& p) {
      if (size == k && (d > d2[size - 1] || (d == d2[size - 1] && id > ids[size - 1]))) return;
      std::size_t i = size < k ? size++ : size - 1;
      for (; i > 0 && (d2[i - 1] > d || (d2[i - 1] == d && ids[i - 1] > id)); --i) {
        d2[i] = d2[i - 1], ids[i] = ids[i - 1];
        if (points) points[i] = points[i - 1];
      }
      d2[i] = d, ids[i] = id;
      if (points) points[i] = p;
    }
  };

  // The k nearest among the points within r2 that accept takes (asked only of points that could
  // still enter the k best).
  // What a nearest_accepted query keeps fixed while it descends: one reference for the
  // recursion instead of nine arguments, some of which went through the stack (session 27: a
  // sixth of this function's samples were its entry).
  struct NearQuery {
    const std::array<double, 3>& c;
    double c_max, r2;
    Best& best;
    bool (*accept)(void*, VertexId, const Point3&);
    void* f;
    const Box3* skip;
  };
  void nearest_accepted(const NearQuery& q, std::uint32_t at, Page page) const {
    const Node& node = nodes[at];
    if (q.skip && q.skip->contains(node.box)) return;
    std::shared_ptr<const std::vector<Entry>> entered;  // the page, while the query is in it
    if (!page.data && node.end - node.begin <= kPagePoints) entered = enter_page(node, page);
    if (node.right == 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const Entry& x = page.data[i - page.begin];
        const double d = distance2(x.p, q.c);
        if (d <= q.r2 && d <= q.best.worst() && !(q.skip && q.skip->contains(x.p)) && q.accept(q.f, x.id, x.p))
          q.best.offer(d, x.id, x.p);
      }
      return;
    }
    const std::uint32_t a = at + 1, b = node.right;
    const double limit = std::min(q.r2, q.best.worst());
    const double da = lower_bound2(nodes[a], q.c, q.c_max, limit), db = lower_bound2(nodes[b], q.c, q.c_max, limit);
    const std::uint32_t first = da <= db ? a : b, second = da <= db ? b : a;
    const double d_first = std::min(da, db), d_second = std::max(da, db);
    if (d_first <= q.r2 && d_first <= q.best.worst()) nearest_accepted(q, first, page);
    if (d_second <= q.r2 && d_second <= q.best.worst()) nearest_accepted(q, second, page);
  }
  inline std::shared_ptr<const std::vector<Entry>> enter_page(const Node& root, Page& page) const;

  // Whether a node with this bound is entered now: unless the bound leaves it out, so a NaN (a
  // degenerate query's arithmetic) enters it.
  static bool enter(double bound, const Search& s) {
    return !(bound == std::numeric_limits<double>::infinity() || bound > s.limit());
  }

  bool search(std::uint32_t at, Search& s, const Box3* skip, Page page) const {  // true: ended
    const Node& node = nodes[at];
    if (skip && skip->contains(node.box)) return false;
    std::shared_ptr<const std::vector<Entry>> entered;
    if (!page.data && node.end - node.begin <= kPagePoints) entered = enter_page(node, page);
    if (node.right == 0) {
      for (std::uint32_t i = node.begin; i < node.end; ++i) {
        const Entry& x = page.data[i - page.begin];
        if (!(skip && skip->contains(x.p)) && s.visit(x.id, x.p)) return true;
      }
      return false;
    }
    std::uint32_t first = at + 1, second = node.right;
    auto bound = [&](const Node& n) { return s.bound(n.box, widen(n.n), n.lo, n.hi); };
    double b_first = bound(nodes[first]), b_second = bound(nodes[second]);
    if (b_second < b_first) std::swap(first, second), std::swap(b_first, b_second);
    if (enter(b_first, s) && search(first, s, skip, page)) return true;  // the limit may fall meanwhile
    return enter(b_second, s) && search(second, s, skip, page);
  }
};

// The forest: a k-d tree per group (a tile's own points) under a tree of the groups' tight boxes,
// in preorder like the trees' nodes. A query walks the groups' tree as it walks a k-d tree's
// upper nodes and, in a group, that group's tree, with the same bounds and the same k best, so it
// answers as one tree over all points would (a search may visit points in another order). The
// trees keep their nodes and ids (about 16 bytes a point); the copies of the points, 32 bytes a
// point, are gathered a page at a time (a subtree of at most 2 048 points) when a query first
// reaches one of its leaves, and dropped least recently used first past the cache's bytes.
struct PointIndex::Forest {
  struct Group {  // a node of the groups' tree
    Box3 box;
    std::uint32_t right = 0;     // the right child; 0 for a leaf (one group)
    std::uint32_t group = 0;     // for a leaf
  };
  struct Slot {  // one page's entries, when gathered
    std::atomic<std::shared_ptr<const std::vector<Tree::Entry>>> entries;
    std::atomic<std::uint64_t> last_use = 0;
    std::mutex gathering;
  };
  std::span<const Point3> points;            // what pages are gathered from, or
  ScratchFile file;                          // what they are read from
  std::vector<std::unique_ptr<Tree>> trees;  // per group
  std::vector<Group> nodes;
  std::unique_ptr<Slot[]> slots;  // per page of all trees
  std::size_t pages = 0;
  std::size_t resident = 0;  // the trees' nodes and ids, and the slots
  std::size_t cache_bytes;
  std::atomic<std::uint64_t> clock = 0;  // ticks at each gathering
  std::atomic<std::size_t> in_memory = 0, peak = 0, gathered = 0, points_gathered = 0;
  std::mutex dropping;

  Forest(std::span<const Point3> points, std::span<const std::span<const VertexId>> groups, std::size_t cache_bytes)
      : points(points), trees(groups.size()), cache_bytes(cache_bytes) {
    tbb::parallel_for(std::size_t(0), groups.size(), [&](std::size_t i) {
      trees[i] = std::make_unique<Tree>(points, groups[i], false);
      trees[i]->to_pages(this, 0);
    });
    finish();
  }
  // Each group's points from read_group; each tree writes them, in its leaf order, to a page
  // file in `dir`, which the pages are read from.
  Forest(std::span<const std::span<const VertexId>> groups, const PointIndex::GroupReader& read_group,
         std::size_t cache_bytes, const std::string& dir)
      : file(dir, "the points' page file"), trees(groups.size()), cache_bytes(cache_bytes) {
    std::vector<std::uint64_t> offset(groups.size() + 1, 0);
    for (std::size_t i = 0; i < groups.size(); ++i) offset[i + 1] = offset[i] + groups[i].size() * sizeof(Point3);
    tbb::parallel_for(std::size_t(0), groups.size(), [&](std::size_t i) {
      std::vector<Point3> p(groups[i].size());
      read_group(i, p);
      trees[i] = std::make_unique<Tree>(p, groups[i], true);
      for (std::size_t k = 0; k < p.size(); ++k) p[k] = trees[i]->entries[k].p;
      file.write(p.data(), p.size() * sizeof(Point3), offset[i]);
      trees[i]->file_offset = offset[i];
      trees[i]->to_pages(this, 0);
    });
    finish();
  }
  void finish() {
    for (const auto& t : trees) t->first_page = std::uint32_t(pages), pages += t->page_begin.size();
    slots.reset(new Slot[pages]);
    for (const auto& t : trees) resident += t->bytes();
    resident += pages * sizeof(Slot);
    std::vector<std::uint32_t> order;
    for (std::uint32_t i = 0; i < trees.size(); ++i)
      if (!trees[i]->nodes.empty()) order.push_back(i);
    if (!order.empty()) {
      nodes.resize(2 * order.size() - 1);
      build(0, order, 0, std::uint32_t(order.size()));
    }
  }

  const Box3& box_of(std::uint32_t g) const { return trees[g]->nodes[0].box; }

  // Halves the groups at the median of their boxes' centres along the widest spread.
  void build(std::uint32_t at, std::vector<std::uint32_t>& order, std::uint32_t b, std::uint32_t e) {
    const double inf = std::numeric_limits<double>::infinity();
    Box3 box{{inf, inf, inf}, {-inf, -inf, -inf}}, centres = box;
    for (std::uint32_t i = b; i < e; ++i)
      for (int k = 0; k < 3; ++k) {
        const Box3& g = box_of(order[i]);
        const double c = 0.5 * (g.lo[k] + g.hi[k]);
        box.lo[k] = std::min(box.lo[k], g.lo[k]), box.hi[k] = std::max(box.hi[k], g.hi[k]);
        centres.lo[k] = std::min(centres.lo[k], c), centres.hi[k] = std::max(centres.hi[k], c);
      }
    nodes[at].box = box;
    if (e - b == 1) {
      nodes[at].group = order[b];
      return;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (centres.hi[k] - centres.lo[k] > centres.hi[axis] - centres.lo[axis]) axis = k;
    const std::uint32_t mid = b + (e - b) / 2;
    std::nth_element(order.begin() + b, order.begin() + mid, order.begin() + e, [&](std::uint32_t u, std::uint32_t v) {
      const double cu = box_of(u).lo[axis] + box_of(u).hi[axis], cv = box_of(v).lo[axis] + box_of(v).hi[axis];
      return cu < cv || (cu == cv && u < v);
    });
    const std::uint32_t right = at + 2 * (mid - b);  // the left subtree has 2 (mid − b) − 1 nodes
    nodes[at].right = right;
    build(at + 1, order, b, mid);
    build(right, order, mid, e);
  }

  std::shared_ptr<const std::vector<Tree::Entry>> page(const Tree& tree, std::uint32_t page) {
    Slot& s = slots[tree.first_page + page];
    if (auto e = s.entries.load()) {
      s.last_use.store(clock.load(std::memory_order_relaxed), std::memory_order_relaxed);
      return e;
    }
    std::shared_ptr<const std::vector<Tree::Entry>> e;
    std::size_t now = 0;
    {
      const std::lock_guard<std::mutex> lock(s.gathering);  // one gathering per page at a time
      if ((e = s.entries.load())) return e;
      const std::uint32_t b = tree.page_begin[page], end = tree.page_end(page);
      auto v = std::make_shared<std::vector<Tree::Entry>>(end - b);
      if (file.is_open()) {
        std::vector<Point3> p(end - b);
        file.read(p.data(), p.size() * sizeof(Point3), tree.file_offset + std::uint64_t(b) * sizeof(Point3));
        for (std::uint32_t i = b; i < end; ++i) (*v)[i - b] = {p[i - b], tree.ids[i]};
      } else {
        for (std::uint32_t i = b; i < end; ++i) (*v)[i - b] = {points[tree.ids[i]], tree.ids[i]};
      }
      e = std::move(v);
      s.last_use = ++clock;
      s.entries.store(e);
      ++gathered, points_gathered += end - b;
      now = in_memory += bytes(*e);
    }
    for (std::size_t was = peak.load(); now > was && !peak.compare_exchange_weak(was, now);) {
    }
    // Not under the page's lock: the drop takes the lock of each page it drops.
    if (cache_bytes > 0 && now > cache_bytes) drop_least_recent(tree.first_page + page);
    return e;
  }
  static std::size_t bytes(const std::vector<Tree::Entry>& e) { return e.size() * sizeof(Tree::Entry); }

  // Drops pages, least recently used first, until those in memory fill three quarters of the
  // cache (so that drops come in batches); never `keep`. A query in a dropped page keeps it until
  // it leaves the page.
  void drop_least_recent(std::size_t keep) {
    const std::lock_guard<std::mutex> lock(dropping);
    std::vector<std::pair<std::uint64_t, std::size_t>> in;
    for (std::size_t k = 0; k < pages; ++k)
      if (k != keep && slots[k].entries.load()) in.push_back({slots[k].last_use.load(), k});
    std::sort(in.begin(), in.end());
    for (const auto& [use, k] : in) {
      if (in_memory.load() <= cache_bytes / 4 * 3) break;
      Slot& s = slots[k];
      const std::lock_guard<std::mutex> gathering(s.gathering);
      if (auto e = s.entries.exchange(nullptr)) in_memory -= bytes(*e);
    }
  }

  void nearest_accepted(const Tree::NearQuery& q, std::uint32_t at) {
    const Group& node = nodes[at];
    if (q.skip && q.skip->contains(node.box)) return;
    if (node.right == 0) {
      const Tree& t = *trees[node.group];
      const double limit = std::min(q.r2, q.best.worst());
      if (Tree::lower_bound2(t.nodes[0], q.c, q.c_max, limit) <= limit) t.nearest_accepted(q, 0, {});
      return;
    }
    const std::uint32_t a = at + 1, b = node.right;
    const double da = PointIndex::box_distance2(nodes[a].box, q.c), db = PointIndex::box_distance2(nodes[b].box, q.c);
    const std::uint32_t first = da <= db ? a : b, second = da <= db ? b : a;
    const double d_first = std::min(da, db), d_second = std::max(da, db);
    if (d_first <= q.r2 && d_first <= q.best.worst()) nearest_accepted(q, first);
    if (d_second <= q.r2 && d_second <= q.best.worst()) nearest_accepted(q, second);
  }

  bool search(std::uint32_t at, Search& s, const Box3* skip) {  // true: ended
    const Group& node = nodes[at];
    if (skip && skip->contains(node.box)) return false;
    if (node.right == 0) {
      const Tree& t = *trees[node.group];
      const Tree::Node& root = t.nodes[0];
      return Tree::enter(s.bound(root.box, Tree::widen(root.n), root.lo, root.hi), s) && t.search(0, s, skip, {});
    }
    std::uint32_t first = at + 1, second = node.right;
    double b_first = s.bound(nodes[first].box), b_second = s.bound(nodes[second].box);
    if (b_second < b_first) std::swap(first, second), std::swap(b_first, b_second);
    if (Tree::enter(b_first, s) && search(first, s, skip)) return true;
    return Tree::enter(b_second, s) && search(second, s, skip);
  }
};

std::shared_ptr<const std::vector<PointIndex::Tree::Entry>> PointIndex::Tree::enter_page(const Node& root,
                                                                                        Page& page) const {
  const std::uint32_t k = page_of(root);
  auto e = forest->page(*this, k);
  page = {e->data(), page_begin[k]};
  return e;
}

PointIndex::~PointIndex() = default;

struct PointSubsetTree::Tree {
  SubsetCloud cloud;
  SubsetKdTree index;
  Tree(std::span<const Point3> points, std::vector<VertexId> ids)
      : cloud{points, std::move(ids)}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

PointSubsetTree::PointSubsetTree(std::span<const Point3> points, std::vector<VertexId> ids)
    : tree_(ids.empty() ? nullptr : std::make_unique<Tree>(points, std::move(ids))) {}
PointSubsetTree::~PointSubsetTree() = default;

std::size_t PointSubsetTree::nearest(const std::array<double, 3>& c, std::size_t k, VertexId* ids, double* d2) const {
  if (!tree_) return 0;
  const std::size_t found = tree_->index.knnSearch(c.data(), k, ids, d2);
  for (std::size_t i = 0; i < found; ++i) ids[i] = tree_->cloud.ids[ids[i]];
  return found;
}

std::size_t PointIndex::nearest_accepted_impl(const std::array<double, 3>& c, double r2, std::size_t k, VertexId* ids,
                                                double* d2, Point3* points,
                                                bool (*accept)(void*, VertexId, const Point3&), void* f,
                                                const Box3* skip) const {
  Tree::Best best{k, 0, ids, d2, points};
  const double c_max = std::max({std::fabs(c[0]), std::fabs(c[1]), std::fabs(c[2])});
  const Tree::NearQuery q{c, c_max, r2, best, accept, f, skip};
  if (forest_) {
    if (k > 0 && !forest_->nodes.empty() && box_distance2(forest_->nodes[0].box, c) <= r2)
      forest_->nearest_accepted(q, 0);
    return best.size;
  }
  if (k == 0 || tree_->nodes.empty()) return 0;
  if (Tree::lower_bound2(tree_->nodes[0], c, c_max, r2) <= r2)
    tree_->nearest_accepted(q, 0, {tree_->entries.data(), 0});
  return best.size;
}

void PointIndex::search(Search& s, const Box3* skip) const {
  if (forest_) {
    if (!forest_->nodes.empty() && Tree::enter(s.bound(forest_->nodes[0].box), s)) forest_->search(0, s, skip);
    return;
  }
  if (tree_->nodes.empty()) return;
  const Tree::Node& root = tree_->nodes[0];
  if (Tree::enter(s.bound(root.box, Tree::widen(root.n), root.lo, root.hi), s))
    tree_->search(0, s, skip, {tree_->entries.data(), 0});
}

std::size_t PointIndex::nearest(const std::array<double, 3>& c, std::size_t k, VertexId* ids, double* d2,
                                const Box3* skip) const {
  return nearest_accepted(c, std::numeric_limits<double>::infinity(), k, ids, d2, [](VertexId) { return true; }, skip);
}

PointIndex::PointIndex(std::span<const Point3> points) {
  box_ = bounding_box(points);
  tree_ = std::make_unique<Tree>(points);
}

PointIndex::PointIndex(std::span<const Point3> points, std::span<const std::span<const VertexId>> groups,
                       std::size_t cache_bytes)
    : forest_(std::make_unique<Forest>(points, groups, cache_bytes)) {
  const double inf = std::numeric_limits<double>::infinity();
  box_ = forest_->nodes.empty() ? Box3{{inf, inf, inf}, {-inf, -inf, -inf}} : forest_->nodes[0].box;
}

PointIndex::PointIndex(std::span<const std::span<const VertexId>> groups, const GroupReader& read_group,
                       std::size_t cache_bytes, const std::string& page_dir)
    : forest_(std::make_unique<Forest>(groups, read_group, cache_bytes, page_dir)) {
  const double inf = std::numeric_limits<double>::infinity();
  box_ = forest_->nodes.empty() ? Box3{{inf, inf, inf}, {-inf, -inf, -inf}} : forest_->nodes[0].box;
}

void PointIndex::group_points(std::size_t group, std::span<Point3> out) const {
  const Tree& t = *forest_->trees[group];
  if (out.size() != t.ids.size()) throw std::logic_error("PointIndex::group_points: not the group's size");
  std::vector<Point3> leaf(t.ids.size());
  if (forest_->file.is_open())
    forest_->file.read(leaf.data(), leaf.size() * sizeof(Point3), t.file_offset);
  else
    for (std::size_t i = 0; i < leaf.size(); ++i) leaf[i] = forest_->points[t.ids[i]];
  // In id order: a group's ids are ascending, so each id's rank among them is its place.
  std::vector<VertexId> sorted(t.ids);
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < leaf.size(); ++i)
    out[std::size_t(std::lower_bound(sorted.begin(), sorted.end(), t.ids[i]) - sorted.begin())] = leaf[i];
}

PointIndex::CacheStats PointIndex::cache_stats() const {
  if (!forest_) return {};
  return {forest_->gathered.load(), forest_->points_gathered.load(), forest_->peak.load(), forest_->resident};
}

double PointIndex::box_distance2(const Box3& b, const std::array<double, 3>& c) {
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = c[k] < b.lo[k] ? b.lo[k] - c[k] : c[k] > b.hi[k] ? c[k] - b.hi[k] : 0;
    d += e * e;
  }
  return d;
}

double PointIndex::max_plane_value(const Box3& b, const std::array<double, 3>& a, const std::array<double, 3>& n) {
  double v = 0;
  for (int k = 0; k < 3; ++k) v += n[k] * ((n[k] >= 0 ? b.hi[k] : b.lo[k]) - a[k]);
  return v;
}

double PointIndex::min_plane_value(const Box3& b, const std::array<double, 3>& a, const std::array<double, 3>& n) {
  double v = 0;
  for (int k = 0; k < 3; ++k) v += n[k] * ((n[k] >= 0 ? b.lo[k] : b.hi[k]) - a[k]);
  return v;
}

}  // namespace ishape
