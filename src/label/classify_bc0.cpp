#include "ishape/label/classify_bc0.h"

#include <algorithm>

#include "ishape/core/parallel.h"
#include "ishape/core/union_find.h"

namespace ishape {

namespace {
// Number of groups among `nodes` (local indices) joined by `links` (pairs of local indices).
int count_groups(std::vector<std::uint32_t>& parent, int nodes,
                 const std::vector<std::pair<int, int>>& links, const std::vector<char>& counted) {
  parent.resize(nodes);
  for (int i = 0; i < nodes; ++i) parent[i] = i;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (auto [a, b] : links) parent[find(a)] = find(b);
  int groups = 0;
  for (int i = 0; i < nodes; ++i) groups += counted[i] && find(i) == std::uint32_t(i);
  return groups;
}
}  // namespace

Bc0Classification classify_bc0(const FlatDt3& dt, std::span<const TriangleId> bc) {
  Bc0Classification r;
  const CellId nc = dt.num_cells();
  std::vector<std::uint8_t> is_bc(dt.num_triangles(), 0);
  for (TriangleId t : bc) is_bc[t] = 1;

  // C_ext: flood from the infinite cells across non-BC facets (infinite facets are never BC).
  r.outside.assign(nc, 0);
  std::vector<CellId> stack;
  for (CellId c = 0; c < nc; ++c)
    if (dt.is_infinite(c)) r.outside[c] = 1, stack.push_back(c);
  while (!stack.empty()) {
    const CellId c = stack.back();
    stack.pop_back();
    for (int i = 0; i < 4; ++i) {
      const TriangleId t = dt.cell_t[c][i];
      if (t != kNone && is_bc[t]) continue;
      const CellId d = dt.cell_n[c][i];
      if (!r.outside[d]) r.outside[d] = 1, stack.push_back(d);
    }
  }
  for (auto o : r.outside) r.outside_cells += o;

  // Deflated triangles.
  r.triangle_deflated.resize(bc.size());
  for (std::size_t k = 0; k < bc.size(); ++k) {
    const auto& c = dt.tri_c[bc[k]];
    r.triangle_deflated[k] = r.outside[c[0]] && r.outside[c[1]];
    r.deflated_triangles += r.triangle_deflated[k];
  }

  // Deflated edges: outside arcs around each BC edge.
  std::vector<std::uint8_t> is_bc_edge(dt.num_edges(), 0);
  for (TriangleId t : bc)
    for (EdgeId e : dt.tri_e[t]) is_bc_edge[e] = 1;
  r.edge_deflated.assign(dt.num_edges(), 0);
  parallel_for_range(dt.num_edges(), [&](std::size_t e) {
    if (!is_bc_edge[e]) return;
    thread_local std::vector<CellId> cells;
    thread_local std::vector<std::pair<int, int>> links;
    thread_local std::vector<char> counted;
    thread_local std::vector<std::uint32_t> parent;
    cells.clear(), links.clear(), counted.clear();
    auto local = [&](CellId c) {
      auto it = std::find(cells.begin(), cells.end(), c);
      if (it != cells.end()) return int(it - cells.begin());
      cells.push_back(c);
      counted.push_back(r.outside[c]);
      return int(cells.size() - 1);
    };
    for (TriangleId t : dt.triangles_around(EdgeId(e))) {
      const int a = local(dt.tri_c[t][0]), b = local(dt.tri_c[t][1]);
      if (!is_bc[t]) links.emplace_back(a, b);
    }
    // The ring around an edge also crosses infinite facets (between infinite cells), which are
    // not in the edge's triangle list: join infinite cells of the ring to each other.
    int first_inf = -1;
    for (int i = 0; i < int(cells.size()); ++i)
      if (dt.is_infinite(cells[i])) {
        if (first_inf < 0) first_inf = i;
        else links.emplace_back(first_inf, i);
      }
    r.edge_deflated[e] = count_groups(parent, int(cells.size()), links, counted) > 1;
  });
  for (auto d : r.edge_deflated) r.deflated_edges += d;

  // Per vertex: the outside groups of its star (joined through non-BC facets containing v), and
  // the umbrellas: the closed fans of BC triangles bounding those groups. A side (c, i) is facet i
  // of an outside cell c that contains v and is a BC triangle; walking around an edge v-a of it
  // through outside cells (across non-BC facets) reaches the next side of the same fan.
  r.outside_groups.assign(dt.num_vertices(), 0);
  r.umbrellas.assign(dt.num_vertices(), 0);
  parallel_for_range(dt.num_vertices(), [&](std::size_t vi) {
    const VertexId v = VertexId(vi);
    const auto star = dt.cells_around(v);
    thread_local std::vector<std::pair<int, int>> links;
    thread_local std::vector<char> counted;
    thread_local std::vector<std::uint32_t> parent;
    thread_local std::vector<std::pair<CellId, int>> sides;
    // Local index of each star cell, in a per-thread array over all cells (reset after use), so
    // finding a neighbour's index is O(1).
    thread_local std::vector<std::int32_t> local;
    if (local.size() != nc) local.assign(nc, -1);
    for (std::size_t k = 0; k < star.size(); ++k) local[star[k]] = std::int32_t(k);
    links.clear(), counted.clear(), sides.clear();
    auto crossable = [&](CellId c, int i) {
      const TriangleId t = dt.cell_t[c][i];
      return t == kNone || !is_bc[t];
    };
    for (CellId c : star) counted.push_back(r.outside[c]);
    for (std::size_t k = 0; k < star.size(); ++k) {
      const CellId c = star[k];
      for (int i = 0; i < 4; ++i) {
        if (dt.cell_v[c][i] == v) continue;  // the facet opposite v does not contain it
        if (!crossable(c, i)) {
          if (r.outside[c]) sides.emplace_back(c, i);
          continue;
        }
        const CellId d = dt.cell_n[c][i];
        if (d < c) continue;  // each facet once
        links.emplace_back(int(k), local[d]);
      }
    }
    for (CellId c : star) local[c] = -1;
    r.outside_groups[v] = std::uint32_t(count_groups(parent, int(star.size()), links, counted));
    if (sides.empty()) return;
    std::sort(sides.begin(), sides.end());
    links.clear();
    counted.assign(sides.size(), 1);
    for (std::size_t s = 0; s < sides.size(); ++s) {
      const auto [c0, i0] = sides[s];
      for (int ai = 0; ai < 4; ++ai) {  // the two edges v-a of facet i0
        const VertexId a = dt.cell_v[c0][ai];
        if (ai == i0 || a == v) continue;
        // Rotate around edge v-a: leave facet (c, i) through the other facet of c containing v-a.
        CellId c = c0;
        int i = i0;
        for (;;) {
          int j = -1;
          for (int k = 0; k < 4; ++k)
            if (k != i && dt.cell_v[c][k] != v && dt.cell_v[c][k] != a) j = k;
          if (!crossable(c, j)) {  // the next side of this fan
            const auto it = std::lower_bound(sides.begin(), sides.end(), std::pair<CellId, int>{c, j});
            links.emplace_back(int(s), int(it - sides.begin()));
            break;
          }
          const CellId d = dt.cell_n[c][j];
          // Enter d through the facet it shares with c: opposite the vertex of d not in c.
          for (int k = 0; k < 4; ++k)
            if (dt.cell_n[d][k] == c) i = k;
          c = d;
        }
      }
    }
    r.umbrellas[v] = std::uint32_t(count_groups(parent, int(sides.size()), links, counted));
  });
  for (auto g : r.outside_groups) r.deflated_vertices += g > 1;

  // OC: deflated entities connected through shared vertices.
  {
    UnionFind uf(dt.num_vertices());
    std::vector<std::uint8_t> involved(dt.num_vertices(), 0);
    for (std::size_t k = 0; k < bc.size(); ++k)
      if (r.triangle_deflated[k]) {
        const auto& v = dt.tri_v[bc[k]];
        uf.unite(v[0], v[1]), uf.unite(v[0], v[2]);
        involved[v[0]] = involved[v[1]] = involved[v[2]] = 1;
      }
    for (EdgeId e = 0; e < dt.num_edges(); ++e)
      if (r.edge_deflated[e]) {
        uf.unite(dt.edge_v[e][0], dt.edge_v[e][1]);
        involved[dt.edge_v[e][0]] = involved[dt.edge_v[e][1]] = 1;
      }
    for (VertexId v = 0; v < dt.num_vertices(); ++v)
      if (r.outside_groups[v] > 1) involved[v] = 1;
    for (VertexId v = 0; v < dt.num_vertices(); ++v)
      r.deflated_components += involved[v] && uf.find(v) == v;
  }
  // CC: the other BC triangles, connected through shared edges.
  {
    UnionFind uf(dt.num_edges());
    std::vector<std::uint8_t> involved(dt.num_edges(), 0);
    for (std::size_t k = 0; k < bc.size(); ++k)
      if (!r.triangle_deflated[k]) {
        const auto& e = dt.tri_e[bc[k]];
        uf.unite(e[0], e[1]), uf.unite(e[0], e[2]);
        involved[e[0]] = involved[e[1]] = involved[e[2]] = 1;
      }
    for (EdgeId e = 0; e < dt.num_edges(); ++e) r.closed_components += involved[e] && uf.find(e) == e;
  }
  return r;
}

}  // namespace ishape
