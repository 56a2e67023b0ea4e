// include/ishape/recon3d/fair3d.h
#pragma once
#include <cstddef>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

struct Fairing3d {
  std::size_t flips = 0;
  double mean_curvature_before = 0, mean_curvature_after = 0;  // Σ H_e over the surface
};

// Mesh fairing by edge flips inside Delaunay tetrahedra (Algorithm 10, thesis §5.4): a surface
// edge whose two surface triangles are faces of one finite cell with exactly two facets on the
// surface, and whose opposite edge is not on the surface, flips (the cell changes side) when that
// lowers Σ H_e over the cell's six edges and keeps its four vertices manifold. A work queue of
// edges, in id order, then the edges of each flipped cell. With min_gain > 0 a flip must lower
// that sum by at least that share of it (0.5: to half or less); 0 is the thesis' rule.
Fairing3d fair_3d(LabelState3d& s, double min_gain = 0);

}  // namespace ishape
