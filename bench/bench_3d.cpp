// ishape_bench_3d: 3D Delaunay and BC0 against CGAL's bare Delaunay_triangulation_3 on the same
// points in the same run (only ratios mean something on a noisy machine).
//
//   ishape_bench_3d [--mesh M.off] [--points N] [--repeat R]
//
// Points: N samples of the mesh surface (uniform by area, shuffled). Each configuration runs in
// its own child process, so its peak memory (VmHWM) is its own:
//   bare-1 / bare-2   CGAL's Delaunay_triangulation_3, sequential / parallel (2 threads)
//   bc0-local / bc0-greedy   ishape: flat Delaunay, spanning set, closure, classification,
//                             on 1 thread and (suffix -2) on 2 threads
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "bench_util.h"
#include "ishape/core/canonical_points.h"
#include "ishape/core/huge_pages.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/read_mesh.h"
#include "ishape/label/bc0_3d.h"
#include "ishape/synth/curves2d.h"
#include "ishape/synth/surface_sample.h"

namespace {
using namespace ishape;
using bench::Clock;
using bench::in_child;
using bench::Measure;
using bench::median;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

}  // namespace

int main(int argc, char** argv) {
  ishape::restart_with_huge_pages(argv);  // the same memory setting as the ishape tool
  CLI::App app{"ishape_bench_3d: 3D Delaunay + BC0 as ratios to CGAL's bare Delaunay"};
  std::string mesh_path = ISHAPE_DEFAULT_BENCH_MESH;
  std::size_t n = 1000000;
  int repeat = 3;
  app.add_option("--mesh", mesh_path, "mesh to sample (.off .ply .obj)");
  app.add_option("--points", n, "points to sample")->check(CLI::Range(1000, 100000000));
  app.add_option("--repeat", repeat, "repetitions (medians are reported)")->check(CLI::Range(1, 50));
  CLI11_PARSE(app, argc, argv);

  MeshData mesh;
  try {
    mesh = read_mesh_file(mesh_path, true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ishape_bench_3d: %s: %s\n", mesh_path.c_str(), e.what());
    return 1;
  }
  std::vector<Point3> raw = synth::sample_surface(mesh, n, 1, 0, 1);
  synth::shuffle(raw, 3);
  // No TBB in this process before the children fork (a forked TBB has no worker threads):
  // each child puts the points in canonical order itself.
  std::printf("points: %zu sampled from %s, repetitions: %d\n", raw.size(), mesh_path.c_str(), repeat);
  std::vector<K::Point_3> cgal_pts;
  for (const Point3& p : raw) cgal_pts.emplace_back(p.x, p.y, p.z);

  auto bare = [&](int threads) {
    return in_child([&, threads] {
      std::map<std::string, double> s;
      const auto t = Clock::now();
      if (threads == 1) {
        CGAL::Delaunay_triangulation_3<K> dt(cgal_pts.begin(), cgal_pts.end());
        s["total"] = std::chrono::duration<double>(Clock::now() - t).count();
      } else {
        using Tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<K>,
                                                         CGAL::Delaunay_triangulation_cell_base_3<K>,
                                                         CGAL::Parallel_tag>;
        using Pdt = CGAL::Delaunay_triangulation_3<K, Tds>;
        tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
        Pdt::Lock_data_structure locks(CGAL::bbox_3(cgal_pts.begin(), cgal_pts.end()), 50);
        Pdt dt(cgal_pts.begin(), cgal_pts.end(), &locks);
        s["total"] = std::chrono::duration<double>(Clock::now() - t).count();
      }
      return s;
    });
  };
  auto ours = [&](Bc0Kind kind, int threads) {
    return in_child([&, kind, threads] {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
      StageTimer timer;
      const auto t = Clock::now();
      timer.start("canonical");
      const PointSet set = canonicalize(raw, 3);
      timer.start("delaunay");
      const FlatDt3 dt = delaunay_3d(set.points, threads);
      const Bc0Result3d r = bc0_3d(dt, kind, timer);
      std::map<std::string, double> s;
      s["total"] = std::chrono::duration<double>(Clock::now() - t).count();
      for (const auto& [k, v] : timer.seconds()) s[k] = v;
      s["bc0_triangles"] = double(r.triangles.size());
      return s;
    });
  };

  std::map<std::string, std::vector<Measure>> runs;
  for (int r = 0; r < repeat; ++r) {
    runs["bare-1"].push_back(bare(1));
    runs["bare-2"].push_back(bare(2));
    runs["bc0-local"].push_back(ours(Bc0Kind::local, 1));
    runs["bc0-local-2"].push_back(ours(Bc0Kind::local, 2));
    runs["bc0-greedy"].push_back(ours(Bc0Kind::greedy, 1));
    runs["bc0-greedy-2"].push_back(ours(Bc0Kind::greedy, 2));
  }
  auto med = [&](const std::string& cfg, const std::string& key) {
    std::vector<double> v;
    for (const Measure& m : runs[cfg]) v.push_back(m.seconds.at(key));
    return median(v);
  };
  auto peak = [&](const std::string& cfg) {
    std::vector<double> v;
    for (const Measure& m : runs[cfg]) v.push_back(double(m.peak));
    return median(v) / double(raw.size());
  };
  const double b1 = med("bare-1", "total"), b2 = med("bare-2", "total");
  std::printf("CGAL Delaunay_triangulation_3, 1 thread:   %.3f s  (peak %.0f bytes/point)\n", b1, peak("bare-1"));
  std::printf("CGAL Delaunay_triangulation_3, 2 threads:  %.3f s  (speed-up %.2f, peak %.0f bytes/point)\n",
              b2, b1 / b2, peak("bare-2"));
  for (const char* cfg : {"bc0-local", "bc0-local-2", "bc0-greedy", "bc0-greedy-2"}) {
    const double d = med(cfg, "delaunay"), bc = med(cfg, "bc0"), cl = med(cfg, "classification");
    std::printf("%-12s: flat Delaunay %.3f s (%.2f), BC0 %.3f s (%.2f), classification %.3f s (%.2f), "
                "BC0+classification / bare Delaunay %.2f, %0.f triangles, peak %.0f bytes/point\n",
                cfg, d, d / b1, bc, bc / b1, cl, cl / b1, (bc + cl) / b1, med(cfg, "bc0_triangles"),
                peak(cfg));
  }
  for (const char* kind : {"local", "greedy"}) {
    const std::string one = std::string("bc0-") + kind, two = one + "-2";
    std::printf("%-6s: 2-thread speed-up: flat Delaunay %.2f, BC0+classification %.2f, whole %.2f\n", kind,
                med(one, "delaunay") / med(two, "delaunay"),
                (med(one, "bc0") + med(one, "classification")) / (med(two, "bc0") + med(two, "classification")),
                med(one, "total") / med(two, "total"));
  }
  return 0;
}
