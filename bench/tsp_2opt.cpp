#include "tsp_2opt.h"

#include <algorithm>
#include <cmath>

namespace ishape::baseline {

std::vector<VertexId> tsp_2opt(std::span<const Point2> p) {
  const std::size_t n = p.size();
  auto d = [&](VertexId a, VertexId b) { return std::sqrt(squared_length(p[a], p[b])); };
  std::vector<VertexId> tour;
  tour.reserve(n);
  std::vector<bool> used(n, false);
  VertexId cur = 0;
  used[0] = true;
  tour.push_back(0);
  for (std::size_t k = 1; k < n; ++k) {
    VertexId best = 0;
    double bd = 1e300;
    for (VertexId j = 0; j < n; ++j)
      if (!used[j] && d(cur, j) < bd) bd = d(cur, j), best = j;
    used[best] = true;
    tour.push_back(best);
    cur = best;
  }
  bool improved = true;
  while (improved) {
    improved = false;
    for (std::size_t i = 0; i + 2 < n; ++i) {
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;
        const VertexId a = tour[i], b = tour[i + 1], c = tour[j], e = tour[(j + 1) % n];
        if (d(a, c) + d(b, e) < d(a, b) + d(c, e) - 1e-12) {
          std::reverse(tour.begin() + i + 1, tour.begin() + j + 1);
          improved = true;
        }
      }
    }
  }
  return tour;
}

}  // namespace ishape::baseline
