#include "delaunay_run.h"

#include <algorithm>
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include "ishape/core/huge_pages.h"
#include "ishape/tiles/memory_plan.h"
#include "ishape/tiles/tiled_bc0.h"

namespace ishape::cli {

namespace {
TriangleId triangle_of(const FlatDt3& dt, const std::array<VertexId, 3>& v) {
  const TriangleId t = find_triangle(dt, v);
  if (t == kNone) throw std::logic_error("tiles: a BC0 triangle is not in the stitched triangulation");
  return t;
}
// The work directory of a tiled run: the given one, or a new temporary one; the tile files go at
// the end unless kept (and, for a given directory, stay when the run fails, for --resume).
class WorkDir {
 public:
  WorkDir(const CommonOptions& o) : keep_(o.keep_work_dir), given_(!o.work_dir.empty()) {
    if (given_) {
      path_ = o.work_dir;
      return;
    }
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/ishape-work-XXXXXX";
    if (!::mkdtemp(pattern.data())) throw OutputError(pattern + ": cannot create a temporary work directory");
    path_ = pattern;
  }
  ~WorkDir() {
    if (!keep_ && !given_) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
  }
  const std::string& path() const { return path_; }
  bool keep() const { return keep_; }

 private:
  std::string path_;
  bool keep_, given_;
};
}  // namespace

namespace {
// All the points in memory: the stream's own, or read from it.
std::span<const Point3> resident(const PointStream& points, std::vector<Point3>& loaded) {
  if (!points.resident.empty() || points.count == 0) return points.resident;
  loaded.resize(points.count);
  points.for_each_block([&](VertexId first, std::span<const Point3> block) {
    std::copy(block.begin(), block.end(), loaded.begin() + first);
  });
  return loaded;
}
}  // namespace

DelaunayRun delaunay_run(const PointStream& points, const CommonOptions& common, Bc0Kind kind,
                         const std::string& input, StageTimer& timer, bool stitch, bool classify) {
  DelaunayRun run;
  const std::size_t n = points.count;
  std::vector<Point3> loaded;  // the points, when a step needs them all and they are on disk
  // Without --tile-size, a memory limit chooses: one tile when a one-tile run fits in it, else
  // tiles of the side plan_tile_memory gives (tiles/memory_plan.h). The stages after the tiles
  // still hold the whole triangulation, which is said (docs/tiles.md).
  const TileMemoryPlan plan = common.memory_limit > 0
                                  ? plan_tile_memory(n, common.memory_limit, worker_threads(common), points.resident.empty())
                                  : TileMemoryPlan{};
  double tile_size = common.tile_size;
  if (tile_size < 0 && common.memory_limit > 0 && !plan.one_tile) {
    tile_size = default_tile_size(points, plan.max_tile_points);
    if (!common.quiet && stitch)
      std::fprintf(stderr,
                   "ishape: --memory-limit %.0f MB: tiles of side %g; it bounds the tile phase only: the "
                   "stages after it hold the whole triangulation, about %.0f MB\n",
                   double(common.memory_limit) / 1048576.0, tile_size, plan.one_tile_bytes / 1048576.0);
    else if (!common.quiet)
      std::fprintf(stderr, "ishape: --memory-limit %.0f MB: tiles of side %g (BC0 classified tile by tile)\n",
                   double(common.memory_limit) / 1048576.0, tile_size);
  }
  if (tile_size <= 0) {
    keep_freed_memory();  // the one-tile stages reuse their freed arrays (core/huge_pages.h)
    timer.start("delaunay");
    run.dt = with_file(input, [&] { return delaunay_3d(resident(points, loaded), worker_threads(common)); });
    return run;
  }
  if (n < 4)
    throw InputError(input + ": only " + std::to_string(n) +
                     " point(s); at least 4 are needed in 3D");
  if (common.memory_limit > 0 && !common.quiet && plan.may_exceed)
    std::fprintf(stderr,
                 "ishape: warning: --memory-limit %.0f MB may be exceeded: the whole-input arrays (the points' "
                 "owners and index, BC0 and its classification) stay in memory, about %.0f MB for %zu points\n",
                 double(common.memory_limit) / 1048576.0, plan.global_bytes / 1048576.0, n);
  TilingOptions options;
  options.tile_size = tile_size;
  options.keep_cells = stitch;
  options.classify = classify || !stitch;
  options.flight_bytes = plan.flight_bytes;
  options.index_cache_bytes = plan.index_cache_bytes;
  const auto begin = std::chrono::steady_clock::now();
  auto last = begin;
  // A progress line at most once a second, and always the last of a pass.
  auto due = [&](std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done != total && now - last < std::chrono::seconds(1)) return false;
    last = now;
    return true;
  };
  if (show_progress(common))
    options.progress = [&](std::size_t done, std::size_t total, std::size_t points_done) {
      if (!due(done, total)) return;
      const double s = std::chrono::duration<double>(last - begin).count();
      if (points_done == 0)  // only tiles resumed from the work directory so far: no rate to give
        std::fprintf(stderr, "ishape: tiles %zu/%zu, read back from the work directory, %.0f MB in use\n", done,
                     total, double(current_rss_bytes()) / 1e6);
      else
        std::fprintf(stderr, "ishape: tiles %zu/%zu, %.0f points/s triangulated, %.0f MB in use\n", done, total,
                     double(points_done) / std::max(s, 1e-9), double(current_rss_bytes()) / 1e6);
    };
  if (show_progress(common))
    options.phase_started = [&](const char* phase) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      std::fprintf(stderr, "ishape: tiles: %s (at %.1f s, %.0f MB in use, peak so far %.0f MB)\n", phase, s,
                   double(current_rss_bytes()) / 1e6, double(peak_rss_bytes()) / 1e6);
    };
  if (show_progress(common))
    options.step_progress = [&](const char* step, std::size_t done, std::size_t total) {
      if (!due(done, total)) return;
      std::fprintf(stderr, "ishape: tiles: %s: tiles %zu/%zu, %.0f MB in use\n", step, done, total,
                   double(current_rss_bytes()) / 1e6);
    };
  timer.start("tiles");
  const TileGrid grid = [&] {
    try {
      return make_tile_grid(bounding_box(points), tile_size);
    } catch (const std::invalid_argument& e) {
      throw UsageError(input + ": --tile-size is too small: " + e.what());
    }
  }();
  if (kind == Bc0Kind::greedy && grid.size() > 1)
    throw UsageError("--bc0 greedy is the one-tile reference (its closure cascades do not tile, "
                     "ALGORITHMS.md §3.2); with --tile-size " + std::to_string(tile_size) +
                     " there are " + std::to_string(grid.size()) + " tiles: use --bc0 local");
  if (common.resume && common.work_dir.empty())
    throw UsageError("--resume needs --work-dir: the directory of the run to resume");
  const bool use_store = !common.work_dir.empty() || common.memory_limit > 0 || common.keep_work_dir;
  std::optional<WorkDir> work;
  std::optional<TileStore> store;
  if (use_store && grid.size() > 1) {
    work.emplace(common);
    store.emplace(work->path(), tiling_run_key(points, options));
    options.store = &*store;
    options.resume = common.resume;
    // Triangulations stay in memory in what the plan leaves them; the others are read back.
    if (common.memory_limit > 0) options.keep_bytes = plan.keep_bytes;
    if (!common.quiet)
      options.notice = [](const std::string& line) { std::fprintf(stderr, "ishape: warning: %s\n", line.c_str()); };
  }
  TiledBc0 tiled = with_file(input, [&] { return tiled_local_bc0(points, options); });
  if (store && !work->keep()) store->remove_files(tiled.grid_tiles);
  if (stitch) {
    timer.start("stitch");
    const std::span<const Point3> all = resident(points, loaded);
    run.dt = flat_dt3_from_cells(std::vector<Point3>(all.begin(), all.end()), std::move(tiled.cells));
    std::vector<TriangleId> bc0;
    bc0.reserve(tiled.triangles.size());
    for (const auto& v : tiled.triangles) bc0.push_back(triangle_of(run.dt, v));
    std::sort(bc0.begin(), bc0.end());
    run.bc0 = std::move(bc0);
  }
  if (options.classify) {
    run.bc0_triples = std::move(tiled.triangles);
    run.classes = std::move(tiled.classes);
    run.cells = tiled.delaunay_cells, run.triangles = tiled.delaunay_triangles, run.edges = tiled.delaunay_edges;
  }
  run.spanning = tiled.spanning;
  std::map<int, std::size_t> rounds;
  for (int r : tiled.halo_rounds) ++rounds[r];
  nlohmann::json hist = nlohmann::json::object();
  for (const auto& [r, n] : rounds) hist[std::to_string(r)] = n;
  run.tiling = {{"tile_size", grid.side},
                {"tile_size_from_memory_limit", common.tile_size < 0},
                {"largest_tile_points", tiled.largest_tile},
                {"grid", {grid.dims[0], grid.dims[1], grid.dims[2]}},
                {"tiles", tiled.tiles},
                {"points_per_tile", double(n) / double(tiled.tiles)},
                {"halo_rounds", hist},
                {"local_points_per_point", double(tiled.local_points) / double(n)},
                {"most_points_held_by_a_tile", tiled.most_held},
                {"kruskal_candidates", tiled.candidates},
                {"closure_rounds", tiled.closure_rounds},
                {"closure_messages", tiled.messages},
                {"closure_edge_scans", tiled.closure_edge_scans},
                {"closure_work_relative_to_one_tile",
                 tiled.bc0_edges ? double(tiled.closure_edge_scans) / double(tiled.bc0_edges) : 1.0},
                {"index_pages_gathered", tiled.index_pages_gathered},
                {"index_points_gathered_per_point", double(tiled.index_points_gathered) / double(n)},
                {"index_peak_bytes", tiled.index_peak_bytes},
                {"index_tree_bytes", tiled.index_resident_bytes}};
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& [name, s] : tiled.phase_seconds) phases[name] = s;
  run.tiling["phase_seconds"] = phases;
  if (store) {
    run.tiling["work_dir"] = work->keep() ? nlohmann::json(work->path()) : nlohmann::json(nullptr);
    run.tiling["tiles_resumed"] = tiled.resumed;
    run.tiling["tiles_recomputed"] = tiled.recomputed;
    run.tiling["triangulations_read_back"] = tiled.reloads;
    run.tiling["memory_limit_bytes"] = common.memory_limit;
    if (tiled.tiles_in_flight > 0) {
      run.tiling["tiles_in_flight"] = tiled.tiles_in_flight;
      run.tiling["tiles_that_waited_for_memory"] = tiled.flight_waits;
      run.tiling["most_bytes_claimed_by_tiles_in_flight"] = tiled.flight_peak_bytes;
    }
  }
  return run;
}

}  // namespace ishape::cli
