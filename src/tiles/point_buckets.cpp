#include "ishape/tiles/point_buckets.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {
struct Cloud {  // nanoflann's dataset interface
  std::span<const Point3> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t k) const {
    return k == 0 ? points[i].x : k == 1 ? points[i].y : points[i].z;
  }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, VertexId>;

struct SubsetCloud {  // the same over a list of point ids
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
// nanoflann's result-set interface for "is there a point in this ball that the caller accepts?":
// a fixed radius, and the search stops at the first accepted point.
struct FirstAccepted {
  double r2;
  bool (*accept)(void*, VertexId);
  void* f;
  const std::vector<VertexId>* ids;  // tree index -> point id; null: the same
  bool found = false;
  std::size_t size() const { return found; }
  bool full() const { return found; }
  double worstDist() const { return r2; }
  bool addPoint(double, VertexId i) {
    found = accept(f, ids ? (*ids)[i] : i);
    return !found;
  }
};

using SubsetKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SubsetCloud>, SubsetCloud, 3, VertexId>;
}  // namespace

struct PointBuckets::Tree {
  Cloud cloud;
  KdTree index;
  explicit Tree(std::span<const Point3> points)
      : cloud{points}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

PointBuckets::~PointBuckets() = default;

struct PointSubsetTree::Tree {
  SubsetCloud cloud;
  SubsetKdTree index;
  Tree(std::span<const Point3> points, std::vector<VertexId> ids)
      : cloud{points, std::move(ids)}, index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

PointSubsetTree::PointSubsetTree(std::span<const Point3> points, std::vector<VertexId> ids)
    : tree_(ids.empty() ? nullptr : std::make_unique<Tree>(points, std::move(ids))) {}
PointSubsetTree::~PointSubsetTree() = default;

bool PointSubsetTree::any_within_impl(const std::array<double, 3>& c, double r2, bool (*accept)(void*, VertexId),
                                      void* f) const {
  if (!tree_) return false;
  FirstAccepted result{r2, accept, f, &tree_->cloud.ids};
  tree_->index.findNeighbors(result, c.data(), nanoflann::SearchParams());
  return result.found;
}

std::size_t PointSubsetTree::nearest(const std::array<double, 3>& c, std::size_t k, VertexId* ids, double* d2) const {
  if (!tree_) return 0;
  const std::size_t found = tree_->index.knnSearch(c.data(), k, ids, d2);
  for (std::size_t i = 0; i < found; ++i) ids[i] = tree_->cloud.ids[ids[i]];
  return found;
}

bool PointBuckets::any_within_impl(const std::array<double, 3>& c, double r2, bool (*accept)(void*, VertexId),
                                   void* f) const {
  FirstAccepted result{r2, accept, f, nullptr};
  tree_->index.findNeighbors(result, c.data(), nanoflann::SearchParams());
  return result.found;
}

std::size_t PointBuckets::nearest(const std::array<double, 3>& c, std::size_t k, VertexId* ids, double* d2) const {
  return tree_->index.knnSearch(c.data(), k, ids, d2);
}

PointBuckets::PointBuckets(std::span<const Point3> points, double per_bucket) : points_(points) {
  box_ = bounding_box(points);
  double extent[3], volume = 1;
  const double floor = std::max(box_.diagonal(), 1e-300) * 1e-6;  // flat boxes still get a grid
  for (int k = 0; k < 3; ++k) extent[k] = std::max(box_.hi[k] - box_.lo[k], floor), volume *= extent[k];
  const double buckets = std::max(1.0, double(points.size()) / per_bucket);
  const double side = std::cbrt(volume / buckets);
  for (int k = 0; k < 3; ++k) {
    dims_[k] = int(std::clamp(std::ceil(extent[k] / side), 1.0, 2048.0));
    step_[k] = extent[k] / dims_[k];
    block_dims_[k] = (dims_[k] + 3) / 4;
  }
  const std::size_t nb = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  std::vector<std::uint32_t> of(points.size());
  begin_.assign(nb + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto c = cell_of({points[i].x, points[i].y, points[i].z});
    of[i] = std::uint32_t(bucket_index(c[0], c[1], c[2]));
    ++begin_[of[i] + 1];
  }
  for (std::size_t q = 0; q < nb; ++q) begin_[q + 1] += begin_[q];
  ids_.resize(points.size());
  std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) ids_[fill[of[i]]++] = VertexId(i);  // ascending per bucket
  const double inf = std::numeric_limits<double>::infinity();
  const Box3 empty{{inf, inf, inf}, {-inf, -inf, -inf}};
  tight_.assign(nb, empty);
  block_tight_.assign(std::size_t(block_dims_[0]) * block_dims_[1] * block_dims_[2], empty);
  for (int i = 0; i < dims_[0]; ++i)
    for (int j = 0; j < dims_[1]; ++j)
      for (int k = 0; k < dims_[2]; ++k) {
        const std::size_t q = bucket_index(i, j, k);
        Box3& t = tight_[q];
        for (std::uint32_t s = begin_[q]; s < begin_[q + 1]; ++s) {
          const Point3& p = points[ids_[s]];
          const double c[3] = {p.x, p.y, p.z};
          for (int a = 0; a < 3; ++a) t.lo[a] = std::min(t.lo[a], c[a]), t.hi[a] = std::max(t.hi[a], c[a]);
        }
        Box3& b = block_tight_[(std::size_t(i / 4) * block_dims_[1] + j / 4) * block_dims_[2] + k / 4];
        for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], t.lo[a]), b.hi[a] = std::max(b.hi[a], t.hi[a]);
      }
  tree_ = std::make_unique<Tree>(points);
}

std::array<int, 3> PointBuckets::cell_of(const std::array<double, 3>& p) const {
  std::array<int, 3> c;
  for (int k = 0; k < 3; ++k) {
    const double x = (p[k] - box_.lo[k]) / step_[k];
    c[k] = x <= 0 ? 0 : x >= dims_[k] - 1 ? dims_[k] - 1 : int(x);
  }
  return c;
}

double PointBuckets::box_distance2(const Box3& b, const std::array<double, 3>& c) {
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = c[k] < b.lo[k] ? b.lo[k] - c[k] : c[k] > b.hi[k] ? c[k] - b.hi[k] : 0;
    d += e * e;
  }
  return d;
}

double PointBuckets::max_plane_value(const Box3& b, const std::array<double, 3>& a, const std::array<double, 3>& n) {
  double v = 0;
  for (int k = 0; k < 3; ++k) v += n[k] * ((n[k] >= 0 ? b.hi[k] : b.lo[k]) - a[k]);
  return v;
}

}  // namespace ishape
