// ishape_bench_tiles: what tiling costs. The tiled local BC0 against the one-tile run and CGAL's
// bare Delaunay on the same points in the same run, for several tile sizes.
//
//   ishape_bench_tiles [--mesh M.off] [--points N] [--per-tile 8000,32000] [--threads T]
//
// Points: N samples of the mesh surface (uniform by area). Each configuration runs in its own
// child process, so its peak memory (VmHWM) is its own. Per tile size it prints the seconds, the
// ratio to one tile (the tiling overhead), halo rounds (min / median / max), the points the tiles
// held per input point against what they need (the vertices of their needed cells in the global
// triangulation: a lower bound for any halo rule), Kruskal candidates, closure rounds and messages.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "bench_util.h"
#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/core/canonical_points.h"
#include "ishape/io/read_mesh.h"
#include "ishape/synth/surface_sample.h"
#include "ishape/tiles/tiled_bc0.h"

namespace {
using namespace ishape;
using bench::Clock;
using bench::in_child;
using bench::seconds_since;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Tile side giving about `per_tile` points per tile over the bounding box's volume.
double side_for(std::span<const Point3> points, double per_tile) {
  const Box3 b = bounding_box(points);
  double v = 1;
  for (int k = 0; k < 3; ++k) v *= std::max(b.hi[k] - b.lo[k], 1e-12);
  return std::cbrt(v * per_tile / double(points.size()));
}

// Σ over tiles of the vertices of the cells each tile needs (tile_delaunay.h), per input point.
double needed_per_point(const FlatDt3& dt, const TileGrid& grid) {
  const VertexId n = dt.num_vertices();
  std::vector<std::uint32_t> tile(n);
  for (VertexId v = 0; v < n; ++v) tile[v] = grid.tile_of(dt.points[v]);
  std::vector<std::vector<CellId>> cells(grid.size());
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    std::array<std::uint32_t, 4> seen{};
    int k = 0;
    for (VertexId v : dt.cell_v[c])
      if (v < n && std::find(seen.begin(), seen.begin() + k, tile[v]) == seen.begin() + k)
        seen[k++] = tile[v], cells[tile[v]].push_back(c);
  }
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    for (TriangleId u : dt.triangles_around(dt.tri_e[t][2]))
      for (CellId c : dt.tri_c[u]) cells[tile[dt.tri_v[t][0]]].push_back(c);
  std::vector<std::uint32_t> stamp(n + 1, std::uint32_t(-1));
  std::size_t total = 0;
  for (std::uint32_t g = 0; g < grid.size(); ++g)
    for (CellId c : cells[g])
      for (VertexId v : dt.cell_v[c])
        if (v < n && stamp[v] != g) stamp[v] = g, ++total;
  return double(total) / double(n);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ishape_bench_tiles: the tiled local BC0 against one tile and CGAL's bare Delaunay"};
  std::string mesh_path = ISHAPE_DEFAULT_BENCH_MESH;
  std::size_t n = 200000;
  std::vector<double> per_tile{8000, 32000};
  int threads = 2;
  app.add_option("--mesh", mesh_path, "mesh to sample (.off .ply .obj)");
  app.add_option("--points", n, "points to sample")->check(CLI::Range(1000, 100000000));
  app.add_option("--per-tile", per_tile, "tile sizes, as points per tile over the box's volume")->delimiter(',');
  app.add_option("--threads", threads, "threads of the tiled and one-tile runs")->check(CLI::Range(1, 256));
  CLI11_PARSE(app, argc, argv);

  MeshData mesh;
  try {
    mesh = read_mesh_file(mesh_path, true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ishape_bench_tiles: %s: %s\n", mesh_path.c_str(), e.what());
    return 1;
  }
  // No TBB in this process before the children fork (a forked TBB has no worker threads).
  const std::vector<Point3> raw = synth::sample_surface(mesh, n, 1, 0, 1);
  std::printf("points: %zu sampled from %s, %d thread(s)\n", raw.size(), mesh_path.c_str(), threads);

  const bench::Measure bare = in_child([&] {
    std::vector<K::Point_3> pts;
    for (const Point3& p : raw) pts.emplace_back(p.x, p.y, p.z);
    const auto t = Clock::now();
    CGAL::Delaunay_triangulation_3<K> dt(pts.begin(), pts.end());
    return std::map<std::string, double>{{"total", seconds_since(t)}};
  });
  const bench::Measure one = in_child([&] {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    const std::vector<Point3> points = canonicalize(raw, 3).points;
    const auto t = Clock::now();
    const FlatDt3 dt = delaunay_3d(points, threads);
    const auto bc0 = local_bc0(dt, spanning_triangles(dt, all_triangles(dt)));
    std::map<std::string, double> s{{"total", seconds_since(t)}, {"bc0", double(bc0.size())}};
    for (std::size_t i = 0; i < per_tile.size(); ++i)
      s["needed" + std::to_string(i)] =
          needed_per_point(dt, make_tile_grid(bounding_box(points), side_for(points, per_tile[i])));
    return s;
  });
  const double b = bare.seconds.at("total"), o = one.seconds.at("total");
  std::printf("CGAL Delaunay_triangulation_3, 1 thread: %.3f s, peak %.0f bytes/point\n", b,
              double(bare.peak) / double(n));
  std::printf("one tile (flat Delaunay + local BC0):    %.3f s (%.2f× CGAL), peak %.0f bytes/point\n", o, o / b,
              double(one.peak) / double(n));
  for (std::size_t i = 0; i < per_tile.size(); ++i) {
    const bench::Measure m = in_child([&] {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
      const std::vector<Point3> points = canonicalize(raw, 3).points;
      TilingOptions options;
      options.tile_size = side_for(points, per_tile[i]);
      const auto t = Clock::now();
      const TiledBc0 r = tiled_local_bc0(points, options);
      std::vector<int> rounds = r.halo_rounds;
      std::sort(rounds.begin(), rounds.end());
      return std::map<std::string, double>{{"total", seconds_since(t)},
                                           {"tiles", double(r.tiles)},
                                           {"rounds_min", rounds.front()},
                                           {"rounds_median", rounds[rounds.size() / 2]},
                                           {"rounds_max", rounds.back()},
                                           {"held", double(r.local_points) / double(points.size())},
                                           {"candidates", double(r.candidates)},
                                           {"closure_rounds", double(r.closure_rounds)},
                                           {"messages", double(r.messages)},
                                           {"bc0", double(r.triangles.size())}};
    });
    const auto& s = m.seconds;
    std::printf("tiles of ~%.0f points: %.0f tiles, %.3f s (%.2f× one tile, %.2f× CGAL), halo rounds %.0f/%.0f/%.0f, "
                "held %.2f per point (needed %.2f), %.0f candidates, %.0f closure rounds, %.0f messages, "
                "peak %.0f bytes/point%s\n",
                per_tile[i], s.at("tiles"), s.at("total"), s.at("total") / o, s.at("total") / b, s.at("rounds_min"),
                s.at("rounds_median"), s.at("rounds_max"), s.at("held"), one.seconds.at("needed" + std::to_string(i)),
                s.at("candidates"), s.at("closure_rounds"), s.at("messages"), double(m.peak) / double(n),
                s.at("bc0") == one.seconds.at("bc0") ? "" : "  BC0 SIZE DIFFERS");
  }
  return 0;
}
