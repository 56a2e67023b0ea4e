// ishape_check_certification: every cell a tile needs is a cell of the global triangulation.
//
//   ishape_check_certification IN --tile-size S [--threads T] [--tiles K]
//
// A developer's check at scale, independent of the certification it checks: CGAL's one global
// Delaunay triangulation of IN (canonical points), then each tile's certified triangulation
// (tile_delaunay.h), and every cell the tile needs (incident to an owned point, or around the
// far edge of a triangle whose smallest vertex is owned) looked up among the global cells. For a
// cell that is missing it prints its vertices and the first point outside the tile's set in its
// sphere (CGAL's exact test over all points). Exit 1 if any cell is missing. `--tiles K` checks
// only the K tiles with the most points (the global triangulation is still built whole).
// Session 11 found the NaN sure ball this way (docs/tiles.md), which the tiled tests on smaller
// inputs never met.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <mutex>
#include <string>

#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/read_points.h"
#include "ishape/tiles/tile_delaunay.h"
#include "ishape/tiles/tiled_bc0.h"

namespace {
using namespace ishape;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Cell = std::array<VertexId, 4>;

// A cell's global ids ascending, the infinite vertex as n; `global` maps the cell's ids (none:
// they are global already).
Cell key_of(const Cell& cell, VertexId infinite, std::span<const VertexId> global, VertexId n) {
  Cell k;
  for (int j = 0; j < 4; ++j) k[j] = cell[j] == infinite ? n : global.empty() ? cell[j] : global[cell[j]];
  std::sort(k.begin(), k.end());
  return k;
}

// The cells of `td` its tile needs (tile_delaunay.h).
std::vector<CellId> needed_cells(const TileDelaunay& td) {
  const FlatDt3& dt = td.dt;
  const VertexId inf = dt.infinite_vertex();
  std::vector<std::uint8_t> need(dt.num_cells(), 0);
  for (CellId c = 0; c < dt.num_cells(); ++c)
    for (VertexId v : dt.cell_v[c])
      if (v != inf && td.owned[v]) need[c] = 1;
  for (TriangleId u = 0; u < dt.num_triangles(); ++u) {
    const auto& t = dt.tri_v[u];
    if (!td.owned[t[0]]) continue;
    for (CellId c : dt.cells_around(t[1])) {
      const auto& v = dt.cell_v[c];
      if (std::find(v.begin(), v.end(), t[2]) != v.end()) need[c] = 1;
    }
  }
  std::vector<CellId> out;
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (need[c]) out.push_back(c);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ishape_check_certification: every cell a tile needs is a global Delaunay cell"};
  std::string input;
  double tile_size = 0;
  int threads = 2;
  std::size_t max_tiles = 0;
  app.add_option("input", input, "3D points (any format ishape reads)")->required();
  app.add_option("--tile-size", tile_size, "side of the tile grid's cubes")->required()->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "worker threads")->check(CLI::PositiveNumber);
  app.add_option("--tiles", max_tiles, "check only this many tiles, the largest first (0: all)");
  CLI11_PARSE(app, argc, argv);
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));

  PointSet set;
  try {
    set = read_points(input);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ishape_check_certification: %s: %s\n", input.c_str(), e.what());
    return 2;
  }
  if (set.dim != 3) {
    std::fprintf(stderr, "ishape_check_certification: %s: not a 3D point set\n", input.c_str());
    return 2;
  }
  const std::span<const Point3> points = set.points;
  const VertexId n = VertexId(points.size());
  std::vector<Cell> global;
  {
    const FlatDt3 dt = delaunay_3d(points, threads);
    global.reserve(dt.num_cells());
    for (const Cell& c : dt.cell_v) global.push_back(key_of(c, dt.infinite_vertex(), {}, n));
  }
  std::sort(global.begin(), global.end());
  std::fprintf(stderr, "%s: %u points, %zu global cells\n", input.c_str(), n, global.size());

  const PointIndex buckets(points);
  const TileGrid grid = make_tile_grid(buckets.box(), tile_size);
  std::vector<std::vector<VertexId>> owned(grid.size());
  for (VertexId v = 0; v < n; ++v) owned[grid.tile_of(points[v])].push_back(v);
  std::vector<std::uint32_t> tiles;
  for (std::uint32_t g = 0; g < grid.size(); ++g)
    if (!owned[g].empty()) tiles.push_back(g);
  std::stable_sort(tiles.begin(), tiles.end(), [&](auto a, auto b) { return owned[a].size() > owned[b].size(); });
  if (max_tiles > 0 && tiles.size() > max_tiles) tiles.resize(max_tiles);

  std::mutex out;
  std::size_t done = 0, checked = 0, missing = 0;
  tbb::parallel_for(std::size_t(0), tiles.size(), [&](std::size_t i) {
    const std::uint32_t g = tiles[i];
    const TileDelaunay td = certified_tile_delaunay(points, buckets, grid.tile_box(g), owned[g]);
    const FlatDt3& dt = td.dt;
    const std::vector<CellId> need = needed_cells(td);
    std::string report;
    std::size_t bad = 0;
    for (CellId c : need) {
      const Cell k = key_of(dt.cell_v[c], dt.infinite_vertex(), td.global, n);
      if (std::binary_search(global.begin(), global.end(), k)) continue;
      char line[256];
      std::snprintf(line, sizeof line, "  tile %u: cell %u %u %u %u is not global", g, k[0], k[1], k[2], k[3]);
      report += line;
      if (k[3] != n) {  // finite: the first point outside the tile's set in its sphere
        auto P = [&](VertexId v) { return K::Point_3(points[v].x, points[v].y, points[v].z); };
        for (VertexId q = 0; q < n; ++q)
          if (!std::binary_search(td.global.begin(), td.global.end(), q) &&
              K().side_of_bounded_sphere_3_object()(P(k[0]), P(k[1]), P(k[2]), P(k[3]), P(q)) != CGAL::ON_UNBOUNDED_SIDE) {
            std::snprintf(line, sizeof line, "; point %u (not held) lies in its sphere", q);
            report += line;
            break;
          }
      }
      report += "\n";
      ++bad;
    }
    const std::lock_guard<std::mutex> lock(out);
    ++done, checked += need.size(), missing += bad;
    std::fprintf(stderr, "[%zu/%zu] tile %u: %zu owned, %zu held, %d rounds, %zu needed cells, %zu missing\n%s", done,
                 tiles.size(), g, owned[g].size(), td.global.size(), td.rounds, need.size(), bad, report.c_str());
  });
  std::printf("%zu tiles, %zu needed cells checked, %zu missing\n", tiles.size(), checked, missing);
  return missing ? 1 : 0;
}
