// src/tiles/exact_sphere.h — exact circumspheres and predicates for the nearly flat cells, kept in one
// translation unit.
#pragma once
#include <array>

#include "ishape/core/types.h"

namespace ishape::detail {
// A ball that surely contains the circumsphere of the tetrahedron p0..p3 (not flat): the
// circumcentre from exact numerators and denominator (CGAL::Mpzf) and one interval division, so
// rounded outward, and a radius that covers it. The radius is +inf (and the centre may be) when
// the sphere is beyond the range of doubles.
struct SureBall {
  std::array<double, 3> center;  // each coordinate within center_error of the exact one
  double radius;
  double center_error;
};
SureBall sure_circumball(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3);

// Whether q lies inside or on the circumsphere of p0..p3, which must be positively oriented (as
// CGAL's finite cells are) (exact predicate): a point on it is a violator too, for the
// perturbation to decide as in the global triangulation.
bool in_or_on_sphere(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3, const Point3& q);

// Where q lies for the hull facet p0 p1 p2, whose outside is where (p1 − p0) × (p2 − p0) points
// (exact predicates): 1 strictly beyond its plane, 0 in the plane and inside or on the facet's
// circumcircle, −1 otherwise. The infinite cell on the facet conflicts with q unless −1: the
// test of CGAL's Delaunay triangulation, with a point on the circle counted as a violator.
int hull_facet_side(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& q);

}  // namespace ishape::detail
