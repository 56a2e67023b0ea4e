// The state of one tile during a tiled run, shared by the phases of tiled_local_bc0
// (tiled_bc0.cpp: triangulations, candidates, closure; tiled_classify.cpp: classification).
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <optional>
#include <stdexcept>
#include <span>
#include <vector>

#include "candidate_runs.h"
#include "ishape/tiles/flight_budget.h"
#include "ishape/tiles/tile_delaunay.h"
#include "ishape/tiles/tiled_bc0.h"

namespace ishape::tiles_internal {

using Triple = std::array<VertexId, 3>;

struct Tile {
  std::vector<VertexId> owned;  // global ids, ascending; dropped after the triangulations
  std::size_t owned_count = 0;  // set then
  // td.dt, td.global and td.owned are empty while the tile is only in the store (not kept).
  TileDelaunay td;
  bool kept = true;             // td stays in memory between the phases
  std::size_t held = 0;         // td.global.size()
  std::size_t bc0_owned = 0;    // BC0 triangles it owns (closed so far)
  // Its closure graph (tile_store.h), in memory without a store; with one, in the tile's
  // closure file, read for each closure round (no triangulation is rebuilt for it), and dropped
  // after.
  TileClosure closure;
  std::size_t closure_nodes = 0;
  // The closure's state over `closure`: nodes in BC0, edges done, foreign triangles sent. Kept
  // across the rounds (a few bits per owned point).
  std::vector<bool> in_bc0, edge_done, sent;
  std::size_t edge_scans = 0;  // edges whose picks the closure took
  // Its BC0 triangles (global triples), as the closure finds them: the gathering lists them.
  std::vector<Triple> bc0_triples;
  std::vector<std::uint32_t> work;
  // The classification's pieces and BC0 facets per local cell, from its first pass to its third
  // (without a store; with one, in the tile's pieces file).
  std::vector<std::uint32_t> cell_piece;
  std::vector<std::uint8_t> cell_bc;
  std::vector<Triple> inbox, outbox;
};

// The tile (its index among the non-empty tiles) owning a point, from one pass over the input:
// 4 bytes a point, where computing it from the grid needed the coordinates (24).
struct OwnerOf {
  const TileGrid& grid;
  const std::vector<std::uint32_t>& owner;  // per point
  std::uint32_t operator()(VertexId v) const { return owner[v]; }
};

inline Triple global_triple(const TileDelaunay& td, TriangleId u) {
  const auto& v = td.dt.tri_v[u];
  return {td.global[v[0]], td.global[v[1]], td.global[v[2]]};
}
inline Triple global_triple(const Tile& t, TriangleId u) { return global_triple(t.td, u); }

// The threads a run may use: the arena's slots, capped by a tbb::global_control (--threads),
// which the arena's own concurrency does not show.
inline int run_threads() {
  return std::min(tbb::this_task_arena::max_concurrency(),
                  int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
}

// Runs f(i) for every tile index on the arena's threads, one tile a task, each isolated: a thread
// that waits inside a tile (for a nested parallel_for of the flattening or a rebuild, or for a
// FlightBudget claim) never takes up another tile meanwhile. Unisolated, it could: two tiles'
// memory on one thread, and, with the budget, every thread waiting on claims while the tile that
// would release one sits below a waiting one on the same thread's stack.
template <class F>
void for_each_tile(tbb::task_arena& arena, std::size_t n, F&& f) {
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) tbb::this_task_arena::isolate([&] { f(i); });
    });
  });
}

// What a tile in flight is budgeted for its held points (flight_budget.h). The passes after the
// triangulations (the closure, the classification) claim it too, for the rebuilt triangulation
// and the pass's arrays, so that two large tiles are not read back at once unbudgeted.
inline std::uint64_t held_bytes(std::size_t held) { return std::uint64_t(kTileBytesPerHeldPoint * double(held)); }

// The tile's record from the store, checked to hold its owned points (TileStoreError if not).
TileRecord read_record(const Tile& t, std::uint32_t grid_tile, const TileGrid& grid, const TilingOptions& options);
// Makes td present, reading it back from the store when it was dropped.
void load(Tile& t, std::uint32_t grid_tile, const TileGrid& grid, const TilingOptions& options,
          std::atomic<std::size_t>& reloads);
// Drops td again unless it is kept in memory.
void unload(Tile& t);

// The closure's part of a tile: its candidates are `spanning` (local triangle ids).
TileClosure closure_of(const TileDelaunay& td, std::span<const TriangleId> spanning, std::uint32_t grid_tile);
// Those candidates for the global Kruskal, with their keys (unsorted).
std::vector<Candidate> candidates_of(const TileDelaunay& td, std::span<const TriangleId> spanning);

// Step 5 of tiled_local_bc0 with options.classify: fills r.classes and the Delaunay counts.
void classify_tiles(std::vector<Tile>& tiles, const std::vector<std::uint32_t>& grid_id,
                    const OwnerOf& tile_of, std::size_t point_count, const TilingOptions& options, std::optional<FlightBudget>& budget,
                    std::atomic<std::size_t>& reloads, TiledBc0& r);

}  // namespace ishape::tiles_internal
