// Test oracle for src/label/classify_bc0.cpp, computed differently: deflated edges by counting
// the outside sides on each edge (every outside arc has two ends), umbrellas and outside groups
// one vertex at a time inside its own star. Measured slower than the ring walks of the real code
// (7.1 s against 3.1 s at 10^6 points), so it only checks it.
#include "classify_bc0_reference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "ishape/core/union_find.h"

namespace ishape::test {

namespace {
// Disjoint sets with only a parent array (4 bytes per element: these sets are large).
class CompactSets {
 public:
  explicit CompactSets(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = std::uint32_t(i);
  }
  void reset(std::size_t n) {
    parent_.resize(n);
    for (std::size_t i = 0; i < n; ++i) parent_[i] = std::uint32_t(i);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

int corner_of(const std::array<VertexId, 4>& cell, VertexId v) {
  for (int k = 0; k < 4; ++k)
    if (cell[k] == v) return k;
  return -1;
}
}  // namespace

Bc0Classification classify_bc0_reference(const FlatDt3& dt, std::span<const TriangleId> bc) {
  Bc0Classification r;
  const CellId nc = dt.num_cells();
  std::vector<std::uint32_t> bc_pos(dt.num_triangles(), kNone);  // position in bc, or kNone
  for (std::size_t k = 0; k < bc.size(); ++k) bc_pos[bc[k]] = std::uint32_t(k);
  // Which facets of each cell are walls: one byte per cell, read in cell order by the flood.
  std::vector<std::uint8_t> walls(nc, 0);
  for (TriangleId t : bc)
    for (CellId c : dt.tri_c[t])
      for (int i = 0; i < 4; ++i)
        if (dt.cell_t[c][i] == t) walls[c] |= std::uint8_t(1u << i);

  // C_ext: flood from the infinite cells across non-BC facets (infinite facets are never BC).
  r.outside.assign(nc, 0);
  {
    std::vector<CellId> stack;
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
  }
  for (auto o : r.outside) r.outside_cells += o;

  r.triangle_deflated.resize(bc.size());
  for (std::size_t k = 0; k < bc.size(); ++k) {
    const auto& c = dt.tri_c[bc[k]];
    r.triangle_deflated[k] = r.outside[c[0]] && r.outside[c[1]];
    r.deflated_triangles += r.triangle_deflated[k];
  }

  // Ends of outside arcs per edge (saturating: only 2 versus more matters).
  std::vector<std::uint8_t> ends(dt.num_edges(), 0);
  for (std::size_t k = 0; k < bc.size(); ++k)
    for (int s = 0; s < 2; ++s)
      if (r.outside[dt.tri_c[bc[k]][s]])
        for (EdgeId e : dt.tri_e[bc[k]]) ends[e] = std::uint8_t(std::min(255, ends[e] + 1));
  r.edge_deflated.assign(dt.num_edges(), 0);
  for (EdgeId e = 0; e < dt.num_edges(); ++e) {
    r.edge_deflated[e] = ends[e] > 2;
    r.deflated_edges += ends[e] > 2;
  }

  ends = {};

  // Umbrellas and outside groups, one vertex at a time in its own star (all the walks around
  // edges through v stay in it), in parallel: each vertex writes only its own two counts.
  r.umbrellas.assign(dt.num_vertices(), 0);
  r.outside_groups.assign(dt.num_vertices(), 0);
  struct StarScratch {
    std::vector<std::array<std::uint32_t, 4>> nb;  // neighbour across facet i, local index
    CompactSets cells{0}, sides{0};                // outside cells; sides (p * 4 + facet)
  };
  tbb::parallel_for(tbb::blocked_range<VertexId>(0, dt.num_vertices(), 256), [&](const tbb::blocked_range<VertexId>& range) {
    StarScratch w;
    for (VertexId v = range.begin(); v != range.end(); ++v) {
      const auto star = dt.cells_around(v);  // ascending
      const std::uint32_t m = std::uint32_t(star.size());
      bool any_outside = false;
      for (CellId c : star) any_outside |= r.outside[c] != 0;
      if (!any_outside) continue;  // interior vertex: no umbrella, no group
      w.nb.resize(m);
      for (std::uint32_t p = 0; p < m; ++p)
        for (int i = 0; i < 4; ++i) {
          const CellId d = dt.cell_n[star[p]][i];
          const auto it = std::lower_bound(star.begin(), star.end(), d);
          w.nb[p][i] = it != star.end() && *it == d ? std::uint32_t(it - star.begin()) : kNone;
        }
      w.cells.reset(m);
      w.sides.reset(std::size_t(m) * 4);
      auto corner = [&](std::uint32_t p, VertexId x) { return corner_of(dt.cell_v[star[p]], x); };
      auto is_wall = [&](std::uint32_t p, int i) { return (walls[star[p]] >> i & 1) != 0; };
      for (std::uint32_t p = 0; p < m; ++p) {
        if (!r.outside[star[p]]) continue;
        const int cv = corner(p, v);
        for (int i = 0; i < 4; ++i) {
          if (i == cv) continue;
          if (!is_wall(p, i)) {
            w.cells.unite(p, w.nb[p][i]);
            continue;
          }
          // A side at v: join it with the side at the other end of the arc around each of the
          // facet's two edges through v.
          for (int j = 0; j < 4; ++j) {
            if (j == cv || j == i) continue;
            const VertexId x = dt.cell_v[star[p]][j];
            std::uint32_t q = p;
            int in = i;
            for (;;) {
              const int cx = corner(q, x), cq = corner(q, v);
              int out = 0;
              while (out == in || out == cx || out == cq) ++out;
              if (is_wall(q, out)) {
                w.sides.unite(p * 4 + std::uint32_t(i), q * 4 + std::uint32_t(out));
                break;
              }
              const std::uint32_t next = w.nb[q][out];
              in = 0;
              while (w.nb[next][in] != q) ++in;
              q = next;
            }
          }
        }
      }
      std::uint32_t umbrellas = 0, groups = 0;
      for (std::uint32_t p = 0; p < m; ++p) {
        if (!r.outside[star[p]]) continue;
        groups += w.cells.find(p) == p;
        const int cv = corner(p, v);
        for (int i = 0; i < 4; ++i)
          if (i != cv && is_wall(p, i)) umbrellas += w.sides.find(p * 4 + std::uint32_t(i)) == p * 4 + std::uint32_t(i);
      }
      r.umbrellas[v] = umbrellas;
      r.outside_groups[v] = groups;
    }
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

}  // namespace ishape::test
