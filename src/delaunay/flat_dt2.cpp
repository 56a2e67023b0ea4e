// Converts CGAL's Delaunay_triangulation_2 into FlatDt2 and frees it.
#include "ishape/delaunay/flat_dt2.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <numeric>
#include <string>

#include "ishape/core/errors.h"

namespace ishape {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexId, Kernel>;
using Fb = CGAL::Triangulation_face_base_with_info_2<TriangleId, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
}  // namespace

FlatDt2 delaunay_2d(std::span<const Point2> points) {
  const VertexId n = VertexId(points.size());
  if (n < 3) throw InputError("only " + std::to_string(n) + " point(s); at least 3 are needed");
  FlatDt2 out;
  out.points.assign(points.begin(), points.end());
  const VertexId inf = n;

  std::vector<std::array<VertexId, 3>> raw_v;
  std::vector<std::array<TriangleId, 3>> raw_n;
  {
    std::vector<std::pair<Kernel::Point_2, VertexId>> input;
    input.reserve(n);
    for (VertexId i = 0; i < n; ++i) input.emplace_back(Kernel::Point_2(points[i].x, points[i].y), i);
    Dt dt;
    dt.insert(input.begin(), input.end());  // spatially sorted insertion
    if (dt.dimension() < 2)
      throw InputError("all " + std::to_string(n) + " points are collinear");
    dt.infinite_vertex()->info() = inf;
    TriangleId next = 0;
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = next++;
    raw_v.resize(next);
    raw_n.resize(next);
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) {
      const TriangleId t = f->info();
      for (int i = 0; i < 3; ++i) {
        raw_v[t][i] = f->vertex(i)->info();
        raw_n[t][i] = f->neighbor(i)->info();
      }
    }
  }  // CGAL structure freed here

  // Canonical triangle order: rotate each triangle so its smallest vertex comes first (keeps the
  // orientation), then sort triangles by their vertex triple.
  const TriangleId nt = TriangleId(raw_v.size());
  for (TriangleId t = 0; t < nt; ++t) {
    int r = 0;
    for (int i = 1; i < 3; ++i)
      if (raw_v[t][i] < raw_v[t][r]) r = i;
    std::rotate(raw_v[t].begin(), raw_v[t].begin() + r, raw_v[t].end());
    std::rotate(raw_n[t].begin(), raw_n[t].begin() + r, raw_n[t].end());
  }
  std::vector<TriangleId> order(nt);
  std::iota(order.begin(), order.end(), TriangleId{0});
  std::sort(order.begin(), order.end(), [&](TriangleId a, TriangleId b) { return raw_v[a] < raw_v[b]; });
  std::vector<TriangleId> rank(nt);
  for (TriangleId i = 0; i < nt; ++i) rank[order[i]] = i;
  out.tri_v.resize(nt);
  out.tri_n.resize(nt);
  for (TriangleId i = 0; i < nt; ++i) {
    out.tri_v[i] = raw_v[order[i]];
    for (int k = 0; k < 3; ++k) out.tri_n[i][k] = rank[raw_n[order[i]][k]];
  }
  raw_v.clear();
  raw_v.shrink_to_fit();
  raw_n.clear();
  raw_n.shrink_to_fit();

  // Edges: each finite edge is numbered from the triangle whose id is smaller, which makes edge
  // ids canonical too.
  out.tri_e.assign(nt, {kNone, kNone, kNone});
  out.edge_v.reserve(3 * std::size_t(n));
  out.edge_t.reserve(3 * std::size_t(n));
  for (TriangleId t = 0; t < nt; ++t) {
    for (int i = 0; i < 3; ++i) {
      const VertexId a = out.tri_v[t][(i + 1) % 3];
      const VertexId b = out.tri_v[t][(i + 2) % 3];
      if (a == inf || b == inf) continue;
      const TriangleId u = out.tri_n[t][i];
      if (u < t) continue;  // numbered from u already
      const EdgeId e = EdgeId(out.edge_v.size());
      out.edge_v.push_back({std::min(a, b), std::max(a, b)});
      out.edge_t.push_back({t, u});
      out.tri_e[t][i] = e;
      // find the index of this edge in u
      for (int k = 0; k < 3; ++k)
        if (out.tri_n[u][k] == t) out.tri_e[u][k] = e;
    }
  }
  out.edge_len2.resize(out.edge_v.size());
  for (EdgeId e = 0; e < out.num_edges(); ++e)
    out.edge_len2[e] = squared_length(points[out.edge_v[e][0]], points[out.edge_v[e][1]]);

  // Vertex stars.
  out.vertex_tri_begin.assign(std::size_t(n) + 2, 0);
  for (const auto& tv : out.tri_v)
    for (VertexId v : tv) ++out.vertex_tri_begin[v + 1];
  for (std::size_t v = 0; v + 1 < out.vertex_tri_begin.size(); ++v)
    out.vertex_tri_begin[v + 1] += out.vertex_tri_begin[v];
  out.vertex_tris.resize(out.vertex_tri_begin.back());
  std::vector<std::uint32_t> fill(out.vertex_tri_begin.begin(), out.vertex_tri_begin.end() - 1);
  for (TriangleId t = 0; t < nt; ++t)
    for (VertexId v : out.tri_v[t]) out.vertex_tris[fill[v]++] = t;
  // Keep the stars of the finite vertices only (the infinite vertex's star is the last range).
  out.vertex_tri_begin.resize(std::size_t(n) + 1);
  out.vertex_tris.resize(out.vertex_tri_begin.back());
  return out;
}

}  // namespace ishape
