// Kruskal over Delaunay triangles (ALGORITHMS.md §3.2: the triangles Algorithm 2 accepts by
// `joins` are exactly this spanning set S).
#include "ishape/bc/spanning_triangles.h"

#include <algorithm>
#include <numeric>

#include "ishape/core/radix_sort.h"
#include "ishape/core/union_find.h"

namespace ishape {

std::vector<TriangleId> all_triangles(const FlatDt3& dt) {
  std::vector<TriangleId> ids(dt.num_triangles());
  std::iota(ids.begin(), ids.end(), TriangleId{0});
  return ids;
}

std::vector<TriangleId> spanning_triangles(const FlatDt3& dt,
                                           std::span<const TriangleId> candidates) {
  struct Keyed {
    double len2;
    TriangleId t;
  };
  std::vector<Keyed> k(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i)
    k[i] = {dt.tri_len2[candidates[i]], candidates[i]};
  sort_by_length_key(k, [](const Keyed& x) { return x.len2; },
                     [&](const Keyed& a, const Keyed& b) { return dt.tri_v[a.t] < dt.tri_v[b.t]; });
  UnionFind uf(dt.num_vertices());
  std::vector<TriangleId> s;
  for (const Keyed& x : k) {
    if (uf.components() == 1) break;
    const auto& v = dt.tri_v[x.t];
    const bool a = uf.unite(v[0], v[1]);
    const bool b = uf.unite(v[0], v[2]);
    if (a || b) s.push_back(x.t);
  }
  std::sort(s.begin(), s.end());
  return s;
}

}  // namespace ishape
