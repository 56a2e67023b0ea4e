#include <cmath>
#include <numbers>

#include "ishape/recon3d/edge_walk.h"
#include "ishape/recon3d/hole_cover3d.h"

namespace ishape {

namespace {
struct Partner {
  CellId mine;       // the cell of the deflated triangle the walk started in
  TriangleId other;  // the wall met
  CellId theirs;     // its cell on the walker's side
};

CellId other_cell(const FlatDt3& dt, TriangleId t, CellId c) {
  return dt.tri_c[t][0] == c ? dt.tri_c[t][1] : dt.tri_c[t][0];
}
}  // namespace

std::vector<CellId> orient_deflated_walls(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                                          std::span<const std::uint8_t> outside) {
  const TriangleId nt = dt.num_triangles();
  std::vector<CellId> inside(nt, kNone);
  std::vector<TriangleId> deflated;
  for (TriangleId t = 0; t < nt; ++t) {
    if (!wall[t]) continue;
    const auto& c = dt.tri_c[t];
    if (outside[c[0]] && outside[c[1]]) deflated.push_back(t);
    else if (outside[c[0]] != outside[c[1]]) inside[t] = outside[c[0]] ? c[1] : c[0];
  }
  // Partners: per edge, the flatter of the two walks (ties: the walk from the first cell).
  std::vector<Partner> partners(deflated.size() * 3);
  for (std::size_t k = 0; k < deflated.size(); ++k) {
    const TriangleId t = deflated[k];
    const auto& v = dt.tri_v[t];
    const std::array<std::array<VertexId, 2>, 3> edges{{{v[0], v[1]}, {v[0], v[2]}, {v[1], v[2]}}};
    for (int e = 0; e < 3; ++e) {
      Partner best{};
      double best_dev = INFINITY;
      for (CellId q : dt.tri_c[t]) {
        const EdgeWalkEnd w = walk_to_wall(dt, wall, t, edges[e][0], edges[e][1], q, true);
        const double dev = std::abs(w.angle - std::numbers::pi);
        if (dev < best_dev) best_dev = dev, best = {q, w.wall, w.cell};
      }
      partners[3 * k + e] = best;
    }
  }
  // Synchronous layers: every vote of a layer reads the sides known before it.
  std::vector<std::uint8_t> pending(deflated.size(), 1);
  std::vector<std::pair<std::size_t, CellId>> decided;
  for (;;) {
    decided.clear();
    for (std::size_t k = 0; k < deflated.size(); ++k) {
      if (!pending[k]) continue;
      const TriangleId t = deflated[k];
      int votes_first = 0, votes_second = 0;  // for tri_c[t][0] / [1] being inside
      for (int e = 0; e < 3; ++e) {
        const Partner& p = partners[3 * k + e];
        if (inside[p.other] == kNone) continue;
        const CellId in = inside[p.other] == p.theirs ? p.mine : other_cell(dt, t, p.mine);
        (in == dt.tri_c[t][0] ? votes_first : votes_second)++;
      }
      if (votes_first != votes_second)
        decided.push_back({k, dt.tri_c[t][votes_first > votes_second ? 0 : 1]});
    }
    if (decided.empty()) break;
    for (const auto& [k, c] : decided) inside[deflated[k]] = c, pending[k] = 0;
  }
  return inside;
}

}  // namespace ishape
