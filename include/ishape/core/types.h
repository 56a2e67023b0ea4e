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

// The lexicographic point order (x, then y, then z): canonical ids are ranks in it, and every tie
// is broken by it (DESIGN.md contract 1).
inline bool lex_less(const Point2& a, const Point2& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}
inline bool lex_less(const Point3& a, const Point3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// Squared length of a segment. The one function every ordering of 2D edges uses (contract 2).
inline double squared_length(const Point2& a, const Point2& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return dx * dx + dy * dy;
}

}  // namespace ishape
