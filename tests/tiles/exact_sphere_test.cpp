// The exact spheres behind the certification of nearly flat cells.
#include "tiles/exact_sphere.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ishape {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
Exact::Point_3 exact_point(const Point3& q) { return {q.x, q.y, q.z}; }
CGAL::Orientation orientation(const Point3 (&p)[4]) {
  return CGAL::orientation(exact_point(p[0]), exact_point(p[1]), exact_point(p[2]), exact_point(p[3]));
}

double distance(const std::array<double, 3>& c, const Point3& p) {
  return std::sqrt((p.x - c[0]) * (p.x - c[0]) + (p.y - c[1]) * (p.y - c[1]) + (p.z - c[2]) * (p.z - c[2]));
}

TEST(SureCircumball, ANearlyFlatCellGetsItsFiniteFarSphere) {
  // Four nearly collinear points of a 2·10^6-point elephant sample (a cell of a tile's
  // triangulation, volume about 10^-23): the interval filter cannot decide the sign of the
  // determinant, and the ball once came out with a NaN centre, which the halo test read as
  // "inside" (a cell certified with a point in its sphere). The centre and radius here were
  // computed with exact rationals (Python's fractions).
  // (In positive orientation, as in_or_on_sphere requires and CGAL's cells are.)
  const Point3 p[4] = {{-0.23596766249925977, -0.18060769858434061, 0.11511490161572693},
                       {-0.23137194329290744, -0.18540601491022118, 0.12129938145987607},
                       {-0.21722207561042717, -0.20025817622726175, 0.14032769298446765},
                       {-0.22336230378505614, -0.19390628566505477, 0.1320548158221288}};
  ASSERT_EQ(orientation(p), CGAL::POSITIVE);
  const Point3 inside{-0.23260670251438167, -0.18413286337972345, 0.11963505778025393};  // depth 1.7·10^-5
  const detail::SureBall b = detail::sure_circumball(p[0], p[1], p[2], p[3]);
  const double want[3] = {-3621368493499.834, -400995158010.53534, 2379940026726.84}, radius = 4351921577105.371;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.center[k], want[k], 1e-6 * radius);
  EXPECT_GE(b.radius, radius * (1 - 1e-15));
  EXPECT_LE(b.radius, radius * (1 + 1e-9));
  for (const Point3& q : p) EXPECT_LE(distance(b.center, q), b.radius);
  EXPECT_TRUE(detail::in_or_on_sphere(p[0], p[1], p[2], p[3], inside));
  EXPECT_LE(distance(b.center, inside), b.radius);
}

TEST(SureCircumball, ARegularTetrahedronGetsItsSphere) {
  const Point3 p[4] = {{1, 1, 1}, {1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}};
  ASSERT_EQ(orientation(p), CGAL::POSITIVE);
  const detail::SureBall b = detail::sure_circumball(p[0], p[1], p[2], p[3]);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(b.center[k], 0.0);
  EXPECT_NEAR(b.radius, std::sqrt(3.0), 1e-9);
  EXPECT_GE(b.radius, std::sqrt(3.0));
  EXPECT_TRUE(detail::in_or_on_sphere(p[0], p[1], p[2], p[3], {0, 0, 1.7320508075688772}));  // just inside
  EXPECT_FALSE(detail::in_or_on_sphere(p[0], p[1], p[2], p[3], {0, 0, 1.7320508075688774}));
}

TEST(SureCircumball, HoldsTheExactCentreOfNearlyFlatAndOrdinaryCells) {
  // Against CGAL's exact kernel (rationals: another computation than the Mpzf numerators):
  // the exact centre within center_error of the centre given, and the ball about that centre
  // holding the exact sphere. The fourth point sits at heights from 10^-3 down to 10^-17 above
  // the plane of the first three, so the determinant ranges over the cells a tile meets; the
  // coordinates are about 0, so their differences are not exact in doubles.
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int in = 0, out = 0;
  for (int i = 0; i < 300; ++i) {
    Point3 p[4];
    for (int k = 0; k < 3; ++k) p[k] = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};  // about 0: inexact differences
    const double s = u(rng), t = u(rng), h = std::pow(10.0, -3 - (i % 15));
    // In the plane of p0 p1 p2 (up to rounding), then lifted along a fixed direction by h.
    p[3] = {p[0].x + s * (p[1].x - p[0].x) + t * (p[2].x - p[0].x) + h,
            p[0].y + s * (p[1].y - p[0].y) + t * (p[2].y - p[0].y) - 0.5 * h,
            p[0].z + s * (p[1].z - p[0].z) + t * (p[2].z - p[0].z) + 0.25 * h};
    auto P = [](const Point3& q) { return K::Point_3(q.x, q.y, q.z); };
    if (CGAL::orientation(P(p[0]), P(p[1]), P(p[2]), P(p[3])) == CGAL::COPLANAR) continue;
    // The exact values (the lazy kernel's first intervals may be wide), rounded to tight intervals.
    const auto c = CGAL::exact(CGAL::circumcenter(P(p[0]), P(p[1]), P(p[2]), P(p[3])));
    const detail::SureBall b = detail::sure_circumball(p[0], p[1], p[2], p[3]);
    ASSERT_TRUE(std::isfinite(b.radius)) << i;
    const auto r2 = CGAL::to_interval(CGAL::squared_distance(c, CGAL::exact(P(p[0]))));
    const std::pair<double, double> x[3] = {CGAL::to_interval(c.x()), CGAL::to_interval(c.y()), CGAL::to_interval(c.z())};
    double off2 = 0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::fabs(b.center[k] - x[k].first), b.center_error * (1 + 1e-15)) << i;
      EXPECT_LE(std::fabs(b.center[k] - x[k].second), b.center_error * (1 + 1e-15)) << i;
      const double d = std::max(std::fabs(b.center[k] - x[k].first), std::fabs(b.center[k] - x[k].second));
      off2 += d * d;
    }
    EXPECT_GE(b.radius, std::sqrt(r2.second) + std::sqrt(off2)) << i;  // holds the exact sphere
    EXPECT_LE(b.radius, std::sqrt(r2.second) * (1 + 1e-9)) << i;       // and not much more
    // The in-sphere test against the exact kernel's bounded one, for points at the sphere's
    // rounding distance from it (and on it: the vertices), with the cell positively oriented.
    if (orientation(p) == CGAL::NEGATIVE) std::swap(p[2], p[3]);
    // Near a vertex, moved by 10^-3 to 10^-17 in a random direction: both sides of the sphere.
    for (int j = 0; j < 40; ++j) {
      Point3 q = p[j % 4];
      if (j >= 4) {
        const double e = std::pow(10.0, -3 - (j % 15));
        q = {q.x + e * u(rng), q.y + e * u(rng), q.z + e * u(rng)};
      }
      const bool want = CGAL::side_of_bounded_sphere(exact_point(p[0]), exact_point(p[1]), exact_point(p[2]),
                                                     exact_point(p[3]), exact_point(q)) != CGAL::ON_UNBOUNDED_SIDE;
      EXPECT_EQ(detail::in_or_on_sphere(p[0], p[1], p[2], p[3], q), want) << i << " " << j;
      ++(want ? in : out);
    }
  }
  EXPECT_GT(in, 2000);  // the test sees both sides
  EXPECT_GT(out, 2000);
}

TEST(HullFacetSide, PlacesPointsAsCgalTestsAnInfiniteCell) {
  // The facet's outside is +z; its circumcircle has centre (0.5, 0.5, 0) and radius √0.5.
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(detail::hull_facet_side(a, b, c, {0.2, 0.2, 1e-300}), 1);   // beyond, however little
  EXPECT_EQ(detail::hull_facet_side(a, b, c, {0.2, 0.2, -1e-300}), -1);  // behind
  EXPECT_EQ(detail::hull_facet_side(a, b, c, {0.5, 0.5, 0}), 0);       // in the plane, inside the circle
  EXPECT_EQ(detail::hull_facet_side(a, b, c, {1, 1, 0}), 0);           // on the circle: a violator too
  EXPECT_EQ(detail::hull_facet_side(a, b, c, {2, 2, 0}), -1);          // in the plane, outside
}

}  // namespace
}  // namespace ishape
