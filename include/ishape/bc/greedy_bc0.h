// include/ishape/bc/greedy_bc0.h
#pragma once
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// The thesis' greedy BC0 (Algorithm 2, ALGORITHMS.md §3.1) computed from its spanning set S:
// Algorithm 2's queue with `joins(t)` replaced by `t ∈ S` (the same decisions), seeded with S
// rather than all triangles (the others are accepted only through a boundary edge, and are pushed
// when that edge becomes boundary). Returns triangle ids, sorted.
std::vector<TriangleId> greedy_bc0(const FlatDt3& dt, std::span<const TriangleId> spanning);

// Algorithm 2 exactly as ALGORITHMS.md §3.1 states it, with one queue over all triangles and a
// union-find for `joins`: the test oracle for greedy_bc0. Returns triangle ids, sorted.
std::vector<TriangleId> greedy_bc0_reference(const FlatDt3& dt);

}  // namespace ishape
