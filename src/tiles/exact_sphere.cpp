#include "exact_sphere.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>

#include <algorithm>
#include <cmath>

namespace ishape::detail {
namespace {
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
Epick::Point_3 epick(const Point3& p) { return {p.x, p.y, p.z}; }
}  // namespace

// The circumcentre is p0 + u / d, where d = 2 det(b, c, e) and u = |b|² c×e + |c|² e×b + |e|² b×c
// for the edge vectors b, c, e from p0: polynomials in the coordinates, so CGAL's Mpzf (a
// multiprecision float: sums and products of doubles exactly, no gcd) gives u and d exactly, and
// one interval division rounds the quotient outward. Session 20: the exact kernel's rational
// circumcentre (Gmpq, normalised by gcds, then rounded through MPFR) was about 8% of a tile's
// time on the elephant samples' nearly flat cells.
SureBall sure_circumball(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3) {
  using Z = CGAL::Mpzf;
  using I = CGAL::Interval_nt<>;
  const Z x0(p0.x), y0(p0.y), z0(p0.z);
  const Z bx = Z(p1.x) - x0, by = Z(p1.y) - y0, bz = Z(p1.z) - z0;
  const Z cx = Z(p2.x) - x0, cy = Z(p2.y) - y0, cz = Z(p2.z) - z0;
  const Z ex = Z(p3.x) - x0, ey = Z(p3.y) - y0, ez = Z(p3.z) - z0;
  const Z b2 = bx * bx + by * by + bz * bz, c2 = cx * cx + cy * cy + cz * cz, e2 = ex * ex + ey * ey + ez * ez;
  const Z ce_x = cy * ez - cz * ey, ce_y = cz * ex - cx * ez, ce_z = cx * ey - cy * ex;  // c × e
  const Z eb_x = ey * bz - ez * by, eb_y = ez * bx - ex * bz, eb_z = ex * by - ey * bx;  // e × b
  const Z bc_x = by * cz - bz * cy, bc_y = bz * cx - bx * cz, bc_z = bx * cy - by * cx;  // b × c
  const Z d = Z(2.0) * (bx * ce_x + by * ce_y + bz * ce_z);
  const Z u[3] = {b2 * ce_x + c2 * eb_x + e2 * bc_x, b2 * ce_y + c2 * eb_y + e2 * bc_y,
                  b2 * ce_z + c2 * eb_z + e2 * bc_z};
  const I den(CGAL::to_interval(d));
  const double origin[3] = {p0.x, p0.y, p0.z};
  SureBall b;
  I r2(0);
  double slack = 0;
  for (int k = 0; k < 3; ++k) {
    const I offset = I(CGAL::to_interval(u[k])) / den;  // unbounded if den holds 0 (never for a cell)
    const I x = I(origin[k]) + offset;
    r2 += CGAL::square(offset);
    b.center[k] = 0.5 * x.inf() + 0.5 * x.sup();
    slack = std::max(slack, x.sup() - x.inf());
  }
  b.radius = (std::sqrt(r2.sup()) + 2 * slack) * (1 + 1e-12);
  b.center_error = slack;  // the midpoint of an interval lies in it
  return b;
}

// The oriented test, not side_of_bounded_sphere: Epick filters it statically (a floating-point
// error bound, no interval arithmetic), and for a positively oriented cell the two agree.
// Session 20: the bounded test's interval filter was about 3% of a tile's time.
bool in_or_on_sphere(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& p3, const Point3& q) {
  return CGAL::side_of_oriented_sphere(epick(p0), epick(p1), epick(p2), epick(p3), epick(q)) != CGAL::ON_NEGATIVE_SIDE;
}

int hull_facet_side(const Point3& p0, const Point3& p1, const Point3& p2, const Point3& q) {
  const Epick::Point_3 a = epick(p0), b = epick(p1), c = epick(p2), x = epick(q);
  const CGAL::Orientation o = CGAL::orientation(a, b, c, x);
  if (o != CGAL::COPLANAR) return o == CGAL::POSITIVE ? 1 : -1;
  return CGAL::coplanar_side_of_bounded_circle(a, b, c, x) != CGAL::ON_UNBOUNDED_SIDE ? 0 : -1;
}
}  // namespace ishape::detail
