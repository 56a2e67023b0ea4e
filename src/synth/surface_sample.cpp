#include "ishape/synth/surface_sample.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ishape/core/errors.h"
#include "ishape/synth/curves2d.h"

namespace ishape::synth {

std::vector<Point3> sample_surface(const MeshData& m, std::size_t count, double nonuniform,
                                   double noise, std::uint64_t seed) {
  if (m.triangles.empty()) throw InputError("mesh has no faces");
  std::vector<double> cumulative;
  double total = 0;
  Point3 lo = m.vertices[0], hi = m.vertices[0];
  for (const Point3& p : m.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double diag = std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) +
                                (hi.z - lo.z) * (hi.z - lo.z));
  for (const auto& f : m.triangles) {
    const Point3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    total += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    cumulative.push_back(total);
  }
  if (total <= 0) throw InputError("mesh has zero area");
  // Density factor in [1/F, 1]: smooth waves across the model (two per bounding-box diagonal along
  // a fixed oblique direction), realised by rejection.
  const double kx = 0.57735026918962584, ky = 0.57735026918962584, kz = 0.57735026918962584;
  auto acceptance = [&](const Point3& p) {
    if (nonuniform <= 1) return 1.0;
    const double s = ((p.x - lo.x) * kx + (p.y - lo.y) * ky + (p.z - lo.z) * kz) / diag;
    return std::pow(nonuniform, 0.5 * (1 + std::sin(4 * std::numbers::pi * s)) - 1);
  };
  std::uint64_t state = seed;
  auto u01 = [&] { return synth::uniform01(state); };
  std::vector<Point3> out;
  out.reserve(count);
  while (out.size() < count) {
    const double u = u01() * total;
    const std::size_t k = std::min<std::size_t>(
        m.triangles.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const double r1 = std::sqrt(u01()), r2 = u01();
    const auto& f = m.triangles[k];
    const Point3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    Point3 p{wa * a.x + wb * b.x + wc * c.x, wa * a.y + wb * b.y + wc * c.y,
             wa * a.z + wb * b.z + wc * c.z};
    if (u01() >= acceptance(p)) continue;
    if (noise > 0) {  // Gaussian by Box-Muller, sigma relative to the diagonal
      const double sigma = noise * diag;
      for (double* x : {&p.x, &p.y, &p.z}) {
        const double g = std::sqrt(-2 * std::log(1 - u01())) * std::cos(2 * std::numbers::pi * u01());
        *x += sigma * g;
      }
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace ishape::synth
