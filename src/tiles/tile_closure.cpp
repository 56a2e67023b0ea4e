// The closure's part of a tile (TileClosure, tile_store.h): read from the triangulation once, so
// that the closure rounds walk a small graph instead of rebuilding the triangulation each round.
#include <algorithm>
#include <stdexcept>

#include "tile_state.h"

namespace ishape::tiles_internal {

TileClosure closure_of(const TileDelaunay& td, std::span<const TriangleId> spanning, std::uint32_t grid_tile) {
  const FlatDt3& dt = td.dt;
  TileClosure c;
  c.tile = grid_tile;
  auto owned = [&](TriangleId u) { return td.owned[dt.tri_v[u][0]] != 0; };
  // The two smallest-key triangles around each edge of an owned triangle (the closure's rule,
  // ALGORITHMS.md §3.2), from the exact stars the tile holds there.
  std::vector<std::array<TriangleId, 2>> pick(dt.num_edges(), {kNone, kNone});
  std::vector<bool> picked(dt.num_edges(), false);
  std::vector<bool> node(dt.num_triangles(), false);
  for (TriangleId u : spanning) node[u] = true;
  for (TriangleId u = 0; u < dt.num_triangles(); ++u) {
    if (!owned(u)) continue;
    for (EdgeId e : dt.tri_e[u]) {
      if (picked[e]) continue;
      picked[e] = true;
      TriangleId b0 = kNone, b1 = kNone;
      for (TriangleId w : dt.triangles_around(e)) {
        if (b0 == kNone || dt.triangle_less(w, b0)) b1 = b0, b0 = w;
        else if (b1 == kNone || dt.triangle_less(w, b1)) b1 = w;
      }
      pick[e] = {b0, b1};
      // A pick is around one of its own edges, whose star the tile holds when it owns the pick.
      for (TriangleId w : {b0, b1})
        if (w != kNone && owned(w)) node[w] = true;
    }
  }
  std::vector<std::pair<Triple, TriangleId>> nodes, foreign;
  for (TriangleId u = 0; u < dt.num_triangles(); ++u)
    if (node[u]) nodes.push_back({global_triple(td, u), u});
  std::sort(nodes.begin(), nodes.end());
  std::vector<std::uint32_t> ref(dt.num_triangles(), kNone);  // local triangle -> pick value
  for (std::uint32_t i = 0; i < nodes.size(); ++i) ref[nodes[i].second] = i;
  for (const auto& [g, u] : nodes)
    for (EdgeId e : dt.tri_e[u])
      for (TriangleId w : pick[e])
        if (w != kNone && !owned(w) && ref[w] == kNone) ref[w] = 0, foreign.push_back({global_triple(td, w), w});
  std::sort(foreign.begin(), foreign.end());
  for (std::uint32_t i = 0; i < foreign.size(); ++i) ref[foreign[i].second] = TileClosure::kForeign | i;
  if (nodes.size() >= TileClosure::kForeign || foreign.size() >= TileClosure::kForeign)
    throw std::length_error("tiled BC0: a tile's closure table exceeds 2^31 triangles");
  // The nodes' edges, numbered as they are first met.
  std::vector<std::uint32_t> edge_index(dt.num_edges(), kNone);
  c.nodes.reserve(nodes.size());
  c.node_edges.reserve(nodes.size());
  for (const auto& [g, u] : nodes) {
    c.nodes.push_back(g);
    std::array<std::uint32_t, 3> edges;
    for (int k = 0; k < 3; ++k) {
      const EdgeId e = dt.tri_e[u][k];
      if (edge_index[e] == kNone) {
        edge_index[e] = std::uint32_t(c.picks.size());
        c.picks.push_back({pick[e][0] == kNone ? kNone : ref[pick[e][0]], pick[e][1] == kNone ? kNone : ref[pick[e][1]]});
      }
      edges[k] = edge_index[e];
    }
    c.node_edges.push_back(edges);
  }
  c.foreign.reserve(foreign.size());
  for (const auto& [g, u] : foreign) c.foreign.push_back(g);
  return c;
}

std::vector<Candidate> candidates_of(const TileDelaunay& td, std::span<const TriangleId> spanning) {
  std::vector<Candidate> out;
  out.reserve(spanning.size());
  for (TriangleId u : spanning) out.push_back({td.dt.tri_len2[u], global_triple(td, u)});
  return out;
}

}  // namespace ishape::tiles_internal
