// Minimum Boundary Complex in 2D (thesis §3.1.2, Algorithm 1; ALGORITHMS.md §1.2).
#include "ishape/recon2d/bc0_2d.h"

#include <algorithm>
#include <cstdint>

#include "ishape/core/parallel.h"
#include "ishape/core/radix_sort.h"
#include "ishape/core/union_find.h"

namespace ishape {

namespace {
// An edge with its key, contiguous so sorting and partitioning touch one array.
struct KeyedEdge {
  double len2;
  std::array<VertexId, 2> v;
  EdgeId e;
  bool operator<(const KeyedEdge& o) const {
    if (len2 != o.len2) return len2 < o.len2;
    return v < o.v;
  }
};

// Whether the vertex c opposite edge a-b lies clearly inside the circle with diameter a-b
// (angle acb obtuse by a margin far above rounding error). Then a-b is strictly the longest edge
// of triangle abc and, by the cycle property, not in the EMST. The margin makes the filter
// conservative: an edge it keeps may be non-Gabriel, an edge it drops never is in the EMST.
bool clearly_inside_diametral_circle(const Point2& a, const Point2& b, const Point2& c) {
  const double ux = a.x - c.x, uy = a.y - c.y, vx = b.x - c.x, vy = b.y - c.y;
  const double dot = ux * vx + uy * vy;
  return dot < -1e-9 * (ux * ux + uy * uy + vx * vx + vy * vy);
}
void sort_by_key(std::vector<KeyedEdge>& k) {
  sort_by_length_key(k, [](const KeyedEdge& x) { return x.len2; },
                     [](const KeyedEdge& a, const KeyedEdge& b) { return a.v < b.v; });
}
}  // namespace

std::vector<EdgeId> edges_by_key(const FlatDt2& dt) {
  std::vector<KeyedEdge> k(dt.num_edges());
  for (EdgeId e = 0; e < dt.num_edges(); ++e) k[e] = {dt.edge_len2[e], dt.edge_v[e], e};
  sort_by_key(k);
  std::vector<EdgeId> out(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) out[i] = k[i].e;
  return out;
}

std::vector<EdgeId> emst_2d(const FlatDt2& dt) {
  // Kruskal over the Delaunay edges that may be Gabriel edges (EMST ⊆ Gabriel graph): on curve
  // samples that is about 40% of them, and the result equals Kruskal over all edges.
  std::vector<std::uint8_t> keep(dt.num_edges());
  parallel_for_range(dt.num_edges(), [&](std::size_t e) {
    const auto [a, b] = dt.edge_v[e];
    bool drop = false;
    for (TriangleId t : dt.edge_t[e]) {
      if (dt.is_infinite(t)) continue;
      VertexId c = dt.tri_v[t][0] ^ dt.tri_v[t][1] ^ dt.tri_v[t][2] ^ a ^ b;  // the third vertex
      if (clearly_inside_diametral_circle(dt.points[a], dt.points[b], dt.points[c])) drop = true;
    }
    keep[e] = !drop;
  });
  std::vector<KeyedEdge> k;
  k.reserve(dt.num_vertices() * std::size_t(2));
  for (EdgeId e = 0; e < dt.num_edges(); ++e)
    if (keep[e]) k.push_back({dt.edge_len2[e], dt.edge_v[e], e});
  sort_by_key(k);
  UnionFind uf(dt.num_vertices());
  std::vector<EdgeId> tree;
  tree.reserve(dt.num_vertices());
  for (const KeyedEdge& x : k) {
    if (uf.components() == 1) break;
    if (uf.unite(x.v[0], x.v[1])) tree.push_back(x.e);
  }
  std::sort(tree.begin(), tree.end());
  return tree;
}

std::vector<EdgeId> bc0_greedy_2d(const FlatDt2& dt) {
  const VertexId n = dt.num_vertices();
  UnionFind uf(n);
  std::vector<std::uint8_t> degree(n, 0);
  std::size_t low_degree = n;  // vertices with degree < 2
  std::vector<EdgeId> bc;
  bc.reserve(2 * std::size_t(n));
  for (EdgeId e : edges_by_key(dt)) {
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

std::vector<EdgeId> bc0_local_2d(const FlatDt2& dt) {
  const VertexId n = dt.num_vertices();
  std::vector<std::uint8_t> in_bc(dt.num_edges(), 0);
  for (EdgeId e : emst_2d(dt)) in_bc[e] = 1;
  // The two smallest-key edges at each vertex, by one streaming pass over the edges; the keys
  // ride along so comparisons do not reach back into the edge arrays.
  struct Best {
    double len2[2];
    EdgeId e[2] = {kNone, kNone};
  };
  std::vector<Best> best(n);
  for (EdgeId e = 0; e < dt.num_edges(); ++e) {
    const double k = dt.edge_len2[e];
    for (VertexId v : dt.edge_v[e]) {
      Best& b = best[v];
      auto before = [&](int i) {
        return b.e[i] == kNone || k < b.len2[i] || (k == b.len2[i] && dt.edge_v[e] < dt.edge_v[b.e[i]]);
      };
      if (before(0)) {
        b.e[1] = b.e[0], b.len2[1] = b.len2[0];
        b.e[0] = e, b.len2[0] = k;
      } else if (before(1)) {
        b.e[1] = e, b.len2[1] = k;
      }
    }
  }
  for (const Best& b : best) in_bc[b.e[0]] = in_bc[b.e[1]] = 1;
  std::vector<EdgeId> bc;
  bc.reserve(2 * std::size_t(n));
  for (EdgeId e = 0; e < dt.num_edges(); ++e)
    if (in_bc[e]) bc.push_back(e);
  return bc;
}

std::vector<std::array<VertexId, 2>> vertex_pairs(const FlatDt2& dt, const std::vector<EdgeId>& ids) {
  std::vector<std::array<VertexId, 2>> pairs;
  pairs.reserve(ids.size());
  for (EdgeId e : ids) pairs.push_back(dt.edge_v[e]);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace ishape
