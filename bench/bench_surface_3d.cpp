// ishape_bench_surface_3d: the 3D surface against CGAL's Advancing Front Surface Reconstruction
// (the interpolating peer) on the same inputs in the same run, and the reconstruction's speed as a
// ratio to CGAL's bare Delaunay construction.
//
//   ishape_bench_surface_3d [--data DIR]            comparison table (shared meshes, their 10% and
//                                                   2% vertex subsets, the knot with 0.5% noise)
//   ishape_bench_surface_3d --speed N [--repeat R]  N points sampled from the elephant
//   ishape_bench_surface_3d --corpus DIR            every closed manifold mesh in DIR (.off), its
//                                                   vertex set through both tools, and a tally
//                                                   (DIR: e.g. libcgal-demo's data/meshes)
//   ishape_bench_surface_3d --dense [--sizes N,..] [--seeds S,..]
//                                                   uniform samples of the shared meshes at those
//                                                   sizes and seeds through both tools, and a tally
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench_util.h"
#include "ishape/core/canonical_points.h"
#include "ishape/core/huge_pages.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/read_mesh.h"
#include "ishape/mesh/mesh_topology.h"
#include "ishape/mesh/surface_quality.h"
#include "ishape/recon3d/reconstruct3d.h"
#include "ishape/synth/curves2d.h"
#include "ishape/synth/surface_sample.h"
#include "ishape/synth/vertex_variants.h"

namespace {
using namespace ishape;
using bench::Clock;
using bench::seconds_since;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Row {
  double seconds = 0;
  SurfaceQuality q;
};

Row run_ishape(const PointSet& set, const MeshData* truth) {
  Row r;
  const auto t = Clock::now();
  const FlatDt3 dt = delaunay_3d(set.points, 1);
  StageTimer timer;
  const Reconstruction3d rec = reconstruct_3d(dt, {}, timer);
  r.seconds = seconds_since(t);
  MeshData m;
  m.vertices = set.points;
  m.triangles = rec.faces;
  r.q = surface_quality(m, set.points, truth);
  return r;
}

Row run_afsr(const PointSet& set, const MeshData* truth) {
  Row r;
  std::vector<K::Point_3> pts;
  for (const Point3& p : set.points) pts.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> facets;
  const auto t = Clock::now();
  CGAL::advancing_front_surface_reconstruction(pts.begin(), pts.end(), std::back_inserter(facets));
  r.seconds = seconds_since(t);
  MeshData m;
  m.vertices = set.points;
  for (const auto& f : facets) m.triangles.push_back({VertexId(f[0]), VertexId(f[1]), VertexId(f[2])});
  r.q = surface_quality(m, set.points, truth);
  return r;
}

void print_row(const std::string& name, const char* tool, const Row& r, bool full) {
  const auto& t = r.q.topology;
  std::printf("| %s | %s | %.3f | %s | %zu | %zu (%.1f%%) | %zu | %s |", name.c_str(), tool, r.seconds,
              r.q.closed_manifold() ? "yes" : "no", t.boundary_edges, r.q.uninterpolated,
              100.0 * double(r.q.uninterpolated) / double(std::max<std::size_t>(1, t.vertices_used + r.q.uninterpolated)),
              t.components, t.genus ? std::to_string(*t.genus).c_str() : "-");
  if (r.q.truth) std::printf(" %.4f |", r.q.truth->hausdorff_relative);
  else std::printf(" - |");
  if (r.q.truth && full) std::printf(" %.3f |\n", r.q.truth->recall);
  else std::printf(" - |\n");
}

// f(model, truth) for each shared mesh found in `dir` (a missing one is skipped with a word).
template <class F>
void for_each_shared_mesh(const std::string& dir, F&& f) {
  for (const char* model : {"knot", "elephant", "fandisk", "triceratops"}) {
    const std::string path = dir + "/" + model + ".off";
    if (!std::filesystem::exists(path)) {
      std::fprintf(stderr, "ishape_bench_surface_3d: %s: missing, skipped\n", path.c_str());
      continue;
    }
    f(std::string(model), read_mesh_file(path, true));
  }
}

int compare(const std::string& dir) {
  std::printf("| input | tool | seconds | closed manifold | boundary edges | uninterpolated | "
              "components | genus | Hausdorff / diagonal | recall |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for_each_shared_mesh(dir, [](const std::string& model, const MeshData& truth) {
    struct Case {
      std::string name;
      std::vector<Point3> points;
      bool full;
    };
    std::vector<Case> cases{{model, truth.vertices, true},
                            {model + " 10%", synth::vertex_variant(truth.vertices, 0.10, 0, 1), false},
                            {model + " 2%", synth::vertex_variant(truth.vertices, 0.02, 0, 1), false}};
    if (model == "knot")
      cases.push_back({"knot noise 0.5%", synth::vertex_variant(truth.vertices, 1, 0.005, 1), false});
    for (const Case& c : cases) {
      const PointSet set = canonicalize(c.points, 3);
      print_row(c.name, "ishape", run_ishape(set, &truth), c.full);
      print_row(c.name, "CGAL AFSR", run_afsr(set, &truth), c.full);
      std::fflush(stdout);
    }
  });
  return 0;
}

// The tally of one tool over a corpus: how many results meet each bar of issue 4 that applies
// to any closed mesh (closed manifold, one component, the truth's genus, uninterpolated <= 0.5%,
// Hausdorff <= 1% of the diagonal).
struct Tally {
  std::size_t runs = 0, closed = 0, one_piece = 0, genus = 0, interpolating = 0, near = 0;
  double seconds = 0;
  void add(const Row& r, long long truth_genus) {
    const auto& t = r.q.topology;
    ++runs;
    seconds += r.seconds;
    closed += r.q.closed_manifold();
    one_piece += r.q.closed_manifold() && t.components == 1;
    genus += r.q.closed_manifold() && t.genus && *t.genus == truth_genus;
    interpolating += double(r.q.uninterpolated) <= 0.005 * double(t.vertices_used + r.q.uninterpolated);
    near += r.q.truth && r.q.truth->hausdorff_relative <= 0.01;
  }
  void print(const char* tool) const {
    std::printf("| %s | %zu | %zu | %zu | %zu | %zu | %zu | %.1f |\n", tool, runs, closed, one_piece, genus,
                interpolating, near, seconds);
  }
};

int corpus(const std::string& dir, std::size_t min_vertices, std::size_t max_vertices) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".off") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir + ": no .off meshes");
  std::printf("| input | vertices | genus | tool | seconds | closed manifold | boundary edges | uninterpolated | "
              "components | genus | Hausdorff / diagonal | recall |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  Tally ours, afsr;
  std::size_t skipped = 0;
  for (const auto& path : files) {
    MeshData truth;
    try {
      truth = read_mesh_file(path.string(), true);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ishape_bench_surface_3d: %s: %s, skipped\n", path.c_str(), e.what());
      ++skipped;
      continue;
    }
    const MeshTopology t = mesh_topology(truth);
    // Only closed manifold truths of one piece, whose genus the result must match.
    if (!t.closed || !t.manifold || !t.genus || t.components != 1 || truth.vertices.size() < min_vertices ||
        truth.vertices.size() > max_vertices) {
      ++skipped;
      continue;
    }
    const PointSet set = canonicalize(truth.vertices, 3);
    const std::string name = path.stem().string();
    const std::string head = name + " | " + std::to_string(set.points.size()) + " | " + std::to_string(*t.genus);
    const Row a = run_ishape(set, &truth), b = run_afsr(set, &truth);
    print_row(head, "ishape", a, true);
    print_row(head, "CGAL AFSR", b, true);
    std::fflush(stdout);
    ours.add(a, *t.genus);
    afsr.add(b, *t.genus);
  }
  std::printf("\n%zu meshes skipped (open, non-manifold, several pieces, unreadable or outside %zu-%zu vertices)\n\n",
              skipped, min_vertices, max_vertices);
  std::printf("| tool | inputs | closed manifold | and one component | and the truth's genus | uninterpolated <= 0.5%% | "
              "Hausdorff <= 1%% | seconds |\n|---|---|---|---|---|---|---|---|\n");
  ours.print("ishape");
  afsr.print("CGAL AFSR");
  return 0;
}

// Dense uniform samples: the easiest input in principle, and one the bars (vertex sets and their
// subsets) do not cover. Each shared mesh at each size and seed through both tools.
int dense(const std::string& dir, const std::vector<std::size_t>& sizes, const std::vector<std::uint64_t>& seeds) {
  std::printf("| input | points | seed | tool | seconds | closed manifold | boundary edges | uninterpolated | "
              "components | genus (truth) | Hausdorff / diagonal |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  Tally ours, afsr;
  for_each_shared_mesh(dir, [&](const std::string& model, const MeshData& truth) {
    const auto truth_genus = mesh_topology(truth).genus;
    for (std::size_t n : sizes)
      for (std::uint64_t seed : seeds) {
        const PointSet set = canonicalize(synth::sample_surface(truth, n, 1, 0, seed), 3);
        for (int tool = 0; tool < 2; ++tool) {
          const Row r = tool == 0 ? run_ishape(set, &truth) : run_afsr(set, &truth);
          const auto& t = r.q.topology;
          std::printf("| %s | %zu | %llu | %s | %.2f | %s | %zu | %zu | %zu | %s (%s) | %.4f |\n", model.c_str(), n,
                      static_cast<unsigned long long>(seed), tool == 0 ? "ishape" : "CGAL AFSR", r.seconds,
                      r.q.closed_manifold() ? "yes" : "no", t.boundary_edges, r.q.uninterpolated, t.components,
                      t.genus ? std::to_string(*t.genus).c_str() : "-",
                      truth_genus ? std::to_string(*truth_genus).c_str() : "-", r.q.truth->hausdorff_relative);
          std::fflush(stdout);
          (tool == 0 ? ours : afsr).add(r, truth_genus.value_or(-1000));
        }
      }
  });
  std::printf("\n| tool | inputs | closed manifold | and one component | and the truth's genus | uninterpolated <= 0.5%% | "
              "Hausdorff <= 1%% | seconds |\n|---|---|---|---|---|---|---|---|\n");
  ours.print("ishape");
  afsr.print("CGAL AFSR");
  return 0;
}

int speed(std::size_t n, int repeat) {
  const MeshData mesh = read_mesh_file(ISHAPE_DEFAULT_BENCH_MESH, true);
  std::vector<Point3> raw = synth::sample_surface(mesh, n, 1, 0, 1);
  synth::shuffle(raw, 3);
  std::vector<K::Point_3> cgal_pts;
  for (const Point3& p : raw) cgal_pts.emplace_back(p.x, p.y, p.z);
  std::printf("points: %zu sampled from %s, repetitions: %d, 1 thread\n", raw.size(),
              ISHAPE_DEFAULT_BENCH_MESH, repeat);
  std::vector<bench::Measure> bare, ours;
  for (int r = 0; r < repeat; ++r) {
    bare.push_back(bench::in_child([&] {
      const auto t = Clock::now();
      CGAL::Delaunay_triangulation_3<K> dt(cgal_pts.begin(), cgal_pts.end());
      return std::map<std::string, double>{{"total", seconds_since(t)}};
    }));
    ours.push_back(bench::in_child([&] {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
      keep_freed_memory();  // as the tool's one-tile runs do
      StageTimer timer;
      const auto t = Clock::now();
      timer.start("canonical");
      const PointSet set = canonicalize(raw, 3);
      timer.start("delaunay");
      const FlatDt3 dt = delaunay_3d(set.points, 1);
      const Reconstruction3d rec = reconstruct_3d(dt, {}, timer);
      std::map<std::string, double> s{{"total", seconds_since(t)}};
      for (const auto& [k, v] : timer.seconds()) s[k] = v;
      s["faces"] = double(rec.faces.size());
      s["uninterpolated"] = double(rec.off_surface.size());
      return s;
    }));
  }
  auto med = [](const std::vector<bench::Measure>& runs, const std::string& key) {
    std::vector<double> v;
    for (const auto& m : runs) v.push_back(m.seconds.count(key) ? m.seconds.at(key) : 0.0);
    return bench::median(v);
  };
  const double b = med(bare, "total"), o = med(ours, "total");
  std::printf("CGAL Delaunay_triangulation_3: %.3f s\nishape reconstruct (canonical + Delaunay + all "
              "stages): %.3f s, ratio %.2f (target <= 3)\n", b, o, o / b);
  for (const char* st : {"canonical", "delaunay", "bc0", "conforming", "holes", "segmentation", "inflating",
                         "sculpturing", "connecting", "fairing", "extract"})
    std::printf("  %-13s %.3f s  (%.2f of bare Delaunay)\n", st, med(ours, st), med(ours, st) / b);
  std::printf("faces %.0f, uninterpolated %.0f, peak %.0f bytes/point (CGAL alone %.0f)\n",
              med(ours, "faces"), med(ours, "uninterpolated"), double(ours[0].peak) / double(n),
              double(bare[0].peak) / double(n));
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  ishape::restart_with_huge_pages(argv);
  CLI::App app{"ishape_bench_surface_3d: the 3D surface vs CGAL Advancing Front, and its speed"};
  std::string dir = ISHAPE_DEFAULT_BENCH_DATA;
  std::size_t n = 0, min_vertices = 300, max_vertices = 60000;
  int repeat = 3;
  std::string corpus_dir;
  app.add_option("--data", dir, "directory with knot.off, elephant.off, fandisk.off, triceratops.off");
  app.add_option("--corpus", corpus_dir, "instead: every closed manifold .off mesh of one piece in this directory");
  app.add_option("--min-vertices", min_vertices, "--corpus: skip smaller meshes");
  app.add_option("--max-vertices", max_vertices, "--corpus: skip larger meshes");
  app.add_option("--speed", n, "time the reconstruction of this many sampled points instead")
      ->check(CLI::Range(1000, 100000000));
  app.add_option("--repeat", repeat, "repetitions for --speed (medians)")->check(CLI::Range(1, 50));
  bool dense_samples = false;
  std::vector<std::size_t> sizes{100000, 200000, 300000, 500000};
  std::vector<std::uint64_t> seeds{1, 2};
  app.add_flag("--dense", dense_samples, "instead: uniform samples of the shared meshes (--sizes, --seeds)");
  app.add_option("--sizes", sizes, "--dense: sample sizes")->delimiter(',')->check(CLI::Range(100, 100000000));
  app.add_option("--seeds", seeds, "--dense: sampling seeds")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  try {
    if (dense_samples) return dense(dir, sizes, seeds);
    if (!corpus_dir.empty()) return corpus(corpus_dir, min_vertices, max_vertices);
    return n ? speed(n, repeat) : compare(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ishape_bench_surface_3d: %s\n", e.what());
    return 1;
  }
}
