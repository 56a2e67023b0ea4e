// Tiled local BC0: certified tiles, local Kruskal candidates, global Kruskal, closure rounds (and
// then, on request, the classification: tiled_classify.cpp).
#include "ishape/tiles/tiled_bc0.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "ishape/bc/spanning_triangles.h"
#include "ishape/core/canonical_hash.h"
#include "ishape/core/process_info.h"
#include "ishape/core/scratch_file.h"
#include "ishape/core/union_find.h"
#include "ishape/tiles/flight_budget.h"
#include "ishape/tiles/tile_delaunay.h"
#include "tile_state.h"

namespace ishape {

std::uint32_t TileGrid::tile_of(const Point3& p) const {
  const double c[3] = {p.x, p.y, p.z};
  std::size_t t = 0;
  for (int k = 0; k < 3; ++k) {
    const double x = (c[k] - box.lo[k]) / side;
    const int i = x <= 0 ? 0 : x >= dims[k] - 1 ? dims[k] - 1 : int(x);
    t = t * std::size_t(dims[k]) + std::size_t(i);
  }
  return std::uint32_t(t);
}

Box3 TileGrid::tile_box(std::uint32_t tile) const {
  const int idx[3] = {int(tile / (std::size_t(dims[1]) * dims[2])), int(tile / dims[2] % dims[1]), int(tile % dims[2])};
  Box3 b;
  for (int k = 0; k < 3; ++k) {
    // The first and last tiles reach the box's faces exactly, and the floors of the tile_of
    // division decide the inner faces; a point on or near an inner face may fall either side, so
    // each box is closed and widened by a hair: ownership comes from tile_of, the box only
    // places the halo.
    b.lo[k] = idx[k] == 0 ? box.lo[k] : box.lo[k] + idx[k] * side;
    b.hi[k] = idx[k] == dims[k] - 1 ? box.hi[k] : box.lo[k] + (idx[k] + 1) * side;
  }
  return b.grown(1e-9 * side);
}

TileGrid make_tile_grid(const Box3& box, double tile_size) {
  TileGrid g;
  g.box = box;
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, box.hi[k] - box.lo[k]);
  g.side = tile_size > 0 && tile_size < extent ? tile_size : std::max(extent, 1e-300);
  // Counted in doubles first: a tiny side would overflow the integer dimensions.
  double tiles = 1;
  std::array<double, 3> dims{};
  for (int k = 0; k < 3; ++k) tiles *= dims[k] = std::max(1.0, std::ceil((box.hi[k] - box.lo[k]) / g.side));
  if (!(tiles <= double(1u << 24))) {
    char what[160];
    std::snprintf(what, sizeof what, "a tile side of %.6g makes %.3g tiles of the points' box %.6g x %.6g x %.6g (at most 2^24)",
                  g.side, tiles, box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]);
    throw std::invalid_argument(what);
  }
  for (int k = 0; k < 3; ++k) g.dims[k] = int(dims[k]);
  return g;
}

double default_tile_size(std::span<const Point3> points, std::size_t max_points) {
  return default_tile_size(stream_of(points), max_points);
}

double default_tile_size(const PointStream& points, std::size_t max_points) {
  if (points.count <= max_points) return 0;
  const Box3 box = bounding_box(points);
  double side = 0;
  for (int k = 0; k < 3; ++k) side = std::max(side, box.hi[k] - box.lo[k]);
  auto fits = [&](double s) {
    const TileGrid grid = make_tile_grid(box, s);  // throws beyond 2^24 tiles
    std::vector<std::uint32_t> count(grid.size(), 0);
    std::uint32_t largest = 0;
    points.for_each_block([&](VertexId, std::span<const Point3> block) {
      for (const Point3& p : block) largest = std::max(largest, ++count[grid.tile_of(p)]);
    });
    return largest <= max_points;
  };
  do side /= 2;
  while (!fits(side));
  // Then the largest side in [side, 2·side) that fits, to 1/16 of side (a grid's largest tile
  // does not grow monotonically with its side, so this is a good side, not the best).
  double lo = side, hi = 2 * side;
  for (int step = 0; step < 4; ++step) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

namespace tiles_internal {
// Whether a stored record is the tile of these owned points.
bool holds_owned(const TileRecord& r, const std::vector<VertexId>& owned) {
  std::size_t k = 0;
  for (std::size_t q = 0; q < r.global.size(); ++q)
    if (r.owned[q] && (k >= owned.size() || owned[k++] != r.global[q])) return false;
  return k == owned.size();
}

TileRecord read_record(const Tile& t, std::uint32_t grid_tile, const TileGrid& grid, const TilingOptions& options) {
  TileRecord r = options.store->read_or_throw(grid_tile);
  // As many owned points as the tile has, each of them in the tile: its owned points.
  std::size_t owned = 0;
  bool ours = r.global.size() == t.held && r.owned.size() == r.global.size();
  for (std::size_t q = 0; ours && q < r.global.size(); ++q)
    if (r.owned[q]) ++owned, ours = grid.tile_of(r.points[q]) == grid_tile;
  if (!ours || owned != t.owned_count)
    throw TileStoreError(options.store->path(grid_tile) + ": holds another tile's points");
  return r;
}

void load(Tile& t, std::uint32_t grid_tile, const TileGrid& grid, const TilingOptions& options,
          std::atomic<std::size_t>& reloads) {
  if (t.kept || t.td.dt.num_cells() > 0) return;
  TileRecord r = read_record(t, grid_tile, grid, options);
  t.td.global = std::move(r.global);
  t.td.owned = std::move(r.owned);
  t.td.dt = flat_dt3_from_cells(std::move(r.points), std::move(r.cells));
  ++reloads;
}

// The vertex ids go with the triangulation: kept for every tile, they were 4–5 bytes per held
// point for the whole run (about 300 MB at 2·10^7 points).
void unload(Tile& t) {
  if (t.kept) return;
  t.td.dt = FlatDt3{};
  std::vector<VertexId>().swap(t.td.global);
  std::vector<std::uint8_t>().swap(t.td.owned);
}
}  // namespace tiles_internal

namespace {
using namespace tiles_internal;

// Roughly the bytes a tile's triangulation holds (its largest arrays).
std::size_t bytes_of(const FlatDt3& dt) {
  return dt.points.capacity() * sizeof(Point3) + dt.cell_v.capacity() * 48 + dt.tri_v.capacity() * 48 +
         dt.edge_v.capacity() * 12 + dt.edge_tris.capacity() * 4 + dt.vertex_cells.capacity() * 8;
}

}  // namespace

std::uint64_t tiling_run_key(std::span<const Point3> points, const TilingOptions& options) {
  return tiling_run_key(stream_of(points), options);
}

std::uint64_t tiling_run_key(const PointStream& points, const TilingOptions& options) {
  SimplexSetHash h;
  points.for_each_block([&](VertexId, std::span<const Point3> block) {
    for (const Point3& p : block) h.add(std::array<Point3, 1>{p});
  });
  std::uint64_t key = h.value() ^ (h.count() * 0x9e3779b97f4a7c15ull);
  for (double x : {options.tile_size, options.initial_halo})
    key = checksum64(&key, sizeof key) ^ std::bit_cast<std::uint64_t>(x);
  return checksum64(&key, sizeof key);
}

namespace {
// Takes a stored tile instead of computing it, if it holds exactly the tile's owned points.
bool resume_tile(Tile& t, TileRecord rec) {
  if (!holds_owned(rec, t.owned)) return false;
  t.td.global = std::move(rec.global);
  t.td.owned = std::move(rec.owned);
  t.td.rounds = rec.rounds;
  t.td.initial_halo = rec.initial_halo;
  t.td.dt = flat_dt3_from_cells(std::move(rec.points), std::move(rec.cells));
  return true;
}

// Bytes of a closure table in memory while a round walks it (for the flight budget).
std::uint64_t closure_bytes(const Tile& t) { return std::uint64_t(t.closure_nodes) * 40; }

// The global Kruskal's read buffers together (candidate_runs.h): 12 KiB a tile at 1 315 tiles.
constexpr std::size_t kKruskalBufferBytes = std::size_t(16) << 20;
}  // namespace

TiledBc0 tiled_local_bc0(std::span<const Point3> points, const TilingOptions& options) {
  return tiled_local_bc0(stream_of(points), options);
}

namespace {
// Each tile's points, in the order of its owned ids, written to a scratch file by one pass over
// the input (a tile's are contiguous: a block's points sorted by tile, a write per tile it
// meets), for the points' index to build its trees from without the whole input in memory.
class TilePointsFile {
 public:
  TilePointsFile(const std::string& dir, const PointStream& points, const std::vector<std::uint32_t>& owner,
                 const std::vector<Tile>& tiles)
      : file_(dir, "the tiles' points"), offset_(tiles.size() + 1, 0) {
    for (std::size_t i = 0; i < tiles.size(); ++i) offset_[i + 1] = offset_[i] + tiles[i].owned.size();
    std::vector<std::uint64_t> next(offset_.begin(), offset_.end() - 1);
    std::vector<std::pair<std::uint32_t, Point3>> by_tile;
    points.for_each_block([&](VertexId first, std::span<const Point3> block) {
      by_tile.resize(block.size());
      for (std::size_t k = 0; k < block.size(); ++k) by_tile[k] = {owner[first + k], block[k]};
      std::stable_sort(by_tile.begin(), by_tile.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      std::vector<Point3> run;
      for (std::size_t k = 0; k < by_tile.size();) {
        const std::uint32_t t = by_tile[k].first;
        run.clear();
        for (; k < by_tile.size() && by_tile[k].first == t; ++k) run.push_back(by_tile[k].second);
        file_.write(run.data(), run.size() * sizeof(Point3), next[t] * sizeof(Point3));
        next[t] += run.size();
      }
    });
  }
  void read(std::size_t tile, std::span<Point3> out) const {
    file_.read(out.data(), out.size_bytes(), offset_[tile] * sizeof(Point3));
  }

 private:
  ScratchFile file_;
  std::vector<std::uint64_t> offset_;  // per tile, in points
};
}  // namespace

TiledBc0 tiled_local_bc0(const PointStream& points, const TilingOptions& options) {
  TiledBc0 r;
  const std::size_t n = points.count;
  if (points.resident.empty() && !options.store)
    throw std::logic_error("tiled_local_bc0: points that are not in memory need a tile store");
  r.grid = make_tile_grid(bounding_box(points), options.tile_size);
  std::vector<std::uint32_t> slot(r.grid.size(), kNone);  // grid tile -> index among non-empty tiles
  std::vector<Tile> tiles;
  std::vector<std::uint32_t> grid_id, owner(n);
  points.for_each_block([&](VertexId first, std::span<const Point3> block) {
    for (std::size_t k = 0; k < block.size(); ++k) {
      const std::uint32_t g = r.grid.tile_of(block[k]);
      if (slot[g] == kNone) slot[g] = std::uint32_t(tiles.size()), tiles.emplace_back(), grid_id.push_back(g);
      tiles[slot[g]].owned.push_back(first + VertexId(k));  // ascending
      owner[first + k] = slot[g];
    }
  });
  std::vector<std::uint32_t>().swap(slot);
  r.tiles = tiles.size();
  // The points' index serves the triangulations only: a k-d tree per tile over its owned points,
  // whose copies of the points are gathered page by page as the searches reach them and dropped
  // past options.index_cache_bytes (one tree over all points held 41-46 bytes a point for the
  // whole phase, this about 16 and the pages). With a store, the pages are read from a file of
  // the points in the work directory, not gathered from the input, and so are the tiles' own
  // points. A resumed run builds it only when a tile has to be triangulated.
  std::vector<std::span<const VertexId>> groups;
  for (const Tile& t : tiles) groups.push_back(t.owned);
  std::optional<PointIndex> index;
  std::once_flag index_built;
  auto point_index = [&]() -> const PointIndex& {
    std::call_once(index_built, [&] {
      if (!options.store) {
        index.emplace(points.resident, groups, options.index_cache_bytes);
        return;
      }
      if (!points.resident.empty()) {
        const PointIndex::GroupReader read = [&](std::size_t g, std::span<Point3> out) {
          for (std::size_t k = 0; k < out.size(); ++k) out[k] = points.resident[groups[g][k]];
        };
        index.emplace(groups, read, options.index_cache_bytes, options.store->dir());
        return;
      }
      const TilePointsFile tile_points(options.store->dir(), points, owner, tiles);
      index.emplace(groups, [&](std::size_t g, std::span<Point3> out) { tile_points.read(g, out); },
                    options.index_cache_bytes, options.store->dir());
    });
    return *index;
  };
  if (!(options.store && options.resume)) point_index();
  const OwnerOf tile_of{r.grid, owner};
  for (const Tile& t : tiles) r.largest_tile = std::max(r.largest_tile, t.owned.size());
  // Tiles in flight: TBB's threads, or fewer when their estimated memory must fit flight_bytes.
  int in_flight = run_threads();
  if (options.flight_bytes > 0) {
    const double per_tile = kTileBytesPerOwnedPoint * double(std::max<std::size_t>(r.largest_tile, 1));
    in_flight = std::clamp(int(double(options.flight_bytes) / per_tile), 1, in_flight);
    r.tiles_in_flight = in_flight;
  }
  tbb::task_arena arena(in_flight);
  std::optional<FlightBudget> budget;
  if (options.flight_bytes > 0) budget.emplace(options.flight_bytes);
  r.grid_tiles = grid_id;
  std::sort(r.grid_tiles.begin(), r.grid_tiles.end());

  // Seconds per phase, for the report.
  auto phase_start = std::chrono::steady_clock::now();
  auto end_phase = [&](const char* name, const char* next) {
    // What the phase freed goes back to the system: glibc keeps freed heap memory for reuse, and
    // the next phase's arrays have other sizes (docs/tiles.md, "Memory of a tiled run").
    return_free_heap();
    const auto now = std::chrono::steady_clock::now();
    r.phase_seconds.push_back({name, std::chrono::duration<double>(now - phase_start).count()});
    phase_start = now;
    if (next && options.phase_started) options.phase_started(next);
  };

  // 1–2: certified triangulations, local Kruskal candidates and closure tables, tile-parallel.
  // The candidates go to sorted runs, in a scratch file with a store (candidate_runs.h).
  std::optional<CandidateRuns> runs(std::in_place, tiles.size(), options.store ? options.store->dir() : std::string());
  std::mutex progress_mutex;
  std::size_t tiles_done = 0, points_done = 0;
  std::atomic<std::size_t> kept_bytes = 0, resumed = 0, recomputed = 0, reloads = 0;
  for_each_tile(arena, tiles.size(), [&](std::size_t i) {
    Tile& t = tiles[i];
    std::optional<FlightBudget::Claim> claim;  // returned at the end of the iteration
    if (budget) claim.emplace(*budget);
    bool done = false;
    if (options.store && options.resume) {
      TileStore::ReadResult got = options.store->read(grid_id[i]);
      if (claim && got.status == TileStore::Status::ok) claim->grow_to(held_bytes(got.record.global.size()));
      if (got.status == TileStore::Status::ok && resume_tile(t, std::move(got.record))) {
        ++resumed, done = true;
      } else if (got.status != TileStore::Status::missing) {
        ++recomputed;
        if (options.notice) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          options.notice((got.status == TileStore::Status::ok ? options.store->path(grid_id[i]) + ": holds other points"
                                                              : got.problem) +
                         "; recomputing the tile");
        }
      }
    }
    if (!done) {
      std::function<void(std::size_t)> before_round;
      if (claim) before_round = [&](std::size_t held) { claim->grow_to(held_bytes(held)); };
      std::vector<Point3> owned_points(t.owned.size());
      point_index().group_points(i, owned_points);
      t.td = certified_tile_delaunay(n, point_index(), r.grid.tile_box(grid_id[i]), t.owned, owned_points,
                                     options.initial_halo, HaloRounds{}, before_round);
      if (options.store) {
        TileRecord rec;
        rec.tile = grid_id[i];
        rec.global = t.td.global;
        rec.owned = t.td.owned;
        rec.points = t.td.dt.points;
        rec.cells = t.td.dt.cell_v;
        rec.rounds = t.td.rounds;
        rec.initial_halo = t.td.initial_halo;
        options.store->write(rec);
      }
    }
    const FlatDt3& dt = t.td.dt;
    t.held = t.td.global.size();
    {  // the closure's part, from the triangulation (also of a resumed tile: it is cheap)
      std::vector<TriangleId> mine;
      for (TriangleId u = 0; u < dt.num_triangles(); ++u)
        if (t.td.owned[dt.tri_v[u][0]]) mine.push_back(u);
      const std::vector<TriangleId> spanning = spanning_triangles(dt, mine);
      TileClosure closure = closure_of(t.td, spanning, grid_id[i]);
      runs->add(i, candidates_of(t.td, spanning));
      t.closure_nodes = closure.nodes.size();
      if (options.store) options.store->write(closure);
      else t.closure = std::move(closure);
    }
    if (options.store) {  // keep the triangulation while the budget allows
      const std::size_t bytes = bytes_of(dt);
      std::size_t was = kept_bytes.load();
      t.kept = false;
      while (was + bytes <= options.keep_bytes && !(t.kept = kept_bytes.compare_exchange_weak(was, was + bytes))) {
      }
      unload(t);
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++tiles_done, tiles.size(), points_done += done ? 0 : t.owned.size());
    }
  });
  for (const Tile& t : tiles)
    r.halo_rounds.push_back(t.td.rounds), r.local_points += t.held, r.most_held = std::max(r.most_held, t.held);
  r.resumed = resumed, r.recomputed = recomputed;
  if (index) {
    const PointIndex::CacheStats stats = index->cache_stats();
    r.index_pages_gathered = stats.pages_gathered, r.index_points_gathered = stats.points_gathered;
    r.index_peak_bytes = stats.peak_bytes, r.index_resident_bytes = stats.resident_bytes;
  }
  index.reset();
  for (Tile& t : tiles) t.owned_count = t.owned.size(), std::vector<VertexId>().swap(t.owned);  // 4 bytes a point

  end_phase("triangulations", "kruskal");
  // 3: S by one Kruskal over the union of the candidates (same keys as every tile: λ², then the
  // vertex triple), merged from the tiles' sorted runs: in the order of one sort of the union,
  // without the union in memory (24 bytes a candidate, about 1.3 a point). The sets hold 4 bytes
  // a point, S 12 bytes a triangle (about 0.7 a point) until it is in the owners' inboxes.
  r.candidates = runs->size();
  {
    std::vector<Triple> spanning;
    spanning.reserve(std::min<std::size_t>(r.candidates, n));  // |S| < n; only what is used is touched
    std::vector<std::size_t> count(tiles.size(), 0);
    CompactSets sets(n);
    runs->merge(kKruskalBufferBytes, [&](const Candidate& c) {
      const Triple& g = c.second;
      const std::uint32_t a = sets.find(g[0]);
      if (a == sets.find(g[1]) && a == sets.find(g[2])) return;
      sets.unite(g[0], g[1]), sets.unite(g[0], g[2]);
      spanning.push_back(g);
      ++count[tile_of(g[0])];
    });
    sets = CompactSets{}, runs.reset();
    r.spanning = spanning.size();
    // To the owners' inboxes, each of its exact size (grown by doubling, they took up to twice).
    for (std::size_t i = 0; i < tiles.size(); ++i) tiles[i].inbox.reserve(count[i]);
    for (const Triple& g : spanning) tiles[tile_of(g[0])].inbox.push_back(g);
  }
  end_phase("kruskal", "closure");
  // 4: closure rounds, over each tile's closure table (its triangulation is not needed).
  for (;;) {
    bool any = false;
    for (const Tile& t : tiles) any |= !t.inbox.empty();
    if (!any) break;
    ++r.closure_rounds;
    for_each_tile(arena, tiles.size(), [&](std::size_t i) {
      Tile& t = tiles[i];
      if (t.inbox.empty()) return;
      std::optional<FlightBudget::Claim> claim;  // returned at the end of the iteration
      if (budget) claim.emplace(*budget, closure_bytes(t));
      if (options.store) {
        t.closure = options.store->read_closure_or_throw(grid_id[i]);
        if (t.closure.nodes.size() != t.closure_nodes)
          throw TileStoreError(options.store->closure_path(grid_id[i]) + ": holds another closure table");
      }
      const TileClosure& c = t.closure;
      if (t.in_bc0.empty())
        t.in_bc0.assign(c.nodes.size(), false), t.edge_done.assign(c.picks.size(), false), t.sent.assign(c.foreign.size(), false);
      auto reach = [&](std::uint32_t u) {
        if (t.in_bc0[u]) return;
        t.in_bc0[u] = true, t.work.push_back(u), ++t.bc0_owned, t.bc0_triples.push_back(c.nodes[u]);
      };
      for (const Triple& g : t.inbox) {
        const auto it = std::lower_bound(c.nodes.begin(), c.nodes.end(), g);
        if (it == c.nodes.end() || *it != g) throw std::logic_error("tiled BC0: a triangle is missing in the tile that owns it");
        reach(std::uint32_t(it - c.nodes.begin()));
      }
      t.inbox.clear();
      while (!t.work.empty()) {
        const std::uint32_t u = t.work.back();
        t.work.pop_back();
        for (std::uint32_t e : c.node_edges[u]) {
          if (t.edge_done[e]) continue;
          t.edge_done[e] = true, ++t.edge_scans;
          for (std::uint32_t w : c.picks[e]) {
            if (w == kNone) continue;
            if (!(w & TileClosure::kForeign)) reach(w);
            else if (const std::uint32_t f = w & ~TileClosure::kForeign; !t.sent[f]) t.sent[f] = true, t.outbox.push_back(c.foreign[f]);
          }
        }
      }
      t.bc0_triples.shrink_to_fit();  // all tiles' lists are BC0 itself: not twice that
      if (options.store) t.closure = TileClosure{};
    });
    for (Tile& t : tiles) {  // deliver in tile order
      r.messages += t.outbox.size();
      for (const Triple& g : t.outbox) tiles[tile_of(g[0])].inbox.push_back(g);
      t.outbox.clear();
    }
  }

  // The closure's lists keep their largest capacity when cleared: S alone passed through the
  // inboxes (12 bytes a triangle, about 180 MB at 2·10^7 points). Dropped before the result is
  // reserved (the gathering's peak at 2·10^7 held them, the tiles' lists and the result at once).
  for (Tile& t : tiles) {
    r.closure_edge_scans += t.edge_scans;
    t.closure = TileClosure{};
    std::vector<std::uint32_t>().swap(t.work);
    std::vector<Triple>().swap(t.inbox);
    std::vector<Triple>().swap(t.outbox);
    std::vector<bool>().swap(t.in_bc0), std::vector<bool>().swap(t.edge_done), std::vector<bool>().swap(t.sent);
  }
  end_phase("closure", "gathering");
  // The result, and every cell once (from the tile owning its smallest vertex). Reserved exactly:
  // growing, BC0 (12 bytes a triangle, about 2.3 triangles a point) would be copied on the way.
  std::size_t bc0_size = 0;
  for (const Tile& t : tiles) bc0_size += t.bc0_owned;
  r.triangles.reserve(bc0_size);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    Tile& t = tiles[i];
    r.triangles.insert(r.triangles.end(), t.bc0_triples.begin(), t.bc0_triples.end());
    std::vector<Triple>().swap(t.bc0_triples);
    if (options.keep_cells) {
      load(t, grid_id[i], r.grid, options, reloads);
      const FlatDt3& dt = t.td.dt;
      const VertexId inf = dt.infinite_vertex(), global_inf = VertexId(n);
      for (CellId c = 0; c < dt.num_cells(); ++c) {
        const auto& v = dt.cell_v[c];
        const VertexId smallest = std::min({v[0], v[1], v[2], v[3]});
        if (!t.td.owned[smallest]) continue;
        std::array<VertexId, 4> g;
        for (int k = 0; k < 4; ++k) g[k] = v[k] == inf ? global_inf : t.td.global[v[k]];
        r.cells.push_back(g);
      }
    }
    if (!options.classify) {
      t = Tile{};
      continue;
    }
    unload(t);
  }
  if (r.triangles.size() != bc0_size) throw std::logic_error("tiled BC0: the tiles own other triangles than they closed");
  std::sort(r.triangles.begin(), r.triangles.end());
  if (!options.classify) {  // (the classification counts them tile by tile, in less memory)
    std::vector<std::array<VertexId, 2>> edges;
    edges.reserve(3 * r.triangles.size());
    for (const Triple& g : r.triangles) edges.push_back({g[0], g[1]}), edges.push_back({g[0], g[2]}), edges.push_back({g[1], g[2]});
    std::sort(edges.begin(), edges.end());
    r.bc0_edges = std::size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
  }
  end_phase("gathering", options.classify ? "classification" : nullptr);
  // 5: the classification, tile by tile.
  if (options.classify) {
    classify_tiles(tiles, grid_id, tile_of, n, options, budget, reloads, r);
    end_phase("classification", nullptr);
  }
  r.reloads = reloads;
  if (budget) r.flight_waits = budget->waits(), r.flight_peak_bytes = budget->peak_claimed();
  return r;
}

}  // namespace ishape
