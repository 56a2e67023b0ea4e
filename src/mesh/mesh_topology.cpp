#include "ishape/mesh/mesh_topology.h"

#include <algorithm>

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

  // Faces by sorted corners: degenerate and duplicate faces.
  std::vector<std::pair<std::array<VertexId, 3>, std::uint32_t>> sorted;
  for (std::uint32_t i = 0; i < F.size(); ++i) {
    auto s = F[i];
    std::sort(s.begin(), s.end());
    if (s[0] == s[1] || s[1] == s[2]) ++r.degenerate_faces;
    sorted.push_back({s, i});
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i) r.duplicate_faces += sorted[i].first == sorted[i - 1].first;

  // Half-edges (a, b) of each face, grouped by undirected edge.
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
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  UnionFind faces_uf(F.size());
  r.consistently_oriented = true;
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
    const std::size_t n = j - i;
    ++r.edges;
    if (n == 1) ++r.boundary_edges;
    if (n > 2) ++r.non_manifold_edges;
    if (n == 2 && halves[i].forward == halves[i + 1].forward) r.consistently_oriented = false;
    for (std::size_t k = i + 1; k < j; ++k) faces_uf.unite(halves[i].face, halves[k].face);
    i = j;
  }
  for (std::uint32_t i = 0; i < F.size(); ++i) r.components += faces_uf.find(i) == i;

  // Vertex fans: the faces around v, joined when they share an edge through v.
  {
    std::vector<std::vector<std::uint32_t>> around(mesh.vertices.size());
    for (std::uint32_t i = 0; i < F.size(); ++i)
      for (VertexId v : F[i]) around[v].push_back(i);
    std::vector<std::uint32_t> parent;
    for (VertexId v = 0; v < mesh.vertices.size(); ++v) {
      auto& fs = around[v];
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
