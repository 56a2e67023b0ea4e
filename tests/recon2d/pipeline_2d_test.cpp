// Each stage of the 2D pipeline on tiny configurations whose results were worked out by hand
// (see the comments for the lengths that decide them).
#include <gtest/gtest.h>

#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/inflate2d.h"
#include "ishape/recon2d/label_state2d.h"
#include "ishape/recon2d/sculpt2d.h"
#include "ishape/synth/curves2d.h"
#include "polygon_check.h"
#include "recon2d_test_util.h"

namespace ishape {

TEST(Pipeline2d, ConvexPolygonWithOneInteriorPointIsNotched) {
  // Square 4x4 with c = (2, 0.5). BC0 = the four sides + c's edges to (0,0) and (4,0), so the
  // hull is the square and c is interior. Sculpturing candidates: the bottom triangle
  // Δ = 2·√4.25 − 4 = 0.12 and the left/right ones Δ = √4.25 + √16.25 − 4 = 2.09: the bottom
  // one goes. Ids: (0,0)=0 (0,4)=1 (2,0.5)=2 (4,0)=3 (4,4)=4.
  auto run = test::run_2d({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 0.5}});
  EXPECT_EQ(run.result.inflated, 0u);
  EXPECT_EQ(run.result.sculpted, 1u);
  EXPECT_EQ(run.result.polygon, (std::vector<VertexId>{0, 2, 3, 4, 1}));
  EXPECT_TRUE(run.result.dominantly_interior.empty());
}

TEST(Pipeline2d, HullPinchedAtAVertexIsInflated) {
  // A bow tie: rectangle corners (±2, ±1) and the center v. BC0 = the two short sides (2) and
  // the four spokes (√5); the long sides (4) are not in it, so the hull is two triangles
  // meeting at v (two umbrellas). Inflating candidates top and bottom both have
  // Δ = 4 − 2√5 = −0.47; the tie goes to the smaller vertex triple {0,2,3} (bottom).
  // Ids: (-2,-1)=0 (-2,1)=1 (0,0)=2 (2,-1)=3 (2,1)=4.
  auto run = test::run_2d({{-2, -1}, {-2, 1}, {0, 0}, {2, -1}, {2, 1}});
  EXPECT_EQ(run.result.non_manifold_before_inflating, 1u);
  EXPECT_EQ(run.result.inflated, 1u);
  EXPECT_EQ(run.result.polygon, (std::vector<VertexId>{0, 3, 4, 2, 1}));
}

TEST(Pipeline2d, UmbrellaCountsOnThePinchedHull) {
  auto run = test::run_2d({{-2, -1}, {-2, 1}, {0, 0}, {2, -1}, {2, 1}});
  LabelState2d s(run.dt, run.result.bc0);
  EXPECT_EQ(s.umbrellas(2), 2);
  for (VertexId v : {0, 1, 3, 4}) EXPECT_EQ(s.umbrellas(v), 1);
  EXPECT_EQ(inflate_2d(s), 1u);
  EXPECT_EQ(s.umbrellas(2), 1);
}

TEST(Pipeline2d, DanglingBc0EdgesCountTwiceAtTheirVertices) {
  // A long thin path of BC0 edges with the outside on both sides makes its vertices
  // non-manifold (u >= 2), so inflating can reach them.
  std::vector<Point2> p = {{0, 0}, {1, 0}, {2, 0.05}, {3, 0}, {4, 0.05}, {5, 0}, {6, 0.05},
                           {0, 3}, {6, 3}};
  auto run = test::run_2d(p);
  LabelState2d s(run.dt, run.result.bc0);
  int non_manifold = 0;
  for (VertexId v = 0; v < run.dt.num_vertices(); ++v) non_manifold += s.umbrellas(v) > 1;
  EXPECT_GT(non_manifold, 0);
  EXPECT_EQ(test::simple_polygon_defect(run.dt.points, run.result.polygon), "");
  EXPECT_EQ(run.result.polygon.size() + run.result.dominantly_interior.size(), p.size());
}

TEST(Pipeline2d, Bc0ThatIsAlreadyASimplePolygonIsTheResult) {
  std::vector<Point2> p;
  const double angles[] = {0.0, 0.7, 1.3, 2.2, 2.9, 3.6, 4.4, 5.1, 5.7};
  for (double a : angles) p.push_back({3 * std::cos(a), 2 * std::sin(a)});
  auto run = test::run_2d(p);
  EXPECT_EQ(run.result.bc0.size(), p.size());
  EXPECT_EQ(run.result.inflated, 0u);
  EXPECT_EQ(run.result.sculpted, 0u);
  EXPECT_TRUE(test::same_cycle(run.result.polygon, test::canonical_ids(run.points, p)));
}

TEST(Pipeline2d, EqualLengthsDecidedByTieBreakOnly) {
  // Square with its exact center: the four spokes tie, and each corner's second edge ties
  // between two sides. The lexicographic order takes sides {0,1} {0,3} {1,4} and leaves the
  // right side out, so the right triangle is outside and the result is notched there.
  auto run = test::run_2d({{2, 2}, {0, 0}, {1, 1}, {2, 0}, {0, 2}});
  EXPECT_EQ(run.result.polygon, (std::vector<VertexId>{0, 3, 2, 4, 1}));
  // The same from any input order.
  auto again = test::run_2d({{0, 2}, {2, 0}, {1, 1}, {0, 0}, {2, 2}});
  EXPECT_EQ(again.result.polygon, run.result.polygon);
}

TEST(Pipeline2d, SculptDeltaAndCandidacy) {
  auto run = test::run_2d({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 0.5}});
  LabelState2d s(run.dt, run.result.bc0);
  int candidates = 0;
  for (TriangleId t = 0; t < run.dt.num_triangles(); ++t) {
    double d;
    if (sculpt_candidate(s, t, d)) {
      ++candidates;
      const double bottom = 2 * std::sqrt(4.25) - 4, side = std::sqrt(4.25) + std::sqrt(16.25) - 4,
                   top = 2 * std::sqrt(16.25) - 4;
      EXPECT_TRUE(std::abs(d - bottom) < 1e-12 || std::abs(d - side) < 1e-12 ||
                  std::abs(d - top) < 1e-12)
          << d;
    }
  }
  EXPECT_EQ(candidates, 4);  // all four triangles have one hull edge and c opposite it
}

}  // namespace ishape

namespace ishape {

TEST(Pipeline2d, DominantlyInteriorPointsAreReportedAndLieInside) {
  // A uniform random cloud has no curve to find; sculpturing exposes most points and leaves a
  // few that no removable triangle reaches. They are reported, and each lies strictly inside.
  std::uint64_t state = 3;
  std::vector<Point2> p;
  for (int i = 0; i < 3000; ++i) p.push_back({synth::uniform01(state), synth::uniform01(state)});
  auto run = test::run_2d(p);
  ASSERT_EQ(test::simple_polygon_defect(run.dt.points, run.result.polygon), "");
  EXPECT_GT(run.result.dominantly_interior.size(), 0u);
  EXPECT_EQ(run.result.polygon.size() + run.result.dominantly_interior.size(), p.size());
  for (VertexId v : run.result.dominantly_interior)
    EXPECT_TRUE(test::strictly_inside(run.dt.points, run.result.polygon, run.dt.points[v]));
}

}  // namespace ishape
