// Kruskal over Delaunay triangles (ALGORITHMS.md §3.2: the triangles Algorithm 2 accepts by
// `joins` are exactly this spanning set S), as filter-Kruskal (Osipov, Sanders, Singler 2009):
// split at a pivot key, solve the light part, drop heavy triangles whose vertices are already
// connected, recurse on the rest. The result is Kruskal's, since keys are a strict total order;
// only the triangles that cannot be discarded are ever sorted.
#include "ishape/bc/spanning_triangles.h"

#include <algorithm>
#include <numeric>

#include "ishape/core/radix_sort.h"
#include "ishape/core/union_find.h"

namespace ishape {

namespace {
struct Keyed {
  double len2;
  TriangleId t;
};

struct Kruskal {
  const FlatDt3& dt;
  UnionFind uf;
  std::vector<TriangleId> s;

  bool less(const Keyed& a, const Keyed& b) const {
    if (a.len2 != b.len2) return a.len2 < b.len2;
    return dt.tri_v[a.t] < dt.tri_v[b.t];
  }
  bool connected(TriangleId t) {
    const auto& v = dt.tri_v[t];
    const auto r = uf.find(v[0]);
    return uf.find(v[1]) == r && uf.find(v[2]) == r;
  }
  void accept_in_order(std::vector<Keyed>& k, std::size_t first, std::size_t last) {
    std::sort(k.begin() + first, k.begin() + last, [&](const Keyed& a, const Keyed& b) { return less(a, b); });
    for (std::size_t i = first; i < last && uf.components() > 1; ++i) {
      const auto& v = dt.tri_v[k[i].t];
      const bool a = uf.unite(v[0], v[1]);
      const bool b = uf.unite(v[0], v[2]);
      if (a || b) s.push_back(k[i].t);
    }
  }
  void run(std::vector<Keyed>& k, std::size_t first, std::size_t last) {
    if (uf.components() == 1 || first == last) return;
    const std::size_t m = last - first;
    if (m <= (1u << 14)) return accept_in_order(k, first, last);
    // Pivot: the median of an evenly spaced sample (deterministic).
    std::vector<Keyed> sample;
    for (std::size_t i = 0; i < 63; ++i) sample.push_back(k[first + (2 * i + 1) * m / 126]);
    std::nth_element(sample.begin(), sample.begin() + 31, sample.end(),
                     [&](const Keyed& a, const Keyed& b) { return less(a, b); });
    const Keyed pivot = sample[31];
    const std::size_t mid = std::size_t(
        std::partition(k.begin() + first, k.begin() + last, [&](const Keyed& x) { return !less(pivot, x); }) -
        k.begin());
    if (mid == last) return accept_in_order(k, first, last);  // no progress possible: sort all
    run(k, first, mid);
    const std::size_t keep = std::size_t(
        std::remove_if(k.begin() + mid, k.begin() + last, [&](const Keyed& x) { return connected(x.t); }) -
        k.begin());
    run(k, mid, keep);
  }
};
}  // namespace

std::vector<TriangleId> all_triangles(const FlatDt3& dt) {
  std::vector<TriangleId> ids(dt.num_triangles());
  std::iota(ids.begin(), ids.end(), TriangleId{0});
  return ids;
}

std::vector<TriangleId> spanning_triangles(const FlatDt3& dt,
                                           std::span<const TriangleId> candidates) {
  std::vector<Keyed> k(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i)
    k[i] = {dt.tri_len2[candidates[i]], candidates[i]};
  Kruskal kruskal{dt, UnionFind(dt.num_vertices()), {}};
  kruskal.run(k, 0, k.size());
  std::sort(kruskal.s.begin(), kruskal.s.end());
  return std::move(kruskal.s);
}

}  // namespace ishape
