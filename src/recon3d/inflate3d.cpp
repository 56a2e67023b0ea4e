#include "ishape/recon3d/inflate3d.h"

#include <cmath>
#include <queue>

namespace ishape {

Inflation3d inflate_3d(LabelState3d& s, const std::vector<VertexId>* candidates) {
  const FlatDt3& dt = *s.dt;
  const VertexId n = dt.num_vertices();
  Inflation3d r;
  std::vector<std::array<VertexId, 2>> scratch;
  std::vector<std::uint8_t> bad(n, 0);
  if (candidates) {
    for (VertexId v : *candidates)
      if (!bad[v] && surface_fan_status(s, v, scratch) == FanStatus::non_manifold)
        bad[v] = 1, ++r.non_manifold_before;
  } else {
    for (VertexId v : non_manifold_vertices(s)) bad[v] = 1, ++r.non_manifold_before;
  }
  // Σλ over the cell's facets on the surface, or -1 when it is no candidate.
  auto priority = [&](CellId q) -> double {
    if (!s.outside[q] || dt.is_infinite(q)) return -1;
    bool touches_bad = false;
    for (VertexId v : dt.cell_v[q]) touches_bad |= bad[v] != 0;
    if (!touches_bad) return -1;
    double sum = 0;
    bool any = false;
    for (int i = 0; i < 4; ++i)
      if (!s.outside[dt.cell_n[q][i]]) sum += std::sqrt(dt.tri_len2[dt.cell_t[q][i]]), any = true;
    return any ? sum : -1;
  };
  using Entry = std::pair<double, CellId>;
  auto later = [](const Entry& a, const Entry& b) {  // largest first, then smallest id
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> heap(later);
  // The priority of each cell's newest entry in the heap (-1: none), so that a cell is pushed
  // only when its priority changed: every move re-evaluates about a hundred cells around its
  // four vertices, and pushing them all let the heap grow to 1.4·10^8 entries on a dense sample.
  std::vector<double> queued(dt.num_cells(), -1);
  auto push = [&](double p, CellId q) {
    if (p < 0 || p == queued[q]) return;
    heap.push({p, q});
    queued[q] = p;
  };
  auto push_around = [&](VertexId v) {
    for (CellId q : dt.cells_around(v)) push(priority(q), q);
  };
  for (VertexId v = 0; v < n; ++v)
    if (bad[v]) push_around(v);
  while (!heap.empty()) {
    const auto [p, q] = heap.top();
    heap.pop();
    if (p == queued[q]) queued[q] = -1;
    const double now = priority(q);
    if (now < 0) continue;
    if (now != p) {
      push(now, q);
      continue;
    }
    s.outside[q] = 0;
    ++r.moves;
    for (VertexId v : dt.cell_v[q]) bad[v] = surface_fan_status(s, v, scratch) == FanStatus::non_manifold;
    for (VertexId v : dt.cell_v[q]) push_around(v);  // neighbours' priorities changed too
  }
  for (VertexId v = 0; v < n; ++v) r.non_manifold_after += bad[v];
  return r;
}

}  // namespace ishape
