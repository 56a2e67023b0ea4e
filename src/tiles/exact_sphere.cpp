#include "exact_sphere.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>

namespace ishape::detail {
namespace {
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
Epick::Point_3 epick(const Point3& p) { return {p.x, p.y, p.z}; }
}  // namespace

SureBall sure_circumball(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  auto P = [](const Point3& p) { return K::Point_3(p.x, p.y, p.z); };
  const K::Point_3 a = P(p0);
  const K::Point_3 c = CGAL::circumcenter(a, P(p1), P(p2), P(p3));
  // The exact values, not the lazy kernel's first intervals: for a nearly flat cell those come
  // from interval arithmetic whose determinant straddles zero, and are unbounded (their midpoint
  // NaN), so the exact number is computed and rounded outward.
  const auto& ce = CGAL::exact(c);
  const auto r2 = CGAL::to_interval(CGAL::squared_distance(ce, CGAL::exact(a))).second;
  SureBall b;
  double slack = 0;
  const std::pair<double, double> x[3] = {CGAL::to_interval(ce.x()), CGAL::to_interval(ce.y()), CGAL::to_interval(ce.z())};
  for (int k = 0; k < 3; ++k) {
    b.center[k] = 0.5 * x[k].first + 0.5 * x[k].second;
    slack = std::max(slack, x[k].second - x[k].first);
  }
  b.radius = (std::sqrt(r2) + 2 * slack) * (1 + 1e-12);
  b.center_error = slack;  // the midpoint of an interval lies in it
  return b;
}

bool in_or_on_sphere(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3, const Point3& q) {
  return CGAL::side_of_bounded_sphere(epick(p0), epick(p1), epick(p2), epick(p3), epick(q)) != CGAL::ON_UNBOUNDED_SIDE;
}

int hull_facet_side(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& q) {
  const Epick::Point_3 a = epick(p0), b = epick(p1), c = epick(p2), x = epick(q);
  const CGAL::Orientation o = CGAL::orientation(a, b, c, x);
  if (o != CGAL::COPLANAR) return o == CGAL::POSITIVE ? 1 : -1;
  return CGAL::coplanar_side_of_bounded_circle(a, b, c, x) != CGAL::ON_UNBOUNDED_SIDE ? 0 : -1;
}
}  // namespace ishape::detail
