// include/ishape/recon2d/sculpt2d.h
#pragma once
#include <cstddef>

#include "ishape/recon2d/label_state2d.h"

namespace ishape {

// Sculpturing (thesis §4.4, Algorithm 6): while an inside triangle has exactly one edge on the
// boundary and an interior opposite vertex, remove the one whose removal lengthens the boundary
// least, Δ = (the two new edges) − (the removed boundary edge). Each removal exposes one vertex
// and keeps the boundary manifold. Returns the number of triangles removed.
std::size_t sculpt_2d(LabelState2d& state);

// Δ of removing the inside triangle t, or false when t is not a sculpturing candidate.
bool sculpt_candidate(const LabelState2d& state, TriangleId t, double& delta);

}  // namespace ishape
