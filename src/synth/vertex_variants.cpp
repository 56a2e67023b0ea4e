#include "ishape/synth/vertex_variants.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ishape/synth/curves2d.h"

namespace ishape::synth {

std::vector<Point3> random_subset(std::span<const Point3> points, double fraction,
                                  std::uint64_t seed) {
  const std::size_t n = points.size();
  const std::size_t keep =
      std::min(n, std::max<std::size_t>(4, std::size_t(std::llround(fraction * double(n)))));
  // Partial Fisher–Yates over indices, then the chosen ones in input order.
  std::vector<std::size_t> index(n);
  for (std::size_t i = 0; i < n; ++i) index[i] = i;
  std::uint64_t state = seed;
  for (std::size_t i = 0; i < keep; ++i) {
    const std::size_t j = i + std::min(n - i - 1, std::size_t(uniform01(state) * double(n - i)));
    std::swap(index[i], index[j]);
  }
  index.resize(keep);
  std::sort(index.begin(), index.end());
  std::vector<Point3> out;
  out.reserve(keep);
  for (std::size_t i : index) out.push_back(points[i]);
  return out;
}

std::vector<Point3> add_noise(std::span<const Point3> points, double noise, std::uint64_t seed) {
  std::vector<Point3> out(points.begin(), points.end());
  if (points.empty() || noise <= 0) return out;
  Point3 lo = points[0], hi = points[0];
  for (const Point3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double sigma = noise * std::sqrt((hi.x - lo.x) * (hi.x - lo.x) +
                                         (hi.y - lo.y) * (hi.y - lo.y) + (hi.z - lo.z) * (hi.z - lo.z));
  std::uint64_t state = seed;
  for (Point3& p : out)
    for (double* x : {&p.x, &p.y, &p.z}) {  // Box–Muller
      const double g = std::sqrt(-2 * std::log(1 - uniform01(state))) *
                       std::cos(2 * std::numbers::pi * uniform01(state));
      *x += sigma * g;
    }
  return out;
}

std::vector<Point3> vertex_variant(std::span<const Point3> vertices, double keep, double noise,
                                   std::uint64_t seed) {
  return add_noise(random_subset(vertices, keep, seed), noise, seed + 1);
}

}  // namespace ishape::synth
