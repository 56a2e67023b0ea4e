// include/ishape/label/bc0_3d.h
#pragma once
#include <vector>

#include "ishape/core/bc0_kind.h"
#include "ishape/core/stage_timer.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/label/classify_bc0.h"

namespace ishape {

// BC0 of a 3D Delaunay triangulation and its classification: spanning set S (Kruskal), then the
// local closure or the greedy Algorithm 2 from S, then C_ext, deflated entities, OC and CC.
// Stages "bc0" and "classification" go to `timer`.
struct Bc0Result3d {
  std::vector<TriangleId> spanning;   // S, sorted
  std::vector<TriangleId> triangles;  // BC0, sorted
  Bc0Classification classes;
};

Bc0Result3d bc0_3d(const FlatDt3& dt, Bc0Kind kind, StageTimer& timer);

}  // namespace ishape
