// include/ishape/tiles/memory_plan.h
#pragma once
#include <cstddef>
#include <cstdint>

namespace ishape {

// What a one-tile run takes per point (bench/ishape_bench_tiles: flat Delaunay and BC0).
inline constexpr double kOneTileBytesPerPoint = 2600;
// What a tiled bc0 holds for the whole input besides the tiles, at its largest (docs/tiles.md,
// "Session 12"): during the triangulations the points and the tiles' k-d trees (about 45 bytes a
// point with the owned lists since session 21; one tree with its copy of the points made it 83),
// plus their pages (index_cache_bytes); in the Kruskal the points, the candidates (24 bytes
// each, about 1.3 a point) and a union-find (8); after them BC0 (28), the points and the
// classification's arrays and lists (estimated, about 90 together).
inline constexpr double kGlobalBytesPerPoint = 120;
// The same when the points stay on disk (a tiled bc0 under --memory-limit, session 24): at 2·10^7
// points the tile phase held about 26 bytes a point besides the tiles and the index's pages (the
// trees' nodes and ids, the owners and owned lists, the mark bytes), and the Kruskal about 40 (the
// candidates, a union-find, the owners); rounded up.
inline constexpr double kGlobalBytesPerPointOnDisk = 64;

// How `--memory-limit` is shared by a tiled run (docs/tiles.md, "Tile size and tiles in flight").
struct TileMemoryPlan {
  bool one_tile = false;            // a one-tile run fits: tiling would only cost time
  double one_tile_bytes = 0;        // its estimate
  double global_bytes = 0;          // the whole-input arrays of a tiled run
  std::uint64_t flight_bytes = 0;   // the tiles in flight (flight_budget.h)
  std::uint64_t keep_bytes = 0;     // triangulations kept in memory between phases
  std::size_t index_cache_bytes = 0;  // pages of the tiles' k-d trees at once (point_index.h)
  std::size_t max_tile_points = 0;  // owned points of the largest tile, for the tile side
  bool may_exceed = false;          // the whole-input arrays and the tiles in flight pass the limit
};

// The tiles in flight get three quarters of what the limit leaves after the whole-input arrays,
// and at least a quarter of the limit; kept triangulations what is left after both (at most a
// quarter of what the arrays leave). The largest tile is what the tiles in flight hold, one per
// thread at kTileBytesPerOwnedPoint, never below 16 000 points (below that, halos cost more than
// the tiles save). `memory_limit` > 0.
TileMemoryPlan plan_tile_memory(std::size_t points, std::uint64_t memory_limit, int threads,
                                bool points_on_disk = false);

}  // namespace ishape
