// include/ishape/recon2d/reconstruct2d.h
#pragma once
#include <string>
#include <vector>

#include "ishape/core/bc0_kind.h"
#include "ishape/core/stage_timer.h"
#include "ishape/delaunay/flat_dt2.h"

namespace ishape {

// The complete 2D method (thesis chapter 4, ALGORITHMS.md §1) on a Delaunay triangulation:
// BC0 -> manifold hull -> inflating -> sealed pockets filled -> sculpturing.
struct Reconstruction2d {
  std::vector<EdgeId> bc0;                   // edge ids, sorted
  std::vector<VertexId> polygon;             // counter-clockwise cycle, starts at its smallest id
  std::vector<VertexId> dominantly_interior; // vertices left inside the polygon, sorted
  std::size_t hull_inside_triangles = 0;     // |T(BC0)| after the flood
  std::size_t non_manifold_before_inflating = 0;
  std::size_t inflated = 0;                  // triangles added by inflating
  std::size_t pockets_filled = 0;            // sealed outside triangles turned inside
  std::size_t sculpted = 0;                  // triangles removed by sculpturing
  double perimeter = 0;
};

// Timings go to `timer` as stages "bc0", "hull", "inflating", "sculpturing".
Reconstruction2d reconstruct_2d(const FlatDt2& dt, Bc0Kind kind, StageTimer& timer);

// BC0 only.
std::vector<EdgeId> bc0_2d(const FlatDt2& dt, Bc0Kind kind);

}  // namespace ishape
