// include/ishape/recon2d/bc0_2d.h
#pragma once
#include <vector>

#include "ishape/delaunay/flat_dt2.h"

namespace ishape {

// Finite edge ids sorted by edge key (squared length, then vertex pair): the scan order of
// Algorithm 1.
std::vector<EdgeId> edges_by_key(const FlatDt2& dt);

// The Euclidean minimum spanning tree: Kruskal's result over the Delaunay edges by key (unique,
// since keys are a strict total order), computed over the edges a conservative Gabriel test
// keeps. Returns edge ids, sorted.
std::vector<EdgeId> emst_2d(const FlatDt2& dt);

// BC0 by Algorithm 1 (thesis §3.1.2) as written: scan edges by key, accept an edge that joins two
// components or has an endpoint of degree < 2, stop once connected with every degree >= 2.
// The reference for bc0_local_2d. Returns edge ids, sorted.
std::vector<EdgeId> bc0_greedy_2d(const FlatDt2& dt);

// BC0 by its local characterization (ALGORITHMS.md §1.2): EMST ∪ the two smallest-key Delaunay
// edges at every vertex. Equal to bc0_greedy_2d; needs only the EMST globally, so it tiles.
// Returns edge ids, sorted.
std::vector<EdgeId> bc0_local_2d(const FlatDt2& dt);

// The vertex pairs of edge ids, in increasing pair order (the canonical order for output).
std::vector<std::array<VertexId, 2>> vertex_pairs(const FlatDt2& dt, const std::vector<EdgeId>& ids);

}  // namespace ishape
