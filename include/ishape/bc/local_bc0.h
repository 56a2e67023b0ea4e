// include/ishape/bc/local_bc0.h
#pragma once
#include <array>
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// The two smallest-key triangles around each edge (kNone where an edge has fewer).
std::vector<std::array<TriangleId, 2>> two_smallest_triangles(const FlatDt3& dt);

// The local Minimum Boundary Complex (ALGORITHMS.md §3.2): the least set of Delaunay triangles
// that contains `seed` (the spanning set S) and, for every edge of its triangles, that edge's two
// smallest-key triangles. A monotone closure, so its result does not depend on the order the
// worklist is processed in; `order_seed` != 0 shuffles that order (tests prove the independence).
//
// Inputs:  dt        flat Delaunay triangulation
//          seed      triangle ids to start from (S), any order
// Returns: ids of the complex's triangles, sorted
std::vector<TriangleId> local_bc0(const FlatDt3& dt, std::span<const TriangleId> seed,
                                  std::uint64_t order_seed = 0);

}  // namespace ishape
