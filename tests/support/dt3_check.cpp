#include "dt3_check.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

namespace ishape::test {

std::vector<bool> are_delaunay_facets(std::span<const Point3> points,
                                      std::span<const std::array<VertexId, 3>> triangles) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<VertexId, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb>;
  using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
  std::vector<std::pair<K::Point_3, VertexId>> in;
  for (VertexId i = 0; i < points.size(); ++i)
    in.emplace_back(K::Point_3(points[i].x, points[i].y, points[i].z), i);
  Dt dt(in.begin(), in.end());
  std::vector<Dt::Vertex_handle> handle(points.size());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) handle[v->info()] = v;
  std::vector<bool> out;
  for (const auto& t : triangles) {
    Dt::Cell_handle c;
    int i, j, k;
    out.push_back(dt.is_facet(handle[t[0]], handle[t[1]], handle[t[2]], c, i, j, k));
  }
  return out;
}

}  // namespace ishape::test
