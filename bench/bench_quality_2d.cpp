// ishape_bench_quality_2d: how often the exact true polygon is found, ishape against the 2-opt
// TSP baseline (nearest-neighbour start), on the ground-truth families of the tests with more
// instances, plus edge recall and time per method.
//
//   ishape_bench_quality_2d [--count N] [--seed S]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

#include "ishape/core/canonical_points.h"
#include "ishape/delaunay/flat_dt2.h"
#include "ishape/recon2d/reconstruct2d.h"
#include "ishape/synth/curves2d.h"
#include "tsp_2opt.h"

namespace {
using namespace ishape;
using Clock = std::chrono::steady_clock;

std::set<std::pair<VertexId, VertexId>> edges_of(const std::vector<VertexId>& cycle) {
  std::set<std::pair<VertexId, VertexId>> s;
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    VertexId a = cycle[i], b = cycle[(i + 1) % cycle.size()];
    s.insert({std::min(a, b), std::max(a, b)});
  }
  return s;
}

struct Score {
  int exact = 0;
  std::size_t true_edges_found = 0, true_edges = 0;
  double seconds = 0;
};

void score(Score& s, const std::vector<VertexId>& cycle, const std::vector<VertexId>& truth) {
  const auto a = edges_of(cycle), t = edges_of(truth);
  std::size_t hit = 0;
  for (const auto& e : t) hit += a.count(e);
  s.true_edges_found += hit;
  s.true_edges += t.size();
  s.exact += (hit == t.size() && a.size() == t.size());
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ishape_bench_quality_2d: exact-polygon rates, ishape vs 2-opt"};
  int count = 100;
  std::uint64_t seed = 7;
  app.add_option("--count", count, "instances per family")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "family seed");
  CLI11_PARSE(app, argc, argv);

  std::printf("%-15s %6s | %-22s | %-22s\n", "family", "points", "ishape exact  recall  s",
              "2-opt exact   recall  s");
  using synth::Family;
  for (Family f : {Family::dense, Family::sparse, Family::non_uniform, Family::sharp,
                   Family::close_parallel, Family::very_sparse, Family::very_non_uniform,
                   Family::very_sharp, Family::very_close}) {
    Score ours, tsp;
    std::size_t points = 0;
    const auto family = synth::ground_truth_family(f, count, seed);
    for (const auto& g : family) {
      std::vector<Point3> raw;
      for (const Point2& p : g.points) raw.push_back({p.x, p.y, 0});
      const PointSet set = canonicalize(raw, 2);
      points += set.points.size();
      std::vector<VertexId> truth;
      for (const Point2& p : g.points) {
        const auto it = std::lower_bound(set.points.begin(), set.points.end(), Point3{p.x, p.y, 0},
                                         [](const Point3& a, const Point3& b) { return lex_less(a, b); });
        truth.push_back(VertexId(it - set.points.begin()));
      }
      auto t0 = Clock::now();
      const FlatDt2 dt = delaunay_2d(xy_of(set));
      StageTimer timer;
      const auto r = reconstruct_2d(dt, Bc0Kind::local, timer);
      ours.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      score(ours, r.polygon, truth);
      t0 = Clock::now();
      const auto tour = baseline::tsp_2opt(dt.points);
      tsp.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      score(tsp, tour, truth);
    }
    auto line = [&](const Score& s) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%4d/%-4d %.4f %6.3f", s.exact, count,
                    double(s.true_edges_found) / double(s.true_edges), s.seconds);
      return std::string(buf);
    };
    std::printf("%-15s %6zu | %-22s | %-22s\n", synth::family_name(f), points / family.size(),
                line(ours).c_str(), line(tsp).c_str());
  }
  return 0;
}
