// include/ishape/tiles/tile_store.h
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ishape/core/errors.h"
#include "ishape/core/types.h"

namespace ishape {

// What one tile computes, as the store keeps it: its certified triangulation (local vertex ids,
// the local infinite vertex = global.size()).
struct TileRecord {
  std::uint32_t tile = 0;                                         // index in the tile grid
  std::vector<VertexId> global;                                   // local -> global id, ascending
  std::vector<std::uint8_t> owned;                                // per local vertex
  // Per local vertex: a read-back rebuilds the triangulation from the record alone, without the
  // whole input's coordinates.
  std::vector<Point3> points;
  std::vector<std::array<VertexId, 4>> cells;                     // canonical order (FlatDt3::cell_v)
  std::int32_t rounds = 0;
  double initial_halo = 0;
};

// What the closure rounds need of a tile, taken from its triangulation once, so that they never
// rebuild it: the closure's graph over the triangles it owns that may join BC0 (its nodes: its
// local Kruskal candidates, and every owned triangle that is one of the two smallest-key
// triangles around one of its edges). Each node lists its three edges, each edge the two
// smallest-key triangles of its exact star: a node, a triangle another tile owns (`foreign`, sent
// there when reached), or none. Global ids throughout. (The candidates themselves go to the
// global Kruskal as a sorted run: tiles/candidate_runs.h.)
struct TileClosure {
  static constexpr std::uint32_t kForeign = 1u << 31;  // a pick with this bit indexes `foreign`
  std::uint32_t tile = 0;
  std::vector<std::array<VertexId, 3>> nodes;                          // ascending
  std::vector<std::array<std::uint32_t, 3>> node_edges;                // per node, into `picks`
  std::vector<std::array<std::uint32_t, 2>> picks;                     // per edge: node, kForeign | i, or kNone
  std::vector<std::array<VertexId, 3>> foreign;                        // ascending
  std::size_t bytes() const {
    return nodes.size() * 24 + picks.size() * 8 + foreign.size() * 12;
  }
};

// Per-tile files in a work directory (DESIGN.md §4): `tile_<index>.ist` (the triangulation) and
// `tile_<index>.isc` (the closure's part), and while the classification runs `tile_<index>.isp`
// (its cells' pieces and BC0 facets), each a 80-byte header (magic "ISHPTILE", "ISHPCLOS" or "ISHPPIEC",
// format version, tile index, the run's key, four counts, payload and compressed sizes, a
// checksum of the payload) and the payload compressed with zstd. Files are
// written to a temporary name and renamed, so a file that exists is complete unless damaged
// afterwards; reading checks everything and never returns a damaged record.
//
// `run_key` identifies the run (the point set and the tiling): a file of another run is not
// reused by --resume.
class TileStore {
 public:
  TileStore(std::string dir, std::uint64_t run_key);

  const std::string& dir() const { return dir_; }
  std::string path(std::uint32_t tile) const;
  std::string closure_path(std::uint32_t tile) const;
  std::string pieces_path(std::uint32_t tile) const;

  // Throws OutputError naming the file (disk full, no permission).
  void write(const TileRecord& record) const;

  enum class Status { ok, missing, damaged };
  struct ReadResult {
    Status status = Status::missing;
    std::string problem;  // for damaged: "<file>: <what is wrong>"
    TileRecord record;
  };
  ReadResult read(std::uint32_t tile) const;
  // The record, or TileStoreError with the problem (a file this run wrote must be intact).
  TileRecord read_or_throw(std::uint32_t tile) const;

  // The closure's part, likewise (a pick out of range is damage too).
  void write(const TileClosure& closure) const;
  TileClosure read_closure_or_throw(std::uint32_t tile) const;

  // Per cell of the tile's triangulation, what the classification's first pass found: its piece
  // and its BC0 facets (a bit per facet), likewise; reading checks that there are `count` cells.
  struct CellPieces {
    std::vector<std::uint32_t> pieces;
    std::vector<std::uint8_t> bc_facets;
  };
  void write_pieces(std::uint32_t tile, std::span<const std::uint32_t> pieces,
                    std::span<const std::uint8_t> bc_facets) const;
  CellPieces read_pieces_or_throw(std::uint32_t tile, std::size_t count) const;

  // Removes these tiles' files (both kinds), and the directory if it is then empty.
  void remove_files(std::span<const std::uint32_t> tiles) const;

 private:
  std::string dir_;
  std::uint64_t run_key_;
};

// A tile file is damaged, truncated or missing when the run needs it (a work-directory failure,
// like a full disk: exit code 3).
class TileStoreError : public OutputError {
 public:
  using OutputError::OutputError;
};

// A 64-bit checksum of bytes (splitmix64 over little-endian words), for the tile files.
std::uint64_t checksum64(const void* data, std::size_t size);

}  // namespace ishape
