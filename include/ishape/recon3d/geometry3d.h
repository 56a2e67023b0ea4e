// include/ishape/recon3d/geometry3d.h
#pragma once
#include <algorithm>
#include <cmath>

#include "ishape/core/types.h"

// Small floating-point measures for priorities and reports (never for topology decisions, which
// are combinatorial on the Delaunay triangulation). Plain operations, no fused multiply-add, so
// the values are the same on every run.
namespace ishape::geom {

struct Vec3 {
  double x, y, z;
};
inline Vec3 operator-(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Cosine of the angle between the half-planes bounded by line xy through a and through b
// (1 when they coincide, -1 when they continue each other).
inline double halfplane_cosine(const Point3& x, const Point3& y, const Point3& a, const Point3& b) {
  const Vec3 u = y - x;
  const double uu = dot(u, u);
  Vec3 p = a - x, q = b - x;
  const double sp = dot(p, u) / uu, sq = dot(q, u) / uu;
  p = {p.x - sp * u.x, p.y - sp * u.y, p.z - sp * u.z};
  q = {q.x - sq * u.x, q.y - sq * u.y, q.z - sq * u.z};
  const double d = norm(p) * norm(q);
  return d > 0 ? std::clamp(dot(p, q) / d, -1.0, 1.0) : 1.0;
}

// The angle in [0, π] between those half-planes.
inline double halfplane_angle(const Point3& x, const Point3& y, const Point3& a, const Point3& b) {
  return std::acos(halfplane_cosine(x, y, a, b));
}

// Mean curvature at edge xy between triangles xya and xyb (Hildebrandt–Polthier, thesis §5.4):
// H = 2|xy| cos(θ/2), θ the angle between the triangles (π when flat, so H = 0).
inline double edge_mean_curvature(const Point3& x, const Point3& y, const Point3& a,
                                  const Point3& b) {
  const double c = halfplane_cosine(x, y, a, b);
  return 2 * norm(y - x) * std::sqrt(std::max(0.0, (1 + c) / 2));
}

// Circumradius of a triangle (infinite when degenerate).
inline double circumradius(const Point3& a, const Point3& b, const Point3& c) {
  const double twice_area = norm(cross(b - a, c - a));
  if (twice_area == 0) return INFINITY;
  return norm(b - a) * norm(c - b) * norm(a - c) / (2 * twice_area);
}

}  // namespace ishape::geom
