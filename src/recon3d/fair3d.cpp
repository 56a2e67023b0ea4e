#include "ishape/recon3d/fair3d.h"

#include <deque>

#include "ishape/recon3d/sculpt3d.h"

namespace ishape {


Fairing3d fair_3d(LabelState3d& s, double min_gain) {
  const FlatDt3& dt = *s.dt;
  Fairing3d r;
  r.mean_curvature_before = surface_mean_curvature(s);
  std::vector<std::array<VertexId, 2>> scratch;
  std::deque<EdgeId> work;
  std::vector<std::uint8_t> queued(dt.num_edges(), 0);
  for_each_surface_triangle(s, [&](TriangleId t) {
    for (EdgeId e : dt.tri_e[t]) queued[e] = 1;
  });
  for (EdgeId e = 0; e < dt.num_edges(); ++e)
    if (queued[e]) work.push_back(e);
  while (!work.empty()) {
    const EdgeId e = work.front();
    work.pop_front();
    queued[e] = 0;
    TriangleId pair[2];
    int k = 0;
    for (TriangleId t : dt.triangles_around(e))
      if (s.on_surface(t)) {
        if (k < 2) pair[k] = t;
        ++k;
      }
    if (k != 2) continue;
    CellId q = kNone;  // the cell with both triangles as faces
    for (CellId a : dt.tri_c[pair[0]])
      for (CellId b : dt.tri_c[pair[1]])
        if (a == b && !dt.is_infinite(a)) q = a;
    if (q == kNone) continue;
    int on = 0;
    for (int i = 0; i < 4; ++i) on += s.outside[dt.cell_n[q][i]] != s.outside[q];
    if (on != 2) continue;
    const auto& v = dt.cell_v[q];
    std::array<EdgeId, 6> edges;
    int m = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edges[m++] = cell_edge(dt, q, i, j);
    const VertexId x = dt.edge_v[e][0], y = dt.edge_v[e][1];
    int o[2], n = 0;  // the corners off e
    for (int i = 0; i < 4; ++i)
      if (v[i] != x && v[i] != y) o[n++] = i;
    bool opposite_on_surface = false;
    for (TriangleId t : dt.triangles_around(cell_edge(dt, q, o[0], o[1])))
      opposite_on_surface = opposite_on_surface || s.on_surface(t);
    if (opposite_on_surface) continue;
    double before = 0, after = 0;
    bool valid = true;
    for (EdgeId f : edges) {
      const auto h = surface_edge_curvature(s, f);
      if (!h) valid = false;
      else before += *h;
    }
    if (!valid) continue;
    s.outside[q] = !s.outside[q];
    for (EdgeId f : edges) {
      const auto h = surface_edge_curvature(s, f);
      if (!h) valid = false;
      else after += *h;
    }
    // The gain first: the fan test of the four vertices is the costly part, and most candidate
    // flips fail the gain.
    valid = valid && after < before - 1e-12 * (1 + before) && after <= (1 - min_gain) * before;
    for (VertexId w : v) valid = valid && surface_fan_status(s, w, scratch) == FanStatus::one_fan;
    if (!valid) {
      s.outside[q] = !s.outside[q];
      continue;
    }
    ++r.flips;
    for (EdgeId f : edges)
      if (!queued[f]) queued[f] = 1, work.push_back(f);
  }
  r.mean_curvature_after = surface_mean_curvature(s);
  return r;
}

}  // namespace ishape
