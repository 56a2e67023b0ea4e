// include/ishape/recon3d/inflate3d.h
#pragma once
#include <cstddef>
#include <vector>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

struct Inflation3d {
  std::size_t non_manifold_before = 0;  // surface vertices whose triangles are not one closed fan
  std::size_t moves = 0;                // outside cells moved inside
  std::size_t non_manifold_after = 0;
};

// Inflating (Algorithm 7, thesis §5.2) in label form: while a surface vertex is not manifold, an
// outside finite cell with such a vertex and at least one facet on the surface moves inside —
// the one with the largest Σλ over its surface facets first (ALGORITHMS.md §3.6: smallest-first
// cascades), ties by cell id. Priorities are re-checked lazily.
// `candidates`: when given, the only vertices that may be non-manifold (e.g. what a repair left),
// so no scan of all vertices is needed.
Inflation3d inflate_3d(LabelState3d& s, const std::vector<VertexId>* candidates = nullptr);

}  // namespace ishape
