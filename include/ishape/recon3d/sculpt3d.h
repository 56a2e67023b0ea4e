// include/ishape/recon3d/sculpt3d.h
#pragma once
#include <cstddef>
#include <optional>
#include <span>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

struct Sculpture3d {
  std::size_t interior_components = 0;  // C_int: inside parts touching a manifold vertex
  std::size_t bubble_cells = 0;         // C_env before sculpturing
  std::size_t bubbles = 0;
  std::size_t moved_outside = 0, moved_inside = 0;
  std::size_t membranes_outside = 0;    // remaining bubbles given to the outside
  std::size_t membranes_inside = 0;     // remaining bubbles kept inside
  std::size_t membranes_no_legal_choice = 0;
};

// Sculpturing from both sides (Algorithm 8, thesis §5.3) and membrane removal (Algorithm 9,
// §5.3.4), in label form (ALGORITHMS.md §3.7, §3.9). The cells that are not outside split, at
// `wall` triangles, into interior components (those touching a vertex where the walls and the
// surface form one closed fan) and bubbles. Bubble cells move into the component they touch —
// largest λ of the shared facets first, ties by cell then component — by Boissonnat's rules
// against that component's own boundary (one shared facet: its opposite vertex must not be on it;
// two: their opposite edge must not be), never through their smallest-circumradius facet. Each
// bubble left is then given to the outside or kept inside, whichever is legal (no vertex left
// non-manifold or without surface); if both are, the one with the smaller local Σ H_e, unless
// going outside would open a handle (the surface's Euler characteristic drops by more than the
// outside regions it merges account for): then it stays inside.
Sculpture3d sculpt_3d(LabelState3d& s, std::span<const std::uint8_t> wall);

// H_e (mean curvature, thesis §5.4) of edge e for the current surface: 0 without surface
// triangles, nothing when it has one or more than two.
std::optional<double> surface_edge_curvature(const LabelState3d& s, EdgeId e);

// Σ H_e over surface edges with exactly two surface triangles.
double surface_mean_curvature(const LabelState3d& s);

}  // namespace ishape
