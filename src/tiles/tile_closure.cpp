// The closure's part of a tile (TileClosure, tile_store.h): read from the triangulation once, so
// that the closure rounds walk a small graph instead of rebuilding the triangulation each round.
#include <algorithm>
#include <stdexcept>

#include "ishape/core/parallel.h"
#include "tile_state.h"

namespace ishape::tiles_internal {

namespace {
// Distinct triangles in the order of their vertex triples, which is that of their global triples
// too (local ids ascend with the global ones): counted by smallest vertex, then each vertex's few
// ordered by the other two. A comparison sort of the (global triple, triangle) pairs took 2.1 s
// of closure_of's 5.8 s on a tile of 1.8·10^6 points (session 27).
void sort_by_triple(const FlatDt3& dt, std::vector<TriangleId>& ids) {
  std::vector<std::uint32_t> start(std::size_t(dt.num_vertices()) + 1, 0);
  for (TriangleId u : ids) ++start[dt.tri_v[u][0] + 1];
  for (VertexId v = 0; v < dt.num_vertices(); ++v) start[v + 1] += start[v];
  std::vector<TriangleId> sorted(ids.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (TriangleId u : ids) sorted[fill[dt.tri_v[u][0]]++] = u;
  }
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1],
              [&](TriangleId a, TriangleId b) { return dt.tri_v[a] < dt.tri_v[b]; });
  ids.swap(sorted);
}
}  // namespace

TileClosure closure_of(const TileDelaunay& td, std::span<const TriangleId> spanning, std::uint32_t grid_tile) {
  const FlatDt3& dt = td.dt;
  TileClosure c;
  c.tile = grid_tile;
  auto owned = [&](TriangleId u) { return td.owned[dt.tri_v[u][0]] != 0; };
  // The two smallest-key triangles around each edge of an owned triangle (the closure's rule,
  // ALGORITHMS.md §3.2), from the exact stars the tile holds there; in parallel, as a tile much
  // larger than the others runs alone at the end of the phase.
  std::vector<std::array<TriangleId, 2>> pick(dt.num_edges(), {kNone, kNone});
  std::vector<std::uint8_t> picked(dt.num_edges(), 0);
  for (TriangleId u = 0; u < dt.num_triangles(); ++u)
    if (owned(u))
      for (EdgeId e : dt.tri_e[u]) picked[e] = 1;
  parallel_for_range(dt.num_edges(), [&](std::size_t e) {
    if (!picked[e]) return;
    TriangleId b0 = kNone, b1 = kNone;
    for (TriangleId w : dt.triangles_around(EdgeId(e))) {
      if (b0 == kNone || dt.triangle_less(w, b0)) b1 = b0, b0 = w;
      else if (b1 == kNone || dt.triangle_less(w, b1)) b1 = w;
    }
    pick[e] = {b0, b1};
  });
  std::vector<bool> node(dt.num_triangles(), false);
  for (TriangleId u : spanning) node[u] = true;
  // A pick is around one of its own edges, whose star the tile holds when it owns the pick.
  for (EdgeId e = 0; e < dt.num_edges(); ++e)
    if (picked[e])
      for (TriangleId w : pick[e])
        if (w != kNone && owned(w)) node[w] = true;
  std::vector<TriangleId> nodes, foreign;  // local triangles, by global triple
  for (TriangleId u = 0; u < dt.num_triangles(); ++u)
    if (node[u]) nodes.push_back(u);
  sort_by_triple(dt, nodes);
  std::vector<std::uint32_t> ref(dt.num_triangles(), kNone);  // local triangle -> pick value
  for (std::uint32_t i = 0; i < nodes.size(); ++i) ref[nodes[i]] = i;
  for (TriangleId u : nodes)
    for (EdgeId e : dt.tri_e[u])
      for (TriangleId w : pick[e])
        if (w != kNone && !owned(w) && ref[w] == kNone) ref[w] = 0, foreign.push_back(w);
  sort_by_triple(dt, foreign);
  for (std::uint32_t i = 0; i < foreign.size(); ++i) ref[foreign[i]] = TileClosure::kForeign | i;
  if (nodes.size() >= TileClosure::kForeign || foreign.size() >= TileClosure::kForeign)
    throw std::length_error("tiled BC0: a tile's closure table exceeds 2^31 triangles");
  // The nodes' edges, numbered as they are first met.
  std::vector<std::uint32_t> edge_index(dt.num_edges(), kNone);
  c.nodes.reserve(nodes.size());
  c.node_edges.reserve(nodes.size());
  for (TriangleId u : nodes) {
    c.nodes.push_back(global_triple(td, u));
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
  for (TriangleId w : foreign) c.foreign.push_back(global_triple(td, w));
  return c;
}

std::vector<Candidate> candidates_of(const TileDelaunay& td, std::span<const TriangleId> spanning) {
  std::vector<Candidate> out;
  out.reserve(spanning.size());
  for (TriangleId u : spanning) out.push_back({td.dt.tri_len2[u], global_triple(td, u)});
  return out;
}

}  // namespace ishape::tiles_internal
