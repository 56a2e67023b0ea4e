// include/ishape/delaunay/flat_dt2.h
#pragma once
#include <array>
#include <span>
#include <vector>

#include "ishape/core/types.h"

namespace ishape {

// The 2D Delaunay triangulation as flat, index-based arrays (DESIGN.md §3). Built by CGAL with
// exact predicates and symbolic perturbation, so it is a unique function of the point set; the
// CGAL structure is freed once these arrays are filled.
//
// Vertices are the canonical point ids 0..n-1; the infinite vertex is `infinite_vertex()` == n.
// Every finite edge has exactly two triangles; those beyond the convex hull are infinite.
// Triangle and edge ids are deterministic for a given point set but carry no meaning: every
// priority and every output order compares vertex tuples, never ids.
struct FlatDt2 {
  std::vector<Point2> points;                  // by vertex id
  std::vector<std::array<VertexId, 3>> tri_v;  // counter-clockwise
  std::vector<std::array<TriangleId, 3>> tri_n;  // tri_n[t][i] is across the edge opposite tri_v[t][i]
  std::vector<std::array<EdgeId, 3>> tri_e;    // finite edge opposite tri_v[t][i], kNone if infinite

  std::vector<std::array<VertexId, 2>> edge_v;   // finite edges, edge_v[e][0] < edge_v[e][1]
  std::vector<std::array<TriangleId, 2>> edge_t; // the two triangles on each edge
  std::vector<double> edge_len2;                 // squared length, by squared_length()

  // Triangles around each finite vertex (CSR): vertex_tris[vertex_tri_begin[v] .. [v+1]).
  std::vector<std::uint32_t> vertex_tri_begin;
  std::vector<TriangleId> vertex_tris;

  VertexId num_vertices() const { return VertexId(points.size()); }
  VertexId infinite_vertex() const { return VertexId(points.size()); }
  TriangleId num_triangles() const { return TriangleId(tri_v.size()); }
  EdgeId num_edges() const { return EdgeId(edge_v.size()); }
  bool is_infinite(TriangleId t) const {
    const auto& v = tri_v[t];
    return v[0] == infinite_vertex() || v[1] == infinite_vertex() || v[2] == infinite_vertex();
  }
  std::span<const TriangleId> triangles_around(VertexId v) const {
    return {vertex_tris.data() + vertex_tri_begin[v], vertex_tris.data() + vertex_tri_begin[v + 1]};
  }
  // Edge keys (ALGORITHMS.md §0): squared length, then the vertex pair. A strict total order.
  bool edge_less(EdgeId a, EdgeId b) const {
    if (edge_len2[a] != edge_len2[b]) return edge_len2[a] < edge_len2[b];
    return edge_v[a] < edge_v[b];
  }
};

// Delaunay triangulation of canonical points (sorted, distinct). Throws InputError when fewer than
// 3 points are given or all are collinear.
FlatDt2 delaunay_2d(std::span<const Point2> points);


}  // namespace ishape
