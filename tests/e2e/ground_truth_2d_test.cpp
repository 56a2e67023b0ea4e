// Samplings of curves with a known true polygon. Dense samplings of the four named curves must be
// reconstructed exactly; on the generated families (dense, sparse, non-uniform, sharp, close
// parallel) we must find the exact polygon at least as often as the 2-opt TSP baseline.
#include <gtest/gtest.h>

#include <numbers>

#include "ishape/synth/curves2d.h"
#include "polygon_check.h"
#include "recon2d_test_util.h"
#include "tsp_2opt.h"

namespace ishape {

namespace {
bool exact(const std::vector<Point2>& truth) {
  const auto run = test::run_2d(truth);
  return run.result.dominantly_interior.empty() &&
         test::same_cycle(run.result.polygon, test::canonical_ids(run.points, truth));
}

void expect_exact(const synth::Curve& curve, double spacing, const char* what) {
  for (int k = 0; k < 4; ++k) {  // a few rotations and phases
    const auto pts = synth::transformed(
        synth::sample(curve, [&](double) { return spacing; }, 0.13 * k), 0.7 * k, {0.3, -0.1});
    SCOPED_TRACE(std::string(what) + " variant " + std::to_string(k));
    const auto run = test::run_2d(pts);
    EXPECT_EQ(test::simple_polygon_defect(run.dt.points, run.result.polygon), "");
    EXPECT_TRUE(run.result.dominantly_interior.empty());
    EXPECT_TRUE(test::same_cycle(run.result.polygon, test::canonical_ids(run.points, pts)));
  }
}
}  // namespace

TEST(GroundTruth2d, DenseCircleIsExact) { expect_exact(synth::circle(1), 2 * std::numbers::pi / 200, "circle"); }

TEST(GroundTruth2d, DenseEllipseOfAspectFiveIsExact) {
  const auto c = synth::ellipse(5, 1);
  expect_exact(c, synth::curve_length(c) / 400, "ellipse 5:1");
}

TEST(GroundTruth2d, DenseEightPointedStarWith40DegreeTipsIsExact) {
  const auto c = synth::star(8, 40);
  expect_exact(c, synth::curve_length(c) / 400, "star");
}

TEST(GroundTruth2d, ThinUWithArmsThreeSpacingsApartIsExact) {
  const double h = 0.01;
  expect_exact(synth::u_shape(3 * h, 3 * h, 50 * h), h, "thin U");
}

TEST(GroundTruth2d, FamiliesAtLeastAsOftenExactAsTwoOpt) {
  using synth::Family;
  std::printf("[ rates  ] family          ishape  2-opt  (exact true polygon, of 24 each)\n");
  for (Family f : {Family::dense, Family::sparse, Family::non_uniform, Family::sharp,
                   Family::close_parallel}) {
    int ours = 0, tsp = 0, total = 0;
    for (const auto& g : synth::ground_truth_family(f, 24, 2024)) {
      ++total;
      const bool ok = exact(g.points);
      ours += ok;
      // 2-opt on the same points (in canonical order, so it cannot see the true order).
      const auto run = test::run_2d(g.points);
      const auto tour = baseline::tsp_2opt(run.dt.points);
      tsp += test::same_cycle(tour, test::canonical_ids(run.points, g.points));
      if (!ok) std::printf("[ miss   ] %s\n", g.name.c_str());
    }
    std::printf("[ rates  ] %-15s %3d/%d %3d/%d\n", synth::family_name(f), ours, total, tsp, total);
    EXPECT_GE(ours, tsp) << synth::family_name(f);
    if (f == Family::dense || f == Family::non_uniform) {
      EXPECT_EQ(ours, total) << synth::family_name(f);
    }
  }
}

}  // namespace ishape
