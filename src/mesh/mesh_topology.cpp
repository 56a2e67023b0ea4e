#include "ishape/mesh/mesh_topology.h"

#include <algorithm>
#include <tuple>

#include "ishape/core/union_find.h"

namespace ishape {

MeshTopology mesh_topology(const MeshData& mesh) {
  MeshTopology r;
  const auto& F = mesh.triangles;
  r.faces = F.size();
  std::vector<std::uint8_t> used(mesh.vertices.size(), 0);
  for (const auto& f : F)
    for (VertexId v : f) used[v] = 1;
  for (auto u : used) r.vertices_used += u;

  // Lists keyed by a vertex are bucketed by it (a counting sort; each bucket holds a few
  // entries), then each bucket is sorted: on 2·10^6 faces this took a third of the time of one
  // sort over all of them.
  const std::size_t nv = mesh.vertices.size();
  auto buckets = [&](auto&& key_of, std::size_t count, std::vector<std::uint32_t>& start,
                     std::vector<std::uint32_t>& items) {
    start.assign(nv + 1, 0);
    for (std::size_t i = 0; i < count; ++i) ++start[key_of(i) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    items.resize(count);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < count; ++i) items[fill[key_of(i)]++] = std::uint32_t(i);
  };
  std::vector<std::uint32_t> start, items;

  // Faces by sorted corners: degenerate and duplicate faces (in each bucket of the smallest
  // corner, equal runs of the other two).
  std::vector<std::array<VertexId, 3>> corners(F.size());
  for (std::uint32_t i = 0; i < F.size(); ++i) {
    auto c = F[i];
    std::sort(c.begin(), c.end());
    if (c[0] == c[1] || c[1] == c[2]) ++r.degenerate_faces;
    corners[i] = c;
  }
  buckets([&](std::size_t i) { return corners[i][0]; }, F.size(), start, items);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = items.begin() + start[v], last = items.begin() + start[v + 1];
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) { return corners[x] < corners[y]; });
    for (auto it = first; it != last; ++it) r.duplicate_faces += it != first && corners[*it] == corners[*(it - 1)];
  }

  // Half-edges (a, b) of each face, grouped by undirected edge: bucketed by the smaller end,
  // then by the larger.
  struct Half {
    VertexId lo, hi;
    bool forward;  // a < b in the face's own order
    std::uint32_t face;
  };
  std::vector<Half> halves;
  halves.reserve(3 * F.size());
  for (std::uint32_t i = 0; i < F.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const VertexId a = F[i][k], b = F[i][(k + 1) % 3];
      if (a == b) continue;
      halves.push_back({std::min(a, b), std::max(a, b), a < b, i});
    }
  buckets([&](std::size_t i) { return halves[i].lo; }, halves.size(), start, items);
  UnionFind faces_uf(F.size());
  r.consistently_oriented = true;
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = items.begin() + start[v], last = items.begin() + start[v + 1];
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
      return std::tie(halves[x].hi, halves[x].face) < std::tie(halves[y].hi, halves[y].face);
    });
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && halves[*j].hi == halves[*i].hi) ++j;
      const std::size_t n = std::size_t(j - i);
      ++r.edges;
      if (n == 1) ++r.boundary_edges;
      if (n > 2) ++r.non_manifold_edges;
      if (n == 2 && halves[*i].forward == halves[*(i + 1)].forward) r.consistently_oriented = false;
      for (auto k = i + 1; k != j; ++k) faces_uf.unite(halves[*i].face, halves[*k].face);
      i = j;
    }
  }
  for (std::uint32_t i = 0; i < F.size(); ++i) r.components += faces_uf.find(i) == i;

  // Vertex fans: the faces around v, joined when they share an edge through v.
  {
    // Corner k of face i is entry 3i + k; a bucket lists its faces ascending.
    buckets([&](std::size_t i) { return F[i / 3][i % 3]; }, 3 * F.size(), start, items);
    std::vector<std::uint32_t> parent, fs;
    for (VertexId v = 0; v < nv; ++v) {
      fs.clear();
      for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) fs.push_back(items[k] / 3);
      fs.erase(std::unique(fs.begin(), fs.end()), fs.end());
      if (fs.size() < 2) continue;
      parent.resize(fs.size());
      for (std::size_t k = 0; k < fs.size(); ++k) parent[k] = std::uint32_t(k);
      auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      // Two faces around v share an edge through v when they share another corner.
      for (std::size_t a = 0; a < fs.size(); ++a)
        for (std::size_t b = a + 1; b < fs.size(); ++b) {
          int shared = 0;
          for (VertexId x : F[fs[a]])
            if (x != v && std::find(F[fs[b]].begin(), F[fs[b]].end(), x) != F[fs[b]].end()) ++shared;
          if (shared) parent[find(std::uint32_t(a))] = find(std::uint32_t(b));
        }
      int fans = 0;
      for (std::size_t k = 0; k < fs.size(); ++k) fans += find(std::uint32_t(k)) == k;
      r.non_manifold_vertices += fans > 1;
    }
  }

  r.euler_characteristic = (long long)r.vertices_used - (long long)r.edges + (long long)r.faces;
  r.closed = r.boundary_edges == 0;
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  if (r.closed && r.manifold && r.consistently_oriented && r.degenerate_faces == 0)
    r.genus = (2 * (long long)r.components - r.euler_characteristic) / 2;
  return r;
}

}  // namespace ishape
