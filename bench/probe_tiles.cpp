// ishape_probe_tiles: certify chosen tiles of a tiled run alone, to measure one tile's work.
//
//   ishape_probe_tiles IN --tile-size S [--tile G]... [--largest K] [--every K] [--threads T]
//                      [--together] [--fallback P,I,L] [--forest BYTES]
//
// Reads IN (canonical points, as `ishape bc0` does), lays the same tile grid, and builds the
// certified triangulation (tile_delaunay.h) of each tile named by `--tile G` (grid ids, as
// `--progress` and the tile store name them) and of the K tiles with the most points. Prints one
// line a tile: owned and held points, the needed ones per owned point (the vertices of the cells
// it must know: held minus needed is what the fetch rule took in vain), the tiles its held points
// come from (what per-tile point files would have it read), halo rounds, the first halo width,
// seconds. `--every K`
// adds every K-th non-empty tile in grid order (a sample of the run's tiles). No global
// triangulation is built, so a tile of a 2·10^7-point run is probed in seconds. Tiles run one at
// a time, so the seconds of one tile are its own; with `--together` they run tile-parallel on T
// threads, as a tiled run does, and the wall time of the whole set is printed: the same set with
// T = 1 and T = 2 gives the tile phase's speed-up from threads.
// `--fallback` sets the rounds of HaloRounds (tile_delaunay.h); `--fallback 16,1000,48` is the
// certification of sessions 8-13 (the halo box doubling from round 48).
// Session 14 used it on the tile that made the 2·10^7 run's memory peak (docs/tiles.md).
// `--forest B` searches a k-d tree per tile (as `ishape bc0` does since session 21) with B bytes
// of its pages in memory at once (0: never dropped) instead of one tree over all points, and
// prints how many pages were gathered.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ishape/io/read_points.h"
#include "ishape/tiles/tile_delaunay.h"
#include "ishape/tiles/tiled_bc0.h"

namespace {
// The points a tile cannot do without: the vertices of its needed cells (tile_delaunay.h), which
// are global cells once certified. Held minus needed is what the fetch rule took in vain.
std::size_t needed_vertices(const ishape::TileDelaunay& td) {
  using namespace ishape;
  const FlatDt3& dt = td.dt;
  std::vector<std::uint8_t> needed(dt.num_vertices() + 1, 0);
  auto mark = [&](CellId c) {
    for (VertexId v : dt.cell_v[c]) needed[v] = 1;
  };
  for (CellId c = 0; c < dt.num_cells(); ++c)
    for (VertexId v : dt.cell_v[c])
      if (v != dt.infinite_vertex() && td.owned[v]) mark(c);
  for (TriangleId t = 0; t < dt.num_triangles(); ++t) {  // owned triangles: the star of the edge v1v2
    if (!td.owned[dt.tri_v[t][0]]) continue;
    for (TriangleId u : dt.triangles_around(dt.tri_e[t][2]))
      for (CellId c : dt.tri_c[u]) mark(c);
  }
  return std::size_t(std::count(needed.begin(), needed.end() - 1, 1));
}
}  // namespace

int main(int argc, char** argv) {
  using namespace ishape;
  CLI::App app{"ishape_probe_tiles: certify chosen tiles alone and print their work"};
  std::string input;
  double tile_size = 0;
  int threads = 1;
  std::vector<std::uint32_t> chosen;
  std::size_t largest = 0;
  std::vector<int> fallback;
  std::size_t every = 0;
  bool together = false;
  long long forest = -1;
  app.add_option("input", input, "3D points (any format ishape reads)")->required();
  app.add_option("--tile-size", tile_size, "side of the tile grid's cubes")->required()->check(CLI::PositiveNumber);
  app.add_option("--tile", chosen, "a tile's grid id (repeatable)");
  app.add_option("--largest", largest, "also the K tiles with the most points");
  app.add_option("--every", every, "also every K-th non-empty tile in grid order")->check(CLI::PositiveNumber);
  app.add_flag("--together", together, "run the tiles in parallel on --threads threads");
  app.add_option("--fallback", fallback, "the rounds P,I,L of HaloRounds (default: the product's)")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--forest", forest, "a k-d tree per tile, this many bytes of them at once (0: all)");
  app.add_option("--threads", threads, "threads for the k-d tree's construction")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (chosen.empty() && largest == 0 && every == 0) {
    std::fprintf(stderr, "ishape_probe_tiles: name tiles with --tile G, --largest K or --every K\n");
    return 2;
  }
  HaloRounds rounds;
  if (!fallback.empty()) rounds = {fallback[0], fallback[1], fallback[2]};
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));

  PointSet set;
  try {
    set = read_points(input);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ishape_probe_tiles: %s: %s\n", input.c_str(), e.what());
    return 2;
  }
  if (set.dim != 3) {
    std::fprintf(stderr, "ishape_probe_tiles: %s: not a 3D point set\n", input.c_str());
    return 2;
  }
  const std::span<const Point3> points = set.points;
  const TileGrid grid = make_tile_grid(bounding_box(points), tile_size);
  std::vector<std::vector<VertexId>> owned(grid.size());
  for (VertexId v = 0; v < VertexId(points.size()); ++v) owned[grid.tile_of(points[v])].push_back(v);
  std::vector<std::span<const VertexId>> groups;
  for (const auto& o : owned)
    if (!o.empty()) groups.push_back(o);
  std::optional<PointIndex> index_storage;
  if (forest >= 0) index_storage.emplace(points, groups, std::size_t(forest));
  else index_storage.emplace(points);
  const PointIndex& index = *index_storage;
  for (std::uint32_t g : chosen)
    if (g >= grid.size() || owned[g].empty()) {
      std::fprintf(stderr, "ishape_probe_tiles: tile %u is %s\n", g, g >= grid.size() ? "not in the grid" : "empty");
      return 2;
    }
  std::vector<std::uint32_t> nonempty;
  for (std::uint32_t g = 0; g < grid.size(); ++g)
    if (!owned[g].empty()) nonempty.push_back(g);
  if (every > 0)
    for (std::size_t i = 0; i < nonempty.size(); i += every) chosen.push_back(nonempty[i]);
  if (largest > 0) {
    std::vector<std::uint32_t> by_size = nonempty;
    std::stable_sort(by_size.begin(), by_size.end(), [&](auto a, auto b) { return owned[a].size() > owned[b].size(); });
    by_size.resize(std::min(largest, by_size.size()));
    chosen.insert(chosen.end(), by_size.begin(), by_size.end());
  }
  std::fprintf(stderr, "%s: %zu points, grid %d x %d x %d of side %g\n", input.c_str(), points.size(), grid.dims[0],
               grid.dims[1], grid.dims[2], grid.side);
  std::printf("tile\towned\theld\theld_per_owned\tneeded_per_owned\tsource_tiles\trounds\tinitial_halo\tseconds\n");
  std::mutex print;
  double total = 0;  // the tiles' own seconds
  std::size_t owned_total = 0;
  auto probe = [&](std::uint32_t g) {
    const auto start = std::chrono::steady_clock::now();
    const TileDelaunay td = certified_tile_delaunay(points, index, grid.tile_box(g), owned[g], -1, rounds);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t needed = needed_vertices(td);
    std::vector<std::uint32_t> sources;  // the tiles that own the held points
    for (VertexId v : td.global) sources.push_back(grid.tile_of(points[v]));
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    const std::lock_guard<std::mutex> lock(print);
    total += seconds, owned_total += owned[g].size();
    std::printf("%u\t%zu\t%zu\t%.2f\t%.2f\t%zu\t%d\t%.4g\t%.2f\n", g, owned[g].size(), td.global.size(),
                double(td.global.size()) / double(owned[g].size()), double(needed) / double(owned[g].size()),
                sources.size(), td.rounds, td.initial_halo, seconds);
    std::fflush(stdout);
  };
  const auto start = std::chrono::steady_clock::now();
  if (together)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chosen.size(), 1), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) probe(chosen[i]);
    });
  else
    for (std::uint32_t g : chosen) probe(g);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "%zu tiles, %zu owned points, %.2f s of tiles, %.2f s wall on %d threads%s: %.0f owned points/s\n",
               chosen.size(), owned_total, total, wall, threads, together ? " (together)" : "", double(owned_total) / wall);
  if (forest >= 0) {
    const PointIndex::CacheStats c = index.cache_stats();
    std::fprintf(stderr, "forest: %zu pages gathered, %zu points in them (%.2f per owned point probed), "
                 "at most %.1f MB of pages at once beside %.1f MB of trees\n", c.pages_gathered, c.points_gathered,
                 double(c.points_gathered) / double(std::max<std::size_t>(owned_total, 1)), double(c.peak_bytes) / 1e6,
                 double(c.resident_bytes) / 1e6);
  }
  return 0;
}
