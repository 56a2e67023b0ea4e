// include/ishape/core/morton.h
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>

#include "ishape/core/types.h"

namespace ishape {

// Morton (Z-order) codes: 21 bits per axis, interleaved, over a box, so that points near each
// other in space mostly get nearby codes. For laying out large graphs in memory (a node order
// that keeps neighbours close), never for results: nothing that reaches an output may depend on
// it.
struct MortonFrame {
  std::array<double, 3> lo{}, scale{};  // code axis a = (x_a − lo_a) × scale_a, clamped to 21 bits
};

inline MortonFrame morton_frame(std::span<const Point3> points) {
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double x = (&points[i].x)[a];
      lo[a] = i == 0 ? x : std::min(lo[a], x), hi[a] = i == 0 ? x : std::max(hi[a], x);
    }
  MortonFrame f;
  f.lo = lo;
  for (int a = 0; a < 3; ++a) f.scale[a] = hi[a] > lo[a] ? 2097151.0 / (hi[a] - lo[a]) : 0.0;
  return f;
}

inline std::uint64_t morton_code(const Point3& p, const MortonFrame& f) {
  auto spread = [](std::uint64_t x) {  // bit i of x to bit 3i
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::uint64_t code = 0;
  for (int a = 0; a < 3; ++a) {
    const double t = std::clamp(((&p.x)[a] - f.lo[a]) * f.scale[a], 0.0, 2097151.0);  // NaN: 0
    code |= spread(std::uint64_t(t == t ? t : 0.0)) << a;
  }
  return code;
}

}  // namespace ishape
