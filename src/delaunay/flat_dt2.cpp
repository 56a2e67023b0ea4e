// Converts CGAL's Delaunay_triangulation_2 into FlatDt2 and frees it.
#include "ishape/delaunay/flat_dt2.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "ishape/core/errors.h"
#include "ishape/core/parallel.h"

namespace ishape {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexId, Kernel>;
using Fb = CGAL::Triangulation_face_base_with_info_2<TriangleId, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<Kernel, Tds>;


// Flattens a CGAL triangulation of exactly the canonical `points` (sorted, distinct) into `out`.
// CGAL's structure is freed on return.
void flatten(Dt& dt, std::span<const Point2> points, FlatDt2& out) {
  const VertexId n = VertexId(points.size());
  out.points.assign(points.begin(), points.end());
  const VertexId inf = n;
  {
    if (dt.dimension() < 2)
      throw InputError("all " + std::to_string(n) + " points are collinear");
    if (dt.number_of_vertices() != n)
      throw std::logic_error("delaunay_2d: triangulation and point set differ");
    // Vertex ids by binary search: the canonical points are sorted (x, then y).
    std::vector<Dt::Vertex_handle> vertices;
    vertices.reserve(n);
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      vertices.push_back(v);
    parallel_for_range(n, [&](std::size_t i) {
      const double x = vertices[i]->point().x(), y = vertices[i]->point().y();
      const auto it = std::lower_bound(points.begin(), points.end(), Point2{x, y},
                                       [](const Point2& a, const Point2& b) { return lex_less(a, b); });
      vertices[i]->info() = VertexId(it - points.begin());
    });
    dt.infinite_vertex()->info() = inf;
    // Triangle ids follow CGAL's face order, which is deterministic for a given input sequence
    // (CGAL's spatial sort shuffles with a fixed seed). No result depends on ids: every priority
    // and output order compares vertex tuples.
    TriangleId next = 0;
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = next++;
    out.tri_v.resize(next);
    out.tri_n.resize(next);
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) {
      const TriangleId t = f->info();
      for (int i = 0; i < 3; ++i) {
        out.tri_v[t][i] = f->vertex(i)->info();
        out.tri_n[t][i] = f->neighbor(i)->info();
      }
    }
    dt.clear();
  }
  const TriangleId nt = out.num_triangles();

  // Edges, numbered in triangle order: each finite edge a-b with a < b runs a -> b
  // counter-clockwise in exactly one of its two triangles, which numbers it. Counted per
  // triangle, offsets by prefix sum, then filled in parallel (every slot is written once).
  auto numbers = [&](TriangleId t, int i) {
    const VertexId a = out.tri_v[t][(i + 1) % 3], b = out.tri_v[t][(i + 2) % 3];
    return a < b && b != inf;
  };
  std::vector<EdgeId> first_edge(std::size_t(nt) + 1, 0);
  parallel_for_range(nt, [&](std::size_t t) {
    first_edge[t + 1] = EdgeId(numbers(TriangleId(t), 0) + numbers(TriangleId(t), 1) + numbers(TriangleId(t), 2));
  });
  for (TriangleId t = 0; t < nt; ++t) first_edge[t + 1] += first_edge[t];
  const EdgeId ne = first_edge[nt];
  out.tri_e.assign(nt, {kNone, kNone, kNone});
  out.edge_v.resize(ne);
  out.edge_t.resize(ne);
  out.edge_len2.resize(ne);
  parallel_for_range(nt, [&](std::size_t ti) {
    const TriangleId t = TriangleId(ti);
    EdgeId e = first_edge[t];
    for (int i = 0; i < 3; ++i) {
      if (!numbers(t, i)) continue;
      const VertexId a = out.tri_v[t][(i + 1) % 3], b = out.tri_v[t][(i + 2) % 3];
      const TriangleId u = out.tri_n[t][i];
      out.edge_v[e] = {a, b};
      out.edge_t[e] = {t, u};
      out.edge_len2[e] = squared_length(points[a], points[b]);
      out.tri_e[t][i] = e;
      for (int k = 0; k < 3; ++k)
        if (out.tri_n[u][k] == t) out.tri_e[u][k] = e;
      ++e;
    }
  });

  // Stars of the finite vertices.
  out.vertex_tri_begin.assign(std::size_t(n) + 1, 0);
  for (const auto& tv : out.tri_v)
    for (VertexId v : tv)
      if (v != inf) ++out.vertex_tri_begin[v + 1];
  for (std::size_t v = 0; v < n; ++v) out.vertex_tri_begin[v + 1] += out.vertex_tri_begin[v];
  out.vertex_tris.resize(out.vertex_tri_begin[n]);
  std::vector<std::uint32_t> fill(out.vertex_tri_begin.begin(), out.vertex_tri_begin.end() - 1);
  for (TriangleId t = 0; t < nt; ++t)
    for (VertexId v : out.tri_v[t])
      if (v != inf) out.vertex_tris[fill[v]++] = t;
}

template <class It>
void insert_points(Dt& dt, It first, It last) {
  std::vector<Kernel::Point_2> input;
  input.reserve(std::size_t(last - first));
  for (It it = first; it != last; ++it) input.emplace_back(it->x, it->y);
  dt.insert(input.begin(), input.end());  // spatially sorted insertion
}
}  // namespace

FlatDt2 delaunay_2d(std::span<const Point2> points) {
  if (points.size() < 3)
    throw InputError("only " + std::to_string(points.size()) + " point(s); at least 3 are needed");
  Dt dt;
  insert_points(dt, points.begin(), points.end());
  FlatDt2 out;
  flatten(dt, points, out);
  return out;
}

}  // namespace ishape
