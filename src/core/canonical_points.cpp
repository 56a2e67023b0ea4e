#include "ishape/core/canonical_points.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <numeric>
#include <tuple>

namespace ishape {

void append_canonical(std::vector<InputPoint>& recs, PointSet& set) {
  // The full key (point, input index) is a strict order, so the parallel sort is deterministic,
  // and the first copy of a duplicate comes first, keeping its smallest index.
  tbb::parallel_sort(recs.begin(), recs.end(), [](const InputPoint& a, const InputPoint& b) {
    if (a.p == b.p) return a.index < b.index;
    return lex_less(a.p, b.p);
  });
  set.points.reserve(set.points.size() + recs.size());
  set.first_input_index.reserve(set.first_input_index.size() + recs.size());
  const std::size_t first = set.points.size();
  for (const InputPoint& r : recs) {
    if (set.points.size() > first && set.points.back() == r.p) continue;
    set.points.push_back(r.p);
    set.first_input_index.push_back(r.index);
  }
}

PointSet canonicalize(std::vector<Point3> raw, int dim) {
  // -0.0 == 0.0 compares equal; store one spelling so outputs agree too.
  std::vector<InputPoint> recs(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) recs[i] = {fold_negative_zero(raw[i]), i};
  std::vector<Point3>().swap(raw);
  PointSet set;
  set.dim = dim;
  set.input_count = recs.size();
  append_canonical(recs, set);
  set.duplicates_merged = set.input_count - set.points.size();
  return set;
}

std::vector<Point2> xy_of(const PointSet& set) {
  std::vector<Point2> out(set.points.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {set.points[i].x, set.points[i].y};
  return out;
}

}  // namespace ishape
