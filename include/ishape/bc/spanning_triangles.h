// include/ishape/bc/spanning_triangles.h
#pragma once
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// The spanning part S of BC0 (ALGORITHMS.md §3.1–3.2): Kruskal over triangles in key order,
// accepting a triangle when its three vertices are not yet in one component of the triangles
// accepted before it. `candidates` may be any subset containing S — all triangles, or the union
// of the tiles' local results — and the answer is the same. Returns triangle ids, sorted.
std::vector<TriangleId> spanning_triangles(const FlatDt3& dt, std::span<const TriangleId> candidates);

// All finite triangle ids (the candidates of a one-tile run).
std::vector<TriangleId> all_triangles(const FlatDt3& dt);

}  // namespace ishape
