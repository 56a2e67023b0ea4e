// Minimum Boundary Complex in 2D (thesis §3.1.2, Algorithm 1; ALGORITHMS.md §1.2).
#include "ishape/recon2d/bc0_2d.h"

#include <algorithm>

#include "ishape/core/union_find.h"

namespace ishape {

std::vector<EdgeId> edges_by_key(const FlatDt2& dt) {
  // Sort (length², vertex pair, id) records: contiguous keys sort several times faster than ids
  // with an indirect comparator.
  struct Rec {
    double len2;
    std::array<VertexId, 2> v;
    EdgeId e;
  };
  std::vector<Rec> recs(dt.num_edges());
  for (EdgeId e = 0; e < dt.num_edges(); ++e) recs[e] = {dt.edge_len2[e], dt.edge_v[e], e};
  std::sort(recs.begin(), recs.end(), [](const Rec& a, const Rec& b) {
    if (a.len2 != b.len2) return a.len2 < b.len2;
    return a.v < b.v;
  });
  std::vector<EdgeId> out(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) out[i] = recs[i].e;
  return out;
}

std::vector<EdgeId> emst_2d(const FlatDt2& dt, const std::vector<EdgeId>& by_key) {
  UnionFind uf(dt.num_vertices());
  std::vector<EdgeId> tree;
  tree.reserve(dt.num_vertices());
  for (EdgeId e : by_key) {
    if (uf.components() == 1) break;
    if (uf.unite(dt.edge_v[e][0], dt.edge_v[e][1])) tree.push_back(e);
  }
  std::sort(tree.begin(), tree.end());
  return tree;
}

std::vector<EdgeId> bc0_greedy_2d(const FlatDt2& dt, const std::vector<EdgeId>& by_key) {
  const VertexId n = dt.num_vertices();
  UnionFind uf(n);
  std::vector<std::uint8_t> degree(n, 0);
  std::size_t low_degree = n;  // vertices with degree < 2
  std::vector<EdgeId> bc;
  bc.reserve(2 * std::size_t(n));
  for (EdgeId e : by_key) {
    if (uf.components() == 1 && low_degree == 0) break;
    const auto [a, b] = dt.edge_v[e];
    const bool joins = uf.unite(a, b);
    if (!joins && degree[a] >= 2 && degree[b] >= 2) continue;
    bc.push_back(e);
    for (VertexId v : {a, b})
      if (degree[v] < 2 && ++degree[v] == 2) --low_degree;
  }
  std::sort(bc.begin(), bc.end());
  return bc;
}

std::vector<EdgeId> bc0_local_2d(const FlatDt2& dt, const std::vector<EdgeId>& by_key) {
  const VertexId n = dt.num_vertices();
  // Two smallest-key edges per vertex: the key scan meets each vertex's edges in key order.
  std::vector<std::uint8_t> taken(n, 0);
  std::vector<EdgeId> bc = emst_2d(dt, by_key);
  std::size_t open = n;
  for (EdgeId e : by_key) {
    if (open == 0) break;
    bool take = false;
    for (VertexId v : dt.edge_v[e])
      if (taken[v] < 2) {
        take = true;
        if (++taken[v] == 2) --open;
      }
    if (take) bc.push_back(e);
  }
  std::sort(bc.begin(), bc.end());
  bc.erase(std::unique(bc.begin(), bc.end()), bc.end());
  return bc;
}

}  // namespace ishape
