#include "ishape/recon2d/extract_polygon.h"

#include <stdexcept>

namespace ishape {

std::vector<VertexId> boundary_cycle(const LabelState2d& s) {
  const FlatDt2& dt = s.dt();
  std::vector<VertexId> next(dt.num_vertices(), kNone);
  std::size_t edges = 0;
  VertexId start = kNone;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t) {
    if (!s.inside(t)) continue;
    for (int i = 0; i < 3; ++i) {
      if (s.inside(dt.tri_n[t][i])) continue;
      // Triangles are counter-clockwise, so this edge has the inside on its left.
      const VertexId a = dt.tri_v[t][(i + 1) % 3];
      const VertexId b = dt.tri_v[t][(i + 2) % 3];
      if (next[a] != kNone) throw std::logic_error("boundary is not manifold at a vertex");
      next[a] = b;
      ++edges;
      if (a < start || start == kNone) start = a;
    }
  }
  if (edges < 3) throw std::logic_error("boundary has fewer than 3 edges");
  std::vector<VertexId> cycle;
  cycle.reserve(edges);
  VertexId v = start;
  do {
    cycle.push_back(v);
    v = next[v];
    if (v == kNone || cycle.size() > edges) throw std::logic_error("boundary is not a cycle");
  } while (v != start);
  if (cycle.size() != edges) throw std::logic_error("boundary has more than one cycle");
  return cycle;
}

}  // namespace ishape
