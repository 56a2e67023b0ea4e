// include/ishape/tiles/tiled_bc0.h
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ishape/core/point_stream.h"
#include "ishape/label/classify_bc0.h"
#include "ishape/tiles/point_index.h"
#include "ishape/tiles/tile_store.h"

namespace ishape {

struct TilingOptions {
  double tile_size = 0;       // side of the grid's cubes; 0 or more than the extent: one tile
  double initial_halo = -1;   // < 0: from the owned points' spacing (estimate_halo)
  bool keep_cells = true;     // deliver the owned cells (for the global stages)
  bool classify = false;      // classify BC0 tile by tile (TiledBc0::classes): no stitching needed
  // Called after each tile's triangulation or resumption (from worker threads, one call at a
  // time); points_triangulated counts the owned points of the tiles triangulated in this run,
  // not of those resumed from the store, so that a rate from it is the triangulations' own.
  std::function<void(std::size_t tiles_done, std::size_t tiles, std::size_t points_triangulated)> progress;
  // The tile store (tile_store.h), or none: then every tile stays in memory. With a store, each
  // tile's triangulation and closure table are written as soon as they are computed (its
  // candidates, sorted, to a scratch file in the store's directory), and the
  // triangulation stays in memory only while the kept ones total at most `keep_bytes`; the
  // closure rounds and the final gathering read the others back.
  const TileStore* store = nullptr;
  bool resume = false;  // reuse the store's intact files of this run; damaged ones are recomputed
  std::size_t keep_bytes = std::numeric_limits<std::size_t>::max();
  std::function<void(const std::string&)> notice;  // one line per recomputed damaged file
  // Called as each phase after the triangulations begins: "kruskal", "closure", "gathering",
  // "classification" (for progress lines).
  std::function<void(const char* phase)> phase_started;
  // Called after each tile of the classification's three passes over the tiles (step
  // "classification, pass 1 of 3" and so on; from worker threads, one call at a time), so that a
  // long run is not silent there: at 2·10^7 points they take minutes.
  std::function<void(const char* step, std::size_t tiles_done, std::size_t tiles)> step_progress;
  // > 0: the tiles processed at once are as many as fit in this many bytes by the estimate
  // kTileBytesPerOwnedPoint × the largest tile's owned points (at least one, at most the threads),
  // and while they run, their held points (kTileBytesPerHeldPoint each) share it: a tile whose
  // halo grows past what is left waits for the others (flight_budget.h). The closure and the
  // classification claim the same for each tile they read back.
  std::uint64_t flight_bytes = 0;
  // > 0: the pages of the points' index (point_index.h), gathered as the certification's
  // searches reach them, are dropped least recently used first past this many bytes; 0: kept.
  std::size_t index_cache_bytes = 0;
};

// What a tile in flight takes per owned point, estimated from its parts (docs/tiles.md): about
// 2.2 points held per owned point on surface samples at a few thousand points a tile, each with
// CGAL's triangulation (about 600 bytes a point) and the flat arrays built from it (about 1 300)
// alive together when the tile is flattened; rounded up.
inline constexpr double kTileBytesPerOwnedPoint = 6000;
// The same per point held (owned or halo): what the tiles in flight claim as their halos grow
// (flight_budget.h), so that a tile holding many times its owned points is counted as it is.
inline constexpr double kTileBytesPerHeldPoint = kTileBytesPerOwnedPoint / 2.2;

// A tile side for which no tile owns more than `max_points`: halving from the box's extent until
// it fits, then bisecting towards the next larger side; 0 when all points fit in one tile.
// Throws std::invalid_argument if that takes more than 2^24 tiles.
double default_tile_size(std::span<const Point3> points, std::size_t max_points);
double default_tile_size(const PointStream& points, std::size_t max_points);  // a pass per side tried

// The key of a tiled run: a hash of the point set, the tile size and the first halo, so a store's
// files are reused only by the same run.
std::uint64_t tiling_run_key(std::span<const Point3> points, const TilingOptions& options);
std::uint64_t tiling_run_key(const PointStream& points, const TilingOptions& options);

// The tile grid: cubes of side `tile_size` from the box's low corner.
struct TileGrid {
  Box3 box;
  double side = 0;
  std::array<int, 3> dims{1, 1, 1};
  std::size_t size() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
  std::uint32_t tile_of(const Point3& p) const;
  Box3 tile_box(std::uint32_t tile) const;
};
TileGrid make_tile_grid(const Box3& box, double tile_size);

// The local BC0 (ALGORITHMS.md §3.2) computed tile by tile, and exactly the one-tile result:
//  1. each non-empty tile builds its certified Delaunay triangulation (tile_delaunay.h);
//  2. each runs Kruskal over the triangles it owns: its candidates;
//  3. one global Kruskal over all candidates, merged from the tiles' sorted runs, gives S (a
//     triangle rejected in its tile has its vertices joined by smaller triangles there, so also
//     globally);
//  4. closure rounds: each tile closes the triangles it owns (for each edge, its two
//     smallest-key triangles, from the exact star it holds) and sends the ones owned by other
//     tiles to them; rounds repeat until no tile sends anything. Every BC0 triangle is closed
//     once, by its owner (an edge's star is scanned by each tile owning a BC0 triangle on it:
//     closure_edge_scans against bc0_edges for a one-tile run);
//  5. with options.classify, BC0's classification tile by tile (TiledBc0::classes).
// Tiles run in parallel on TBB's threads (limit them with tbb::global_control).
struct TiledBc0 {
  std::vector<std::array<VertexId, 3>> triangles;   // BC0, vertex ids ascending, sorted
  std::vector<std::array<VertexId, 4>> cells;       // every Delaunay cell once (keep_cells), by owner
  TileGrid grid;
  std::size_t tiles = 0;                            // non-empty tiles
  std::vector<std::uint32_t> grid_tiles;            // their grid indices, ascending
  std::size_t candidates = 0, spanning = 0;         // local Kruskal candidates, |S|
  int closure_rounds = 0;
  std::size_t messages = 0;                         // triangles sent between tiles
  // The closure's work: the edges whose stars it scanned, summed over the tiles, and BC0's
  // distinct edges, which a one-tile closure scans once each (an edge is scanned by every tile
  // owning a BC0 triangle on it).
  std::size_t closure_edge_scans = 0, bc0_edges = 0;
  std::vector<int> halo_rounds;                     // per non-empty tile
  std::size_t local_points = 0;                     // Σ over tiles of owned + halo points
  std::size_t resumed = 0, recomputed = 0;          // tiles read from the store, damaged files redone
  std::size_t reloads = 0;                          // triangulations read back from the store
  std::size_t largest_tile = 0;                     // owned points of the largest tile
  std::size_t most_held = 0;                        // points held by the tile that held the most
  int tiles_in_flight = 0;                          // the bound flight_bytes gave (0: none)
  std::size_t flight_waits = 0;                     // tiles that waited for the others' memory
  std::uint64_t flight_peak_bytes = 0;              // the most bytes the tiles in flight claimed
  // The points' index (a k-d tree per tile, point_index.h): pages gathered (again after a drop),
  // the points in them, the most bytes of pages in memory at once, the bytes of its trees.
  std::size_t index_pages_gathered = 0, index_points_gathered = 0, index_peak_bytes = 0, index_resident_bytes = 0;
  // With options.classify: what classify_bc0 gives on the global triangulation, computed tile by
  // tile (docs/tiles.md): triangle_deflated in the order of `triangles`, umbrellas and
  // outside_groups per vertex, and every count; `outside` and `edge_deflated` stay empty.
  Bc0Classification classes;
  std::size_t delaunay_cells = 0, delaunay_triangles = 0, delaunay_edges = 0;  // with classify
  // Wall-clock seconds of the phases: triangulations, kruskal, closure, gathering (the result and
  // the cells), classification (with classify).
  std::vector<std::pair<std::string, double>> phase_seconds;
};

TiledBc0 tiled_local_bc0(std::span<const Point3> points, const TilingOptions& options);
// The same from passes over the points (core/point_stream.h), which need not be in memory: then
// options.store is required, and each tile's points go to a file in its directory before the
// points' index is built from them (24 bytes a point on disk, removed once the index has read
// them). The run holds no coordinates but a tile's.
TiledBc0 tiled_local_bc0(const PointStream& points, const TilingOptions& options);

}  // namespace ishape
