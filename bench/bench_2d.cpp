// ishape_bench_2d: the 2D pipeline against CGAL's bare Delaunay_triangulation_2 on the same
// points in the same run (machines are noisy; only the ratio means something).
//
//   ishape_bench_2d [--points N] [--repeat R] [--variation F]
//
// Points: a closed blob sampled with spacing varying smoothly by a factor F, shuffled. Each
// repetition times (a) CGAL's Delaunay_triangulation_2 of the points and (b) the whole
// reconstruction from the same raw points: canonical order and dedupe, flat Delaunay, BC0, hull,
// inflating, sculpturing. Prints medians, the ratio and the per-stage split of (b).
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "bench_util.h"
#include "ishape/core/canonical_points.h"
#include "ishape/core/huge_pages.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/recon2d/reconstruct2d.h"
#include "ishape/synth/curves2d.h"

using ishape::bench::Clock;
using ishape::bench::median;
using ishape::bench::seconds_since;

int main(int argc, char** argv) {
  ishape::restart_with_huge_pages(argv);  // the same memory setting as the ishape tool
  using namespace ishape;
  CLI::App app{"ishape_bench_2d: 2D pipeline time as a ratio to CGAL's bare Delaunay"};
  std::size_t n = 1000000;
  int repeat = 3;
  double variation = 4;
  app.add_option("--points", n, "points on the curve")->check(CLI::Range(100, 100000000));
  app.add_option("--repeat", repeat, "repetitions (medians are reported)")->check(CLI::Range(1, 100));
  app.add_option("--variation", variation, "spacing varies by this factor along the curve");
  CLI11_PARSE(app, argc, argv);

  const synth::Curve curve = synth::blob(3, 7, 0.6);
  // h0 so that the count comes out near n: n = ∫ ds / h = (L / h0) · mean of variation^-(1+sin)/2.
  double mean_inverse = 0;
  for (int i = 0; i < 1000; ++i)
    mean_inverse += std::pow(variation, -0.5 * (1 + std::sin(2 * std::numbers::pi * (i + 0.5) / 1000))) / 1000;
  const double h0 = synth::curve_length(curve) * mean_inverse / double(n);
  std::vector<Point2> pts = synth::sample(curve, [&](double t) {
    return h0 * std::pow(variation, 0.5 * (1 + std::sin(2 * std::numbers::pi * t)));
  });
  synth::shuffle(pts, 11);
  std::vector<Point3> raw(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) raw[i] = {pts[i].x, pts[i].y, 0};
  std::printf("points: %zu (blob, spacing varying by %.3g, shuffled), repetitions: %d\n",
              pts.size(), variation, repeat);

  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_2> cgal_pts;
  cgal_pts.reserve(pts.size());
  for (const Point2& p : pts) cgal_pts.emplace_back(p.x, p.y);

  std::vector<double> bare, full;
  std::map<std::string, std::vector<double>> stages;
  std::size_t polygon = 0, interior = 0;
  for (int r = 0; r < repeat; ++r) {
    {
      const auto t = Clock::now();
      CGAL::Delaunay_triangulation_2<K> dt;
      dt.insert(cgal_pts.begin(), cgal_pts.end());
      bare.push_back(seconds_since(t));
      if (dt.number_of_vertices() != pts.size()) std::fprintf(stderr, "unexpected duplicates\n");
    }
    {
      StageTimer timer;
      const auto t = Clock::now();
      timer.start("canonical");
      const PointSet set = canonicalize(raw, 2);
      timer.start("delaunay");
      const FlatDt2 dt = delaunay_2d(xy_of(set));
      const Reconstruction2d res = reconstruct_2d(dt, Bc0Kind::local, timer);
      full.push_back(seconds_since(t));
      for (const auto& [name, s] : timer.seconds()) stages[name].push_back(s);
      polygon = res.polygon.size();
      interior = res.dominantly_interior.size();
    }
  }
  const double b = median(bare), f = median(full);
  std::printf("result: polygon of %zu vertices, %zu dominantly interior\n", polygon, interior);
  std::printf("CGAL Delaunay_triangulation_2 (bare): %.3f s\n", b);
  std::printf("ishape 2D pipeline (whole):           %.3f s\n", f);
  std::printf("ratio pipeline / bare Delaunay:        %.2f\n", f / b);
  std::printf("per stage (median s, share of bare Delaunay):\n");
  for (const char* name : {"canonical", "delaunay", "bc0", "hull", "inflating", "sculpturing"}) {
    const double s = median(stages[name]);
    std::printf("  %-12s %.3f s  %.2f\n", name, s, s / b);
  }
  return 0;
}
