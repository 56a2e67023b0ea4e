// Step 5 of the tiled run: BC0's classification (label/classify_bc0.h) without the stitched
// triangulation. Every global cell is owned by one tile (the one of its smallest vertex), and a
// tile holds the exact star of each of its owned points, so:
//  1. each tile joins its owned cells into pieces across non-BC facets and lists the non-BC
//     facets its owned cells share with cells owned elsewhere (each such facet is listed by
//     exactly two tiles); one union-find over all pieces, joined across the listed facets, gives
//     C_ext (the pieces connected to an infinite cell);
//  2. the other cells in a tile's owned points' stars take their status from a piece of the tile
//     joined to them through such cells (TileView::region), and the rest are asked of their
//     owners, one question per region;
//  3. each tile classifies its triangulation with those outside cells (classify_bc0 with
//     given_outside) and keeps what it owns: triangles and edges by their smallest vertex,
//     vertices; the components (OC through vertices, CC through edges) are joined globally.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <filesystem>
#include <mutex>

#include "ishape/core/parallel.h"
#include "ishape/core/process_info.h"
#include "ishape/core/small_counts.h"
#include "ishape/core/union_find.h"
#include "packed_triangles.h"
#include "tile_state.h"

namespace ishape::tiles_internal {

namespace {
using Quad = std::array<VertexId, 4>;

struct Request {  // is this cell outside? (asked of its owner)
  Quad cell;      // global ids, sorted (the infinite vertex, point_count, last)
  std::uint32_t from_tile;
  CellId from_cell;  // local in the asking tile
};

// What one tile's pass over its triangulation sees: its BC triangles (local ids), its owned
// cells in pieces, and its needed cells in regions: joined across non-BC facets between needed
// cells (global cells, and so are those adjacencies), so every cell of a region has the same
// status. A needed cell it does not own takes its status from a piece its region holds, and only
// the regions without one are asked of their owners, one question each (asked per cell, the
// questions were about 2.4 per point at 5·10^5 points, 24 bytes each, and grow as tiles shrink).
struct TileView {
  std::vector<std::uint8_t> bc_facets;  // per local cell: bit i when its facet i is in BC0 (exact on needed cells)
  std::vector<std::uint32_t> piece;    // per local cell: its piece if owned, else kNone
  std::uint32_t pieces = 0;
  std::vector<std::uint32_t> region;   // per needed cell: its region's smallest cell; else kNone
  std::vector<std::uint32_t> region_piece;  // per region (at its smallest cell): a piece in it, or kNone
};

// A tile's cells with their neighbours: all that the first pass reads of its triangulation. A
// tile that is not kept is read back without its triangles, edges and stars (building those was
// two thirds of a read-back's time).
struct TileCells {
  const std::vector<Quad>* cell_v = nullptr;
  const std::vector<std::array<CellId, 4>>* cell_n = nullptr;
  VertexId infinite = 0;  // the local infinite vertex
  CellId size() const { return CellId(cell_v->size()); }
  bool is_infinite(CellId c) const {
    const Quad& v = (*cell_v)[c];
    return v[0] == infinite || v[1] == infinite || v[2] == infinite || v[3] == infinite;
  }
  std::vector<Quad> read_v;  // a read-back's arrays (the pointers may point here: no copies)
  std::vector<std::array<CellId, 4>> read_n;
  TileCells(const std::vector<Quad>* v, const std::vector<std::array<CellId, 4>>* n, VertexId inf)
      : cell_v(v), cell_n(n), infinite(inf) {}
  TileCells(const TileCells&) = delete;
  TileCells& operator=(const TileCells&) = delete;
};
TileCells cells_of(const FlatDt3& dt) { return TileCells(&dt.cell_v, &dt.cell_n, dt.infinite_vertex()); }

bool owned_cell(const Tile& t, const Quad& v) { return t.td.owned[std::min({v[0], v[1], v[2], v[3]})]; }
bool needed_cell(const Tile& t, const Quad& v, VertexId inf) {
  for (VertexId x : v)
    if (x != inf && t.td.owned[x]) return true;
  return false;
}

Quad global_quad(const Tile& t, const Quad& v, VertexId inf, VertexId global_inf) {
  Quad g;
  for (int k = 0; k < 4; ++k) g[k] = v[k] == inf ? global_inf : t.td.global[v[k]];
  std::sort(g.begin(), g.end());
  return g;
}

std::vector<std::uint8_t> needed_cells(const Tile& t, const TileCells& cells) {
  std::vector<std::uint8_t> needed(cells.size());
  for (CellId c = 0; c < cells.size(); ++c) needed[c] = needed_cell(t, (*cells.cell_v)[c], cells.infinite);
  return needed;
}

// The regions of w's needed cells, across the facets w.bc_facets does not mark, and a piece in
// each (from w.piece).
void find_regions(const TileCells& cells, const std::vector<std::uint8_t>& needed, TileView& w) {
  const std::vector<std::array<CellId, 4>>& cell_n = *cells.cell_n;
  const CellId nc = cells.size();
  CompactSets sets(nc);
  for (CellId c = 0; c < nc; ++c) {
    if (!needed[c]) continue;
    for (int i = 0; i < 4; ++i) {
      const CellId d = cell_n[c][i];
      if (d > c && needed[d] && !(w.bc_facets[c] >> i & 1)) sets.unite(c, d);
    }
  }
  w.region.assign(nc, kNone);
  w.region_piece.assign(nc, kNone);
  for (CellId c = 0; c < nc; ++c) {
    if (!needed[c]) continue;
    const CellId r = w.region[c] = sets.find(c);
    if (w.piece[c] != kNone && w.region_piece[r] == kNone) w.region_piece[r] = w.piece[c];
  }
}

// Pass 1's view. Its BC0 facets and pieces are kept for pass 3 (5 bytes a cell, in memory or
// in the tile's pieces file), which finds only the regions again: looking the facets up in BC0
// again took 2.3 s of pass 3 on a tile of 1.8·10^6 points (session 27).
TileView view_of(const Tile& t, const TileCells& cells, const PackedTriangles& bc0) {
  const std::vector<Quad>& cell_v = *cells.cell_v;
  const std::vector<std::array<CellId, 4>>& cell_n = *cells.cell_n;
  const CellId nc = cells.size();
  const VertexId inf = cells.infinite;
  TileView w;
  const std::vector<std::uint8_t> needed = needed_cells(t, cells);
  // Each facet of a needed cell looked up once, in parallel (a tile much larger than the others
  // runs alone at the end of a pass): a cell looks up the facets it shares with no needed cell
  // of smaller id, then takes the other facets' bits from those neighbours, which looked them up.
  std::vector<std::uint8_t> looked(nc, 0);
  parallel_for_range(nc, [&](std::size_t ci) {
    const CellId c = CellId(ci);
    if (!needed[c]) return;
    std::uint8_t bits = 0;
    for (int i = 0; i < 4; ++i) {
      const CellId d = cell_n[c][i];
      if (d < c && needed[d]) continue;
      Triple g;
      int m = 0;
      for (int k = 0; k < 4; ++k)
        if (k != i) g[m++] = cell_v[c][k];
      if (g[0] == inf || g[1] == inf || g[2] == inf) continue;  // BC0 has finite triangles only
      for (VertexId& x : g) x = t.td.global[x];
      std::sort(g.begin(), g.end());
      if (bc0.find(g) != kNone) bits |= std::uint8_t(1u << i);
    }
    looked[c] = bits;
  });
  w.bc_facets.assign(nc, 0);
  parallel_for_range(nc, [&](std::size_t ci) {
    const CellId c = CellId(ci);
    if (!needed[c]) return;
    std::uint8_t bits = looked[c];
    for (int i = 0; i < 4; ++i) {
      const CellId d = cell_n[c][i];
      if (!(d < c && needed[d])) continue;
      int j = 0;
      while (cell_n[d][j] != c) ++j;
      if (looked[d] >> j & 1) bits |= std::uint8_t(1u << i);
    }
    w.bc_facets[c] = bits;
  });
  std::vector<std::uint8_t>().swap(looked);
  auto bc_facet = [&](CellId c, int i) { return bool(w.bc_facets[c] >> i & 1); };
  CompactSets sets(nc);
  for (CellId c = 0; c < nc; ++c) {
    if (!owned_cell(t, cell_v[c])) continue;
    for (int i = 0; i < 4; ++i) {
      const CellId d = cell_n[c][i];
      if (d > c && owned_cell(t, cell_v[d]) && !bc_facet(c, i)) sets.unite(c, d);
    }
  }
  w.piece.assign(nc, kNone);
  for (CellId c = 0; c < nc; ++c)  // the smallest member is the root: met first
    if (owned_cell(t, cell_v[c])) w.piece[c] = sets.find(c) == c ? w.pieces++ : w.piece[sets.find(c)];
  find_regions(cells, needed, w);
  return w;
}

// Pass 3's view, from what pass 1 found.
TileView view_of(const Tile& t, const TileCells& cells, std::vector<std::uint32_t> piece,
                 std::vector<std::uint8_t> bc_facets) {
  if (piece.size() != cells.size() || bc_facets.size() != cells.size())
    throw std::logic_error("tiled classification: a tile's pieces are not those of its cells");
  TileView w;
  w.piece = std::move(piece);
  w.bc_facets = std::move(bc_facets);
  find_regions(cells, needed_cells(t, cells), w);
  return w;
}

// Every tile's (key, local id) pairs as one list sorted by key, the ids made global by the tiles'
// bases (base[i]: the first global id of tile i); the tiles' lists are freed on the way.
template <class Key>
std::vector<std::pair<Key, std::uint32_t>> in_key_order(std::vector<std::vector<std::pair<Key, std::uint32_t>>>& lists,
                                                        const std::vector<std::uint32_t>& base) {
  std::vector<std::pair<Key, std::uint32_t>> all;
  std::size_t total = 0;
  for (const auto& list : lists) total += list.size();
  all.reserve(total);
  for (std::size_t i = 0; i < lists.size(); ++i) {
    for (const auto& [key, id] : lists[i]) all.push_back({key, base[i] + id});
    std::vector<std::pair<Key, std::uint32_t>>().swap(lists[i]);
  }
  std::sort(all.begin(), all.end());
  return all;
}

// The index of the cell with these global vertices (sorted; a cell the tile owns, so present) in
// a tile's cells: they are in canonical order (FlatDt3, sorted by their sorted vertex tuples), so
// this is a binary search, and a tile's triangulation need not be rebuilt to answer.
CellId find_cell(const std::vector<Quad>& cells, const std::vector<VertexId>& global, const Quad& g, VertexId global_inf) {
  auto missing = [] { return std::logic_error("tiled classification: a cell is missing in the tile that owns it"); };
  Quad want;  // local ids, sorted as g is (the infinite vertex, global.size() in the tile, last)
  for (int k = 0; k < 4; ++k) {
    const auto it = std::lower_bound(global.begin(), global.end(), g[k]);
    if (g[k] != global_inf && (it == global.end() || *it != g[k])) throw missing();
    want[k] = VertexId(it - global.begin());
  }
  auto sorted = [](const Quad& v) { return v[2] > v[3] ? Quad{v[0], v[1], v[3], v[2]} : v; };
  const auto c = std::lower_bound(cells.begin(), cells.end(), want, [&](const Quad& a, const Quad& b) { return sorted(a) < b; });
  if (c == cells.end() || sorted(*c) != want) throw missing();
  return CellId(c - cells.begin());
}
}  // namespace

void classify_tiles(std::vector<Tile>& tiles, const std::vector<std::uint32_t>& grid_id,
                    const OwnerOf& tile_of, std::size_t point_count,
                    const TilingOptions& options, std::optional<FlightBudget>& budget,
                    std::atomic<std::size_t>& reloads, TiledBc0& r) {
  const std::size_t nt = tiles.size();
  const VertexId global_inf = VertexId(point_count);
  // BC0 packed while the tiles run (packed_triangles.h), unpacked into the result at the end.
  PackedTriangles bc0(std::move(r.triangles), point_count);
  r.triangles = {};
  int in_flight = run_threads();
  if (r.tiles_in_flight > 0) in_flight = r.tiles_in_flight;
  tbb::task_arena arena(in_flight);
  // for_each_tile, telling options.step_progress as each tile ends.
  auto each_tile = [&](const char* step, auto&& body) {
    std::mutex progress_mutex;
    std::size_t done = 0;
    for_each_tile(arena, nt, [&](std::size_t i) {
      body(i);
      // The tile's rebuilt triangulation and lists were freed: back to the system, or the
      // threads' heaps keep them (on e2m about 250 MB at the end of each pass, all free).
      return_free_heap();
      if (!options.step_progress) return;
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.step_progress(step, ++done, nt);
    });
  };

  // 1: pieces, the facets shared with other tiles' cells, and the questions for their owners.
  // Each tile's pieces and BC0 facets per cell are kept for steps 2 and 3 (in its pieces file
  // with a store), so that answering needs only its cells, not its triangulation rebuilt, and
  // step 3 does not look the facets up again.
  std::vector<std::uint32_t> pieces(nt);
  std::vector<std::vector<std::pair<Triple, std::uint32_t>>> shared(nt);  // (facet, local piece)
  std::vector<std::vector<std::uint32_t>> infinite(nt);                   // local pieces
  std::vector<std::vector<Request>> asked(nt);                            // by the asking tile
  each_tile("classification, pass 1 of 3", [&](std::size_t i) {
    Tile& t = tiles[i];
    std::optional<FlightBudget::Claim> claim;  // returned at the end of the iteration
    if (budget) claim.emplace(*budget, held_bytes(t.held));
    TileCells cells = cells_of(t.td.dt);
    if (t.td.dt.num_cells() == 0) {  // its cells and ids from the store, the neighbours from the cells
      TileRecord rec = read_record(t, grid_id[i], tile_of.grid, options);
      t.td.global = std::move(rec.global);
      t.td.owned = std::move(rec.owned);
      cells.read_v = std::move(rec.cells);
      cells.read_n = cell_neighbours(cells.read_v, VertexId(t.td.global.size()));
      cells.cell_v = &cells.read_v, cells.cell_n = &cells.read_n;
      cells.infinite = VertexId(t.td.global.size());
      ++reloads;
    }
    const VertexId inf = cells.infinite;
    TileView w = view_of(t, cells, bc0);
    pieces[i] = w.pieces;
    for (CellId c = 0; c < cells.size(); ++c) {
      const Quad& v = (*cells.cell_v)[c];
      if (w.piece[c] == kNone) {
        if (w.region[c] == c && w.region_piece[c] == kNone)
          asked[i].push_back({global_quad(t, v, inf, global_inf), std::uint32_t(i), c});
        continue;
      }
      if (cells.is_infinite(c)) infinite[i].push_back(w.piece[c]);
      for (int k = 0; k < 4; ++k) {
        // A BC facet joins nothing, and both tiles see it as one (it is a facet of a cell each owns).
        if (w.piece[(*cells.cell_n)[c][k]] != kNone || (w.bc_facets[c] >> k & 1)) continue;
        Triple f;
        int m = 0;
        for (int q = 0; q < 4; ++q)
          if (q != k) f[m++] = v[q] == inf ? global_inf : t.td.global[v[q]];
        std::sort(f.begin(), f.end());
        shared[i].push_back({f, w.piece[c]});
      }
    }
    if (options.store) options.store->write_pieces(grid_id[i], w.piece, w.bc_facets);
    else t.cell_piece = std::move(w.piece), t.cell_bc = std::move(w.bc_facets);
    unload(t);
  });
  std::vector<std::uint32_t> base(nt + 1, 0);
  for (std::size_t i = 0; i < nt; ++i) base[i + 1] = base[i] + pieces[i];
  UnionFind outside_sets(base[nt]);
  {
    const auto all = in_key_order(shared, base);
    for (std::size_t k = 0; k < all.size(); k += 2) {
      if (k + 1 >= all.size() || all[k + 1].first != all[k].first || (k + 2 < all.size() && all[k + 2].first == all[k].first))
        throw std::logic_error("tiled classification: a facet between tiles is not listed by exactly two");
      outside_sets.unite(all[k].second, all[k + 1].second);
    }
  }
  std::vector<std::uint8_t> outside_root(base[nt], 0);
  for (std::size_t i = 0; i < nt; ++i)
    for (std::uint32_t p : infinite[i]) outside_root[outside_sets.find(base[i] + p)] = 1;
  auto piece_outside = [&](std::size_t tile, std::uint32_t p) { return outside_root[outside_sets.find(base[tile] + p)]; };

  // 2: each owner answers the questions about its cells.
  std::vector<std::vector<Request>> to_owner(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    for (const Request& q : asked[i]) to_owner[tile_of(q.cell[0])].push_back(q);
    std::vector<Request>().swap(asked[i]);
  }
  std::vector<std::vector<std::pair<CellId, std::uint8_t>>> answers(nt);  // per owner, in its questions' order
  each_tile("classification, pass 2 of 3", [&](std::size_t i) {
    Tile& t = tiles[i];
    if (to_owner[i].empty()) return;
    std::optional<FlightBudget::Claim> claim;  // returned at the end of the iteration
    // Its cells, ids and pieces: about 6.5 cells a held point, 20 bytes each.
    if (budget) claim.emplace(*budget, std::uint64_t(t.held) * 140);
    TileRecord rec;
    const std::vector<Quad>* cells = &t.td.dt.cell_v;
    const std::vector<VertexId>* global = &t.td.global;
    if (t.td.dt.num_cells() == 0) {  // not kept: its cells from the store, as they are
      rec = options.store->read_or_throw(grid_id[i]);
      if (rec.global.size() != t.held) throw TileStoreError(options.store->path(grid_id[i]) + ": holds another tile's points");
      cells = &rec.cells, global = &rec.global;
    }
    std::vector<std::uint32_t> read_piece;
    if (options.store) read_piece = options.store->read_pieces_or_throw(grid_id[i], cells->size()).pieces;
    const std::vector<std::uint32_t>& piece = options.store ? read_piece : t.cell_piece;
    for (const Request& q : to_owner[i]) {
      const std::uint32_t p = piece[find_cell(*cells, *global, q.cell, global_inf)];
      if (p == kNone) throw std::logic_error("tiled classification: a question reached a tile that does not own its cell");
      answers[i].push_back({q.from_cell, piece_outside(i, p)});
    }
  });
  std::vector<std::vector<std::pair<CellId, std::uint8_t>>> told(nt);  // per asking tile
  for (std::size_t i = 0; i < nt; ++i) {
    for (std::size_t k = 0; k < to_owner[i].size(); ++k) told[to_owner[i][k].from_tile].push_back(answers[i][k]);
    std::vector<Request>().swap(to_owner[i]);
    std::vector<std::pair<CellId, std::uint8_t>>().swap(answers[i]);
  }

  // 3: each tile classifies its part; what it owns goes into the result.
  Bc0Classification& cl = r.classes;
  cl.triangle_deflated.assign(bc0.size(), 0);
  SmallCounts umbrellas(point_count), outside_groups(point_count);
  struct Owned {
    std::size_t outside_cells = 0, deflated_edges = 0, cells = 0, triangles = 0, edges = 0, bc0_edges = 0;
  };
  std::vector<Owned> owned(nt);
  // The components, without a set per BC0 triangle (4 bytes each, 170 MB at 2·10^7 points):
  //  * CC, the non-deflated BC0 triangles through shared edges: each tile joins those around the
  //    edges it owns into local components; a triangle in components of two tiles (one of them its
  //    owner) joins those, listed by its index (closed_links);
  //  * OC, deflated triangles, edges and vertices through shared vertices: joined over the global
  //    vertices as each tile finds its pairs, under one lock (a union's result does not depend on
  //    the order of the unions; `involved` marks the vertices of deflated triangles and edges,
  //    deflated vertices are added at the end).
  std::vector<std::uint32_t> closed_pieces(nt, 0);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> closed_links(nt);  // (BC0 index, local component)
  CompactSets deflated(point_count);
  std::vector<bool> involved(point_count, false);
  std::mutex components_mutex;
  each_tile("classification, pass 3 of 3", [&](std::size_t i) {
    Tile& t = tiles[i];
    std::optional<FlightBudget::Claim> claim;  // returned at the end of the iteration
    if (budget) claim.emplace(*budget, held_bytes(t.held));
    load(t, grid_id[i], tile_of.grid, options, reloads);
    const FlatDt3& dt = t.td.dt;
    TileStore::CellPieces found;
    if (options.store) {
      found = options.store->read_pieces_or_throw(grid_id[i], dt.num_cells());
      std::error_code ec;
      std::filesystem::remove(options.store->pieces_path(grid_id[i]), ec);
    } else found.pieces.swap(t.cell_piece), found.bc_facets.swap(t.cell_bc);
    const TileView w = view_of(t, cells_of(dt), std::move(found.pieces), std::move(found.bc_facets));
    std::vector<std::uint8_t> outside(dt.num_cells(), 0);
    for (CellId c = 0; c < dt.num_cells(); ++c)
      if (w.piece[c] != kNone) outside[c] = piece_outside(i, w.piece[c]);
    for (const auto& [c, o] : told[i]) outside[c] = o;  // the regions without a piece, at their root
    for (CellId c = 0; c < dt.num_cells(); ++c) {
      if (w.piece[c] != kNone || w.region[c] == kNone) continue;
      const CellId r = w.region[c];
      outside[c] = w.region_piece[r] != kNone ? piece_outside(i, w.region_piece[r]) : outside[r];
    }
    std::vector<std::uint8_t> in_bc(dt.num_triangles(), 0);
    for (CellId c = 0; c < dt.num_cells(); ++c)
      for (int k = 0; k < 4; ++k)
        if (w.bc_facets[c] >> k & 1) in_bc[dt.cell_t[c][k]] = 1;
    std::vector<TriangleId> bc;
    for (TriangleId u = 0; u < dt.num_triangles(); ++u)
      if (in_bc[u]) bc.push_back(u);
    const Bc0Classification local = classify_bc0(dt, bc, outside);
    Owned& o = owned[i];
    auto owned_triangle = [&](std::size_t k) { return bool(t.td.owned[dt.tri_v[bc[k]][0]]); };
    std::vector<std::array<VertexId, 2>> deflated_pairs;  // global ends of owned deflated entities
    std::vector<std::uint32_t> index_of(dt.num_triangles(), kNone);  // local BC position
    for (std::size_t k = 0; k < bc.size(); ++k) {
      index_of[bc[k]] = std::uint32_t(k);
      if (!owned_triangle(k)) continue;
      const Triple g = global_triple(t, bc[k]);
      cl.triangle_deflated[bc0.find(g)] = local.triangle_deflated[k];
      if (local.triangle_deflated[k]) deflated_pairs.push_back({g[0], g[1]}), deflated_pairs.push_back({g[0], g[2]});
    }
    for (VertexId v = 0; v < dt.num_vertices(); ++v)
      if (t.td.owned[v]) {
        umbrellas.set(t.td.global[v], local.umbrellas[v]);
        outside_groups.set(t.td.global[v], local.outside_groups[v]);
      }
    for (CellId c = 0; c < dt.num_cells(); ++c)
      if (w.piece[c] != kNone) ++o.cells, o.outside_cells += outside[c];
    for (TriangleId u = 0; u < dt.num_triangles(); ++u) o.triangles += t.td.owned[dt.tri_v[u][0]];
    CompactSets closed(bc.size());  // over local BC positions
    std::vector<std::uint8_t> in_component(bc.size(), 0);
    for (std::size_t k = 0; k < bc.size(); ++k) in_component[k] = owned_triangle(k) && !local.triangle_deflated[k];
    for (EdgeId e = 0; e < dt.num_edges(); ++e) {
      const auto& ev = dt.edge_v[e];
      if (!t.td.owned[ev[0]]) continue;
      ++o.edges;
      if (local.edge_deflated[e]) ++o.deflated_edges, deflated_pairs.push_back({t.td.global[ev[0]], t.td.global[ev[1]]});
      std::uint32_t first = kNone;
      bool in_bc0 = false;
      for (TriangleId u : dt.triangles_around(e)) {
        const std::uint32_t k = index_of[u];
        in_bc0 |= k != kNone;
        if (k == kNone || local.triangle_deflated[k]) continue;
        in_component[k] = 1;
        if (first == kNone) first = k;
        else closed.unite(first, k);
      }
      o.bc0_edges += in_bc0;
    }
    // The local components, numbered by their smallest member; a triangle another tile can also
    // hold in a component is listed: one it does not own, or one it owns with a vertex it does not
    // (another tile holds a triangle only around an edge it owns, so through such a vertex).
    std::vector<std::uint32_t> component(bc.size(), kNone);
    for (std::size_t k = 0; k < bc.size(); ++k) {
      if (!in_component[k]) continue;
      const std::uint32_t root = closed.find(std::uint32_t(k));
      if (component[root] == kNone) component[root] = closed_pieces[i]++;
      const auto& v = dt.tri_v[bc[k]];
      if (!owned_triangle(k) || !t.td.owned[v[1]] || !t.td.owned[v[2]])
        closed_links[i].push_back({bc0.find(global_triple(t, bc[k])), component[root]});
    }
    unload(t);
    const std::lock_guard<std::mutex> lock(components_mutex);
    for (const auto& p : deflated_pairs) deflated.unite(p[0], p[1]), involved[p[0]] = involved[p[1]] = true;
  });
  return_free_heap();  // the tiles' heap, before the whole-input arrays below
  cl.umbrellas = umbrellas.widen();

  // Counts and components.
  for (const Owned& o : owned) {
    cl.outside_cells += o.outside_cells;
    cl.deflated_edges += o.deflated_edges;
    r.delaunay_cells += o.cells, r.delaunay_triangles += o.triangles, r.delaunay_edges += o.edges;
    r.bc0_edges += o.bc0_edges;
  }
  for (auto d : cl.triangle_deflated) cl.deflated_triangles += d;
  for (VertexId v = 0; v < point_count; ++v) {  // OC
    const bool deflated_vertex = outside_groups.above_one(v);
    cl.deflated_vertices += deflated_vertex;
    cl.deflated_components += (involved[v] || deflated_vertex) && deflated.find(v) == v;
  }
  deflated = CompactSets{}, std::vector<bool>().swap(involved);
  cl.outside_groups = outside_groups.widen();
  {  // CC
    std::vector<std::uint32_t> closed_base(nt + 1, 0);
    for (std::size_t i = 0; i < nt; ++i) closed_base[i + 1] = closed_base[i] + closed_pieces[i];
    const auto links = in_key_order(closed_links, closed_base);
    CompactSets closed(closed_base[nt]);
    for (std::size_t k = 1; k < links.size(); ++k)
      if (links[k].first == links[k - 1].first) closed.unite(links[k].second, links[k - 1].second);
    for (std::uint32_t c = 0; c < closed_base[nt]; ++c) cl.closed_components += closed.find(c) == c;
  }
  r.triangles = bc0.unpack();
}

}  // namespace ishape::tiles_internal
