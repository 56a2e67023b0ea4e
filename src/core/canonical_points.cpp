#include "ishape/core/canonical_points.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <numeric>
#include <tuple>

namespace ishape {

PointSet canonicalize(std::vector<Point3> raw, int dim) {
  for (Point3& p : raw) {  // -0.0 == 0.0 compares equal; store one spelling so outputs agree too
    if (p.x == 0.0) p.x = 0.0;
    if (p.y == 0.0) p.y = 0.0;
    if (p.z == 0.0) p.z = 0.0;
  }
  // Sort (point, input index) records: the full key is a strict order (so a parallel sort is
  // deterministic), and the first copy of a duplicate comes first, keeping its smallest index.
  struct Rec {
    Point3 p;
    std::uint64_t index;
  };
  std::vector<Rec> recs(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) recs[i] = {raw[i], i};
  std::vector<Point3>().swap(raw);
  tbb::parallel_sort(recs.begin(), recs.end(), [](const Rec& a, const Rec& b) {
    if (a.p == b.p) return a.index < b.index;
    return lex_less(a.p, b.p);
  });
  PointSet set;
  set.dim = dim;
  set.input_count = recs.size();
  set.points.reserve(recs.size());
  set.first_input_index.reserve(recs.size());
  for (const Rec& r : recs) {
    if (!set.points.empty() && set.points.back() == r.p) continue;
    set.points.push_back(r.p);
    set.first_input_index.push_back(r.index);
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
