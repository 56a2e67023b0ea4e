// include/ishape/delaunay/flat_dt3.h
#pragma once
#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "ishape/core/types.h"

namespace ishape {

using CellId = std::uint32_t;

// The 3D Delaunay triangulation as flat, index-based arrays (DESIGN.md §3), the structure every
// later 3D stage and the tiles use. Built by CGAL (exact predicates, symbolic perturbation, so it
// is unique for a point set), then CGAL's structure is freed.
//
// Vertices are the canonical point ids 0..n-1; the infinite vertex is n. Cells include the
// infinite ones, so every finite triangle has exactly two cells. Every id is canonical, a function
// of the point set alone (not of CGAL's memory order or the thread count): cells are ordered by
// their sorted vertex tuple, triangles by (smaller cell, opposite vertex), edges by (a, b), and
// every incidence list ascending. So later stages may break ties by id (DESIGN.md contract 2).
struct FlatDt3 {
  std::vector<Point3> points;
  std::vector<std::array<VertexId, 4>> cell_v;    // positively oriented when finite
  std::vector<std::array<CellId, 4>> cell_n;      // across the facet opposite cell_v[c][i]
  std::vector<std::array<TriangleId, 4>> cell_t;  // finite triangle opposite cell_v[c][i], or kNone

  std::vector<std::array<VertexId, 3>> tri_v;     // finite triangles, vertices ascending
  std::vector<std::array<CellId, 2>> tri_c;       // the two cells on each triangle
  std::vector<std::array<EdgeId, 3>> tri_e;       // edges {v0v1, v0v2, v1v2}
  std::vector<double> tri_len2;                   // λ²: squared longest edge (thesis eq. 3.2)

  std::vector<std::array<VertexId, 2>> edge_v;    // finite edges, ascending
  std::vector<std::uint32_t> edge_tri_begin;      // CSR: triangles around each edge
  std::vector<TriangleId> edge_tris;

  std::vector<std::uint32_t> vertex_cell_begin;   // CSR: cells around each finite vertex
  std::vector<CellId> vertex_cells;

  VertexId num_vertices() const { return VertexId(points.size()); }
  VertexId infinite_vertex() const { return VertexId(points.size()); }
  CellId num_cells() const { return CellId(cell_v.size()); }
  TriangleId num_triangles() const { return TriangleId(tri_v.size()); }
  EdgeId num_edges() const { return EdgeId(edge_v.size()); }
  bool is_infinite(CellId c) const {
    const auto& v = cell_v[c];
    const VertexId inf = infinite_vertex();
    return v[0] == inf || v[1] == inf || v[2] == inf || v[3] == inf;
  }
  std::span<const TriangleId> triangles_around(EdgeId e) const {
    return {edge_tris.data() + edge_tri_begin[e], edge_tris.data() + edge_tri_begin[e + 1]};
  }
  std::span<const CellId> cells_around(VertexId v) const {
    return {vertex_cells.data() + vertex_cell_begin[v],
            vertex_cells.data() + vertex_cell_begin[v + 1]};
  }
  // Triangle keys (ALGORITHMS.md §0): λ², then the vertex triple. A strict total order.
  bool triangle_less(TriangleId a, TriangleId b) const {
    if (tri_len2[a] != tri_len2[b]) return tri_len2[a] < tri_len2[b];
    return tri_v[a] < tri_v[b];
  }
};

// The edge (a, b), a != b, of the triangulation, or kNone (binary search: edges are sorted).
inline EdgeId find_edge(const FlatDt3& dt, VertexId a, VertexId b) {
  const std::array<VertexId, 2> key{std::min(a, b), std::max(a, b)};
  const auto it = std::lower_bound(dt.edge_v.begin(), dt.edge_v.end(), key);
  return it != dt.edge_v.end() && *it == key ? EdgeId(it - dt.edge_v.begin()) : kNone;
}
// The edge between corners i and j (i != j) of finite cell c: read from a facet that holds both,
// so no search over the edges (find_edge's binary search misses the cache at every step).
inline EdgeId cell_edge(const FlatDt3& dt, CellId c, int i, int j) {
  int k = 0;
  while (k == i || k == j) ++k;  // the facet opposite corner k holds corners i and j
  const TriangleId t = dt.cell_t[c][k];
  const auto& tv = dt.tri_v[t];
  const VertexId a = std::min(dt.cell_v[c][i], dt.cell_v[c][j]), b = std::max(dt.cell_v[c][i], dt.cell_v[c][j]);
  // tri_e's order: v0v1, v0v2, v1v2 of the ascending triangle.
  return dt.tri_e[t][a == tv[0] ? (b == tv[1] ? 0 : 1) : 2];
}
// The finite triangle with these vertices (ascending), or kNone: among those around its first edge.
inline TriangleId find_triangle(const FlatDt3& dt, const std::array<VertexId, 3>& v) {
  const EdgeId e = find_edge(dt, v[0], v[1]);
  if (e != kNone)
    for (TriangleId t : dt.triangles_around(e))
      if (dt.tri_v[t] == v) return t;
  return kNone;
}

// Delaunay triangulation of canonical 3D points (sorted, distinct). `threads` > 1 uses CGAL's
// parallel insertion (TBB); the triangulation is the same. Throws InputError when fewer than 4
// points are given or all are coplanar.
FlatDt3 delaunay_3d(std::span<const Point3> points, int threads = 1);

// A cell's corners (0..3) by ascending vertex id, the last two swapped when that is an odd
// permutation: an order of the vertex set alone that keeps a positive cell positive (how the
// canonical order stores a cell, and how a tile's certification reads one).
inline std::array<int, 4> ascending_even_order(const std::array<VertexId, 4>& ids) {
  std::array<int, 4> at{0, 1, 2, 3};
  std::sort(at.begin(), at.end(), [&](int a, int b) { return ids[a] < ids[b]; });
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += at[a] > at[b];
  if (inversions % 2) std::swap(at[2], at[3]);
  return at;
}

// The same structure from its cells alone (vertex ids into `points`, the infinite vertex
// points.size(), finite cells positively oriented), as the tiles deliver them: neighbours are
// found by matching facets. Throws std::logic_error when a facet is not shared by exactly two
// cells (the cells are not one triangulation).
FlatDt3 flat_dt3_from_cells(std::vector<Point3> points, std::vector<std::array<VertexId, 4>> cells);
// The neighbours alone (cell_n as in FlatDt3) of such cells over vertices 0..num_vertices - 1
// (num_vertices: the infinite one), for a pass that needs no triangles or edges; the same errors.
std::vector<std::array<CellId, 4>> cell_neighbours(std::span<const std::array<VertexId, 4>> cells,
                                                   VertexId num_vertices);
// The same with the neighbours known (cell_n as in FlatDt3, indices into `cells`).
FlatDt3 flat_dt3_from_cells(std::vector<Point3> points, std::vector<std::array<VertexId, 4>> cells,
                            std::vector<std::array<CellId, 4>> neighbours);

}  // namespace ishape
