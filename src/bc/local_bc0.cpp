// The order-free closure form of BC0 (ALGORITHMS.md §3.2, thesis §3.3.2 locality made exact).
#include "ishape/bc/local_bc0.h"

#include <algorithm>

#include "ishape/core/parallel.h"

namespace ishape {

std::vector<std::array<TriangleId, 2>> two_smallest_triangles(const FlatDt3& dt) {
  std::vector<std::array<TriangleId, 2>> best(dt.num_edges(), {kNone, kNone});
  parallel_for_range(dt.num_edges(), [&](std::size_t e) {
    TriangleId b0 = kNone, b1 = kNone;
    for (TriangleId t : dt.triangles_around(EdgeId(e))) {
      if (b0 == kNone || dt.triangle_less(t, b0)) {
        b1 = b0;
        b0 = t;
      } else if (b1 == kNone || dt.triangle_less(t, b1)) {
        b1 = t;
      }
    }
    best[e] = {b0, b1};
  });
  return best;
}

std::vector<TriangleId> local_bc0(const FlatDt3& dt, std::span<const TriangleId> seed,
                                  std::uint64_t order_seed) {
  const auto best = two_smallest_triangles(dt);
  std::vector<std::uint8_t> in(dt.num_triangles(), 0), edge_done(dt.num_edges(), 0);
  std::vector<TriangleId> work;
  for (TriangleId t : seed)
    if (!in[t]) in[t] = 1, work.push_back(t);
  std::uint64_t state = order_seed;
  while (!work.empty()) {
    if (order_seed != 0) {  // take a pseudo-random element instead of the last
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      std::swap(work[(state >> 33) % work.size()], work.back());
    }
    const TriangleId t = work.back();
    work.pop_back();
    for (EdgeId e : dt.tri_e[t]) {
      if (edge_done[e]) continue;
      edge_done[e] = 1;
      for (TriangleId u : best[e])
        if (u != kNone && !in[u]) in[u] = 1, work.push_back(u);
    }
  }
  std::vector<TriangleId> out;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (in[t]) out.push_back(t);
  return out;
}

}  // namespace ishape
