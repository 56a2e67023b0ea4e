// include/ishape/recon2d/inflate2d.h
#pragma once
#include <cstddef>

#include "ishape/recon2d/label_state2d.h"

namespace ishape {

// Inflating (thesis §4.3, Algorithm 5): while a vertex is non-manifold (umbrellas > 1), add the
// finite outside triangle at such a vertex whose addition changes the hull length least,
// Δ = Σ|edges not on H| − Σ|edges on H| (most negative first). Ends with every vertex manifold or
// interior. Returns the number of triangles added.
std::size_t inflate_2d(LabelState2d& state);

// Δ of adding the outside triangle t (exposed for tests).
double inflate_delta(const LabelState2d& state, TriangleId t);

}  // namespace ishape
