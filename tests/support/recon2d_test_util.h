// Helpers for the 2D tests: run the pipeline on raw points, map results to coordinates.
#pragma once
#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "ishape/core/canonical_points.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/recon2d/reconstruct2d.h"

namespace ishape::test {

struct Run2d {
  PointSet points;
  FlatDt2 dt;
  Reconstruction2d result;
};

inline Run2d run_2d(const std::vector<Point2>& raw, Bc0Kind kind = Bc0Kind::local) {
  std::vector<Point3> p3;
  for (const Point2& p : raw) p3.push_back({p.x, p.y, 0});
  Run2d r{canonicalize(p3, 2), {}, {}};
  r.dt = delaunay_2d(xy_of(r.points));
  StageTimer timer;
  r.result = reconstruct_2d(r.dt, kind, timer);
  return r;
}

// Canonical id of each raw point (raw points must be distinct).
inline std::vector<VertexId> canonical_ids(const PointSet& set, const std::vector<Point2>& raw) {
  std::vector<VertexId> ids;
  for (const Point2& p : raw) {
    const Point3 q{p.x, p.y, 0};
    auto it = std::lower_bound(set.points.begin(), set.points.end(), q,
                               [](const Point3& a, const Point3& b) { return lex_less(a, b); });
    ids.push_back(VertexId(it - set.points.begin()));
  }
  return ids;
}

}  // namespace ishape::test
