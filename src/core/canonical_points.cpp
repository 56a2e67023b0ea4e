#include "ishape/core/canonical_points.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace ishape {

namespace {
bool lex_less(const Point3& a, const Point3& b) {
  return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
}
}  // namespace

PointSet canonicalize(std::vector<Point3> raw, int dim) {
  for (Point3& p : raw) {  // -0.0 == 0.0 compares equal; store one spelling so outputs agree too
    if (p.x == 0.0) p.x = 0.0;
    if (p.y == 0.0) p.y = 0.0;
    if (p.z == 0.0) p.z = 0.0;
  }
  std::vector<std::uint64_t> order(raw.size());
  std::iota(order.begin(), order.end(), std::uint64_t{0});
  // Stable, so the first copy of a duplicate keeps the smallest input index.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint64_t a, std::uint64_t b) { return lex_less(raw[a], raw[b]); });
  PointSet set;
  set.dim = dim;
  set.input_count = raw.size();
  set.points.reserve(raw.size());
  set.first_input_index.reserve(raw.size());
  for (std::uint64_t i : order) {
    if (!set.points.empty() && set.points.back() == raw[i]) continue;
    set.points.push_back(raw[i]);
    set.first_input_index.push_back(i);
  }
  set.duplicates_merged = set.input_count - set.points.size();
  return set;
}

std::vector<Point2> xy_of(const PointSet& set) {
  std::vector<Point2> out(set.points.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {set.points[i].x, set.points[i].y};
  return out;
}

}  // namespace ishape
