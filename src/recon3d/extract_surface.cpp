#include "ishape/recon3d/extract_surface.h"

#include <algorithm>

namespace ishape {

std::vector<std::array<VertexId, 3>> extract_surface(const LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  // For a positively oriented cell (v0 v1 v2 v3), the facet opposite vertex i seen from outside
  // the cell is counter-clockwise in this order.
  static constexpr int kOutward[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::vector<std::array<VertexId, 3>> faces;
  for_each_surface_triangle(s, [&](TriangleId t) {
    const auto& c = dt.tri_c[t];
    const CellId in = s.outside[c[0]] ? c[1] : c[0];
    int i = 0;
    while (dt.cell_t[in][i] != t) ++i;
    std::array<VertexId, 3> f{dt.cell_v[in][kOutward[i][0]], dt.cell_v[in][kOutward[i][1]],
                              dt.cell_v[in][kOutward[i][2]]};
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    faces.push_back(f);
  });
  std::sort(faces.begin(), faces.end());
  return faces;
}

std::vector<VertexId> vertices_off_surface(const LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  std::vector<std::uint8_t> on(dt.num_vertices(), 0);
  for_each_surface_triangle(s, [&](TriangleId t) {
    for (VertexId v : dt.tri_v[t]) on[v] = 1;
  });
  std::vector<VertexId> off;
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (!on[v]) off.push_back(v);
  return off;
}

}  // namespace ishape
