// include/ishape/core/types.h
#pragma once
#include <cstdint>
#include <limits>

namespace ishape {

struct Point2 {
  double x, y;
  friend bool operator==(const Point2&, const Point2&) = default;
};

struct Point3 {
  double x, y, z;
  friend bool operator==(const Point3&, const Point3&) = default;
};

using VertexId = std::uint32_t;
using TriangleId = std::uint32_t;
using EdgeId = std::uint32_t;

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Squared length of a segment. The one function every ordering of 2D edges uses (contract 2).
inline double squared_length(const Point2& a, const Point2& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return dx * dx + dy * dy;
}

}  // namespace ishape
