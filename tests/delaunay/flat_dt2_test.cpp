#include "ishape/delaunay/flat_dt2.h"

#include <gtest/gtest.h>

#include "ishape/core/canonical_points.h"
#include "ishape/core/errors.h"

namespace ishape {

namespace {
// Independent consistency of the flat structure: neighbours are mutual and share the edge.
void expect_consistent(const FlatDt2& dt) {
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    for (int i = 0; i < 3; ++i) {
      const TriangleId u = dt.tri_n[t][i];
      const VertexId a = dt.tri_v[t][(i + 1) % 3], b = dt.tri_v[t][(i + 2) % 3];
      int back = -1;
      for (int k = 0; k < 3; ++k)
        if (dt.tri_n[u][k] == t) back = k;
      ASSERT_GE(back, 0);
      // u has the same edge in the opposite direction.
      EXPECT_EQ(dt.tri_v[u][(back + 1) % 3], b);
      EXPECT_EQ(dt.tri_v[u][(back + 2) % 3], a);
      EXPECT_EQ(dt.tri_e[t][i], dt.tri_e[u][back]);
    }
}
}  // namespace

TEST(FlatDt2, ConvexPentagonWithCenter) {
  // Canonical ids follow the lexicographic order of these points.
  const std::vector<Point2> p = {{-1, 0.2}, {-0.5, -1}, {0, 0}, {0, 1.1}, {0.6, -0.9}, {1.1, 0.3}};
  const FlatDt2 dt = delaunay_2d(p);
  expect_consistent(dt);
  // 5 hull edges -> 5 infinite triangles; the center fans 5 finite triangles.
  EXPECT_EQ(dt.num_triangles(), 10u);
  EXPECT_EQ(dt.num_edges(), 10u);
  int finite = 0;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t) finite += !dt.is_infinite(t);
  EXPECT_EQ(finite, 5);
  EXPECT_EQ(dt.triangles_around(2).size(), 5u);  // the center
  for (EdgeId e = 0; e < dt.num_edges(); ++e) EXPECT_LT(dt.edge_v[e][0], dt.edge_v[e][1]);
}

TEST(FlatDt2, CocircularPointsGiveOneTriangulationWhateverTheOrder) {
  // A square lattice is degenerate everywhere; CGAL's symbolic perturbation decides uniquely
  // from the (canonical) points, so the flat result is the same array for a reversed input too.
  std::vector<Point2> p;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) p.push_back({double(x), double(y)});
  const FlatDt2 a = delaunay_2d(p);
  expect_consistent(a);
  EXPECT_EQ(a.num_edges(), 3u * 16 - 3 - 12);  // 3n - 3 - h with h = 12 hull vertices
  std::vector<Point3> reversed;
  for (auto it = p.rbegin(); it != p.rend(); ++it) reversed.push_back({it->x, it->y, 0});
  const FlatDt2 b = delaunay_2d(xy_of(canonicalize(reversed, 2)));
  EXPECT_EQ(a.tri_v, b.tri_v);
  EXPECT_EQ(a.edge_v, b.edge_v);
}

TEST(FlatDt2, CollinearPointsAreRejected) {
  const std::vector<Point2> p = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  EXPECT_THROW(delaunay_2d(p), InputError);
}

}  // namespace ishape
