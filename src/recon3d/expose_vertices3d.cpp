#include "ishape/recon3d/expose_vertices3d.h"

namespace ishape {

std::size_t expose_buried_vertices(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  const VertexId n = dt.num_vertices();
  std::vector<std::uint8_t> on(n, 0);
  auto mark = [&] {
    std::fill(on.begin(), on.end(), 0);
    for (TriangleId t = 0; t < dt.num_triangles(); ++t)
      if (s.on_surface(t))
        for (VertexId v : dt.tri_v[t]) on[v] = 1;
  };
  mark();
  std::size_t moved = 0;
  for (bool again = true; again;) {
    again = false;
    for (VertexId v = 0; v < n; ++v) {
      if (on[v]) continue;
      for (CellId c : dt.cells_around(v)) {
        if (s.outside[c]) continue;
        int surface = 0, facet = -1;
        for (int i = 0; i < 4; ++i)
          if (s.outside[dt.cell_n[c][i]]) ++surface, facet = i;
        if (surface != 1 || dt.cell_v[c][facet] != v) continue;
        s.outside[c] = 1;
        ++moved;
        for (VertexId w : dt.cell_v[c]) on[w] = 1;
        again = true;
        break;
      }
    }
  }
  return moved;
}

}  // namespace ishape
