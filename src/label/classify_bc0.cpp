// Classification of a boundary complex in 3D (ALGORITHMS.md §2, §3.3) by linear passes: a flood
// over cells, one walk around the ring of cells of every BC edge, and union-finds over
// (cell, corner) and (triangle side, corner) incidences, whose components each belong to one
// vertex, so counting roots per vertex counts its outside groups and its umbrellas.
#include "ishape/label/classify_bc0.h"

#include <algorithm>

#include "ishape/core/union_find.h"

namespace ishape {

namespace {

int corner_of(const std::array<VertexId, 4>& cell, VertexId v) {
  for (int k = 0; k < 4; ++k)
    if (cell[k] == v) return k;
  return -1;
}
}  // namespace

Bc0Classification classify_bc0(const FlatDt3& dt, std::span<const TriangleId> bc,
                               std::span<const std::uint8_t> given_outside) {
  Bc0Classification r;
  const CellId nc = dt.num_cells();
  const VertexId inf = dt.infinite_vertex();
  std::vector<std::uint32_t> bc_index(dt.num_triangles(), kNone);
  std::vector<std::uint8_t> bc_tri(dt.num_triangles(), 0);  // compact, for the hot lookups
  for (std::size_t k = 0; k < bc.size(); ++k) bc_index[bc[k]] = std::uint32_t(k), bc_tri[bc[k]] = 1;
  auto is_bc = [&](TriangleId t) { return t != kNone && bc_tri[t]; };
  // Which facets of each cell are walls: one byte per cell, read in cell order by the passes below.
  std::vector<std::uint8_t> walls(nc, 0);
  for (TriangleId t : bc)
    for (CellId c : dt.tri_c[t])
      for (int i = 0; i < 4; ++i)
        if (dt.cell_t[c][i] == t) walls[c] |= std::uint8_t(1u << i);

  // C_ext: flood from the infinite cells across non-BC facets (infinite facets are never BC).
  r.outside.assign(nc, 0);
  std::vector<CellId> stack;
  if (!given_outside.empty()) r.outside.assign(given_outside.begin(), given_outside.end());
  else
    for (CellId c = 0; c < nc; ++c)
      if (dt.is_infinite(c)) r.outside[c] = 1, stack.push_back(c);
  while (!stack.empty()) {
    const CellId c = stack.back();
    stack.pop_back();
    for (int i = 0; i < 4; ++i) {
      if (walls[c] >> i & 1) continue;
      const CellId d = dt.cell_n[c][i];
      if (!r.outside[d]) r.outside[d] = 1, stack.push_back(d);
    }
  }
  for (auto o : r.outside) r.outside_cells += o;

  r.triangle_deflated.resize(bc.size());
  for (std::size_t k = 0; k < bc.size(); ++k) {
    const auto& c = dt.tri_c[bc[k]];
    r.triangle_deflated[k] = r.outside[c[0]] && r.outside[c[1]];
    r.deflated_triangles += r.triangle_deflated[k];
  }

  // Around every BC edge: order its ring of cells, count the outside arcs between BC facets
  // (more than one: deflated), and join the two BC sides that bound each arc, at both endpoints
  // (they are consecutive triangles of one umbrella there). Side nodes: (bc index, side, corner).
  auto side_node = [&](TriangleId t, CellId c, VertexId v) {
    const auto& tv = dt.tri_v[t];
    const int corner = tv[0] == v ? 0 : tv[1] == v ? 1 : 2;
    const int side = dt.tri_c[t][0] == c ? 0 : 1;
    return (bc_index[t] * 2 + side) * 3 + corner;
  };
  CompactSets fans(bc.size() * 6);
  r.edge_deflated.assign(dt.num_edges(), 0);
  std::vector<TriangleId> facets;  // the ring: facet i lies between cells[i-1] and cells[i]
  std::vector<CellId> cells;
  for (EdgeId e = 0; e < dt.num_edges(); ++e) {
    const auto star = dt.triangles_around(e);
    bool any_bc = false;
    for (TriangleId t : star) any_bc |= is_bc(t);
    if (!any_bc) continue;
    // Walk the ring: from a facet into one of its cells, out through that cell's other facet
    // on this edge; between the two infinite cells of a hull edge the facet is infinite (kNone).
    facets.clear(), cells.clear();
    TriangleId t = star[0];
    CellId c = dt.tri_c[t][1];
    for (;;) {
      facets.push_back(t);
      cells.push_back(c);
      TriangleId next = kNone;
      for (TriangleId u : star)
        if (u != t && (dt.tri_c[u][0] == c || dt.tri_c[u][1] == c)) next = u;
      if (next == kNone) {  // c is infinite: cross the infinite facet to the other infinite cell
        CellId other = kNone;
        for (TriangleId u : star)
          for (CellId d : dt.tri_c[u])
            if (d != c && dt.is_infinite(d)) other = d;
        facets.push_back(kNone);
        cells.push_back(other);
        c = other;
        for (TriangleId u : star)
          if (dt.tri_c[u][0] == c || dt.tri_c[u][1] == c) next = u;
      }
      if (next == star[0]) break;
      t = next;
      c = dt.tri_c[t][0] == c ? dt.tri_c[t][1] : dt.tri_c[t][0];
    }
    // Start right after a BC facet and walk once around.
    const std::size_t k = facets.size();
    std::size_t start = 0;
    while (!is_bc(facets[start])) ++start;
    int arcs = 0;
    const auto [a, b] = dt.edge_v[e];
    for (std::size_t step = 0; step < k;) {
      // Segment of cells from after facet (start + step) to the next BC facet.
      const std::size_t i = (start + step) % k;
      const TriangleId from = facets[i];
      const CellId first = cells[i];
      std::size_t j = step + 1;
      while (!is_bc(facets[(start + j) % k])) ++j;
      const TriangleId to = facets[(start + j) % k];
      const CellId last = cells[(start + j - 1) % k];
      if (r.outside[first]) {
        ++arcs;
        for (VertexId v : {a, b}) fans.unite(side_node(from, first, v), side_node(to, last, v));
      }
      step = j;
    }
    r.edge_deflated[e] = arcs > 1;
    r.deflated_edges += arcs > 1;
  }

  // Umbrellas: components of outside BC sides per vertex.
  r.umbrellas.assign(dt.num_vertices(), 0);
  for (std::size_t q = 0; q < bc.size(); ++q)
    for (int side = 0; side < 2; ++side) {
      if (!r.outside[dt.tri_c[bc[q]][side]]) continue;
      for (int corner = 0; corner < 3; ++corner) {
        const std::uint32_t node = std::uint32_t((q * 2 + side) * 3 + corner);
        if (fans.find(node) == node) ++r.umbrellas[dt.tri_v[bc[q]][corner]];
      }
    }

  // Outside groups: (outside cell, corner) nodes joined across non-BC facets through that corner.
  // Around a vertex every outside group is bounded by at least one umbrella and each umbrella
  // bounds one group, so groups <= umbrellas: only corners of vertices with two or more umbrellas
  // need joining; the others have as many groups as umbrellas (0 or 1).
  auto may_split = [&](VertexId v) { return v != inf && r.umbrellas[v] >= 2; };
  // Nodes only for (outside cell, corner at such a vertex): a 4-bit mask per cell and a prefix
  // sum give each its index.
  std::vector<std::uint8_t> split(nc, 0);
  // Set bits of a 4-bit mask by table: without a popcount instruction in the baseline x86-64
  // target, std::popcount is a call into libgcc (0.5% of a tiled bc0 run's samples).
  static constexpr std::uint8_t kBits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  std::vector<std::uint32_t> node_base(std::size_t(nc) + 1, 0);
  for (CellId c = 0; c < nc; ++c) {
    if (r.outside[c])
      for (int k = 0; k < 4; ++k)
        if (may_split(dt.cell_v[c][k])) split[c] |= std::uint8_t(1u << k);
    node_base[c + 1] = node_base[c] + kBits[split[c]];
  }
  auto node = [&](CellId c, int k) {
    return node_base[c] + kBits[split[c] & ((1u << k) - 1)];
  };
  CompactSets groups(node_base[nc]);
  for (CellId c = 0; c < nc; ++c) {
    if (!split[c]) continue;
    for (int i = 0; i < 4; ++i) {
      if (walls[c] >> i & 1) continue;
      const CellId d = dt.cell_n[c][i];
      if (d < c) continue;
      for (int k = 0; k < 4; ++k) {
        if (k == i || !(split[c] >> k & 1)) continue;
        // d is outside too (the flood crossed this facet), unless the outside cells were given
        // and are exact only near the vertices that matter (given_outside).
        const int kd = corner_of(dt.cell_v[d], dt.cell_v[c][k]);
        if (split[d] >> kd & 1) groups.unite(node(c, k), node(d, kd));
      }
    }
  }
  r.outside_groups.assign(dt.num_vertices(), 0);
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (!may_split(v)) r.outside_groups[v] = r.umbrellas[v];
  for (CellId c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k)
      if ((split[c] >> k & 1) && groups.find(node(c, k)) == node(c, k)) ++r.outside_groups[dt.cell_v[c][k]];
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
    CompactSets uf(dt.num_edges());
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
