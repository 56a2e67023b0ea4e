// Tile files: a checked header, a zstd-compressed payload, atomic writes.
#include "ishape/tiles/tile_store.h"

#include <zstd.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "ishape/core/atomic_file.h"
#include "ishape/core/errors.h"

namespace ishape {

static_assert(std::endian::native == std::endian::little, "tile files are written little-endian");

namespace {
constexpr char kTileMagic[8] = {'I', 'S', 'H', 'P', 'T', 'I', 'L', 'E'};
constexpr char kClosureMagic[8] = {'I', 'S', 'H', 'P', 'C', 'L', 'O', 'S'};
constexpr char kPiecesMagic[8] = {'I', 'S', 'H', 'P', 'P', 'I', 'E', 'C'};
// 2: the candidates moved from the triangulation's file to the closure's; 3: the points in the
// tile records; 4: the candidates out of the closure's file (a run of them per tile, in a scratch
// file: candidate_runs.h).
constexpr std::uint32_t kVersion = 4;

struct Header {
  char magic[8];
  std::uint32_t version, tile;
  std::uint64_t run_key;
  std::uint64_t counts[4];
  std::uint64_t payload_bytes, compressed_bytes, checksum;
};
static_assert(sizeof(Header) == 80);

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ull;

// A file written as it is compressed: a header (rewritten at the end, when the sizes and the
// checksum are known), then the payload handed over in pieces, compressed by zstd's streaming
// interface straight into the file, with checksum64 of the whole payload computed on the way.
// No copy of the payload is made (a large tile's closure table is tens of MB).
class PayloadWriter {
 public:
  PayloadWriter(std::string path, const char (&magic)[8], std::uint32_t tile, std::uint64_t run_key,
                const std::array<std::uint64_t, 4>& counts, std::uint64_t payload_bytes)
      : path_(std::move(path)), file_(path_), cctx_(ZSTD_createCCtx()), out_(ZSTD_CStreamOutSize()) {
    if (!cctx_) throw OutputError(path_ + ": zstd: out of memory");
    std::memcpy(h_.magic, magic, 8);
    h_.version = kVersion;
    h_.tile = tile;
    h_.run_key = run_key;
    for (int k = 0; k < 4; ++k) h_.counts[k] = counts[k];
    h_.payload_bytes = payload_bytes;
    hash_ = kGolden ^ payload_bytes;
    check(ZSTD_CCtx_setParameter(cctx_, ZSTD_c_compressionLevel, 1));
    check(ZSTD_CCtx_setPledgedSrcSize(cctx_, payload_bytes));
    file_.write(reinterpret_cast<const char*>(&h_), sizeof h_);
  }
  ~PayloadWriter() { ZSTD_freeCCtx(cctx_); }
  PayloadWriter(const PayloadWriter&) = delete;
  PayloadWriter& operator=(const PayloadWriter&) = delete;

  template <class T>
  void put(const T* data, std::size_t n) {
    const char* p = reinterpret_cast<const char*>(data);
    const std::size_t size = n * sizeof(T);
    hash(p, size);
    compress(p, size, ZSTD_e_continue);
    written_ += size;
  }

  void commit() {
    if (written_ != h_.payload_bytes) throw std::logic_error(path_ + ": the payload has another size than announced");
    compress(nullptr, 0, ZSTD_e_end);
    std::uint64_t tail = 0;
    std::memcpy(&tail, carry_, carried_);
    h_.checksum = mix64(hash_ ^ tail);
    if (std::fseek(file_.stream(), 0, SEEK_SET) != 0) throw OutputError(path_ + ": write failed (seek)");
    file_.write(reinterpret_cast<const char*>(&h_), sizeof h_);
    file_.commit();
  }

 private:
  void check(std::size_t code) const {
    if (ZSTD_isError(code)) throw OutputError(path_ + ": zstd: " + ZSTD_getErrorName(code));
  }
  // checksum64's words, across the pieces' boundaries.
  void hash(const char* p, std::size_t size) {
    while (size > 0) {
      const std::size_t take = std::min<std::size_t>(8 - carried_, size);
      std::memcpy(carry_ + carried_, p, take);
      carried_ += take, p += take, size -= take;
      if (carried_ == 8) {
        std::uint64_t w;
        std::memcpy(&w, carry_, 8);
        hash_ = mix64(hash_ ^ w) + kGolden;
        carried_ = 0;
      }
    }
  }
  void compress(const char* p, std::size_t size, ZSTD_EndDirective mode) {
    ZSTD_inBuffer in{p, size, 0};
    for (;;) {
      ZSTD_outBuffer out{out_.data(), out_.size(), 0};
      const std::size_t left = ZSTD_compressStream2(cctx_, &out, &in, mode);
      check(left);
      file_.write(out_.data(), out.pos);
      h_.compressed_bytes += out.pos;
      if (mode == ZSTD_e_end ? left == 0 : in.pos == in.size) return;
    }
  }

  std::string path_;
  AtomicFile file_;
  ZSTD_CCtx* cctx_;
  std::vector<char> out_;
  Header h_{};
  std::uint64_t hash_ = 0, written_ = 0;
  char carry_[8] = {};
  std::size_t carried_ = 0;
};

struct Reader {  // over a payload whose size the header's counts were checked against
  const char* p;
  template <class T>
  void get(T* data, std::size_t n) {
    std::memcpy(static_cast<void*>(data), p, n * sizeof(T));
    p += n * sizeof(T);
  }
};

// A file's checked payload and counts; `size_of(counts)` is the payload size they imply.
struct Payload {
  TileStore::Status status = TileStore::Status::missing;
  std::string problem;
  std::array<std::uint64_t, 4> counts{};
  std::vector<char> bytes;
};
template <class SizeOf>
Payload read_file(const std::string& file, const char (&magic)[8], std::uint32_t tile, std::uint64_t run_key,
                  SizeOf size_of) {
  Payload out;
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return out;  // missing
  auto damaged = [&](const std::string& what) {
    if (f) std::fclose(f);
    out.status = TileStore::Status::damaged;
    out.problem = file + ": " + what;
    return std::move(out);
  };
  Header h;
  if (std::fread(&h, sizeof h, 1, f) != 1) return damaged("truncated tile file (no complete header)");
  if (std::memcmp(h.magic, magic, 8) != 0) return damaged("not an ishape tile file of this kind (bad magic)");
  if (h.version != kVersion)
    return damaged("tile file format version " + std::to_string(h.version) + ", expected " + std::to_string(kVersion));
  if (h.tile != tile) return damaged("holds tile " + std::to_string(h.tile) + ", not tile " + std::to_string(tile));
  if (h.run_key != run_key) return damaged("written by another run (other points or tiling)");
  for (int k = 0; k < 4; ++k) out.counts[k] = h.counts[k];
  // Counts beyond 2^40 cannot be a tile's (and would overflow the size below).
  for (std::uint64_t c : out.counts)
    if (c >> 40) return damaged("inconsistent header counts");
  if (h.payload_bytes != size_of(out.counts) || h.compressed_bytes > ZSTD_compressBound(h.payload_bytes))
    return damaged("inconsistent header counts");
  std::vector<char> packed(h.compressed_bytes);
  if (std::fread(packed.data(), 1, packed.size(), f) != packed.size()) return damaged("truncated tile file");
  if (std::fgetc(f) != EOF) return damaged("trailing bytes after the compressed payload");
  std::fclose(f);
  f = nullptr;
  out.bytes.resize(h.payload_bytes);
  const std::size_t n = ZSTD_decompress(out.bytes.data(), out.bytes.size(), packed.data(), packed.size());
  if (ZSTD_isError(n)) return damaged(std::string("corrupted payload (zstd: ") + ZSTD_getErrorName(n) + ")");
  if (n != out.bytes.size()) return damaged("corrupted payload (wrong decompressed size)");
  if (checksum64(out.bytes.data(), out.bytes.size()) != h.checksum) return damaged("corrupted payload (checksum mismatch)");
  out.status = TileStore::Status::ok;
  return out;
}

// The payload sizes the counts imply (0 for counts a kind of file does not have).
std::uint64_t tile_payload_bytes(const std::array<std::uint64_t, 4>& c) {  // vertices, cells
  return c[2] || c[3] ? 0 : c[0] * (sizeof(VertexId) + 1 + sizeof(Point3)) + c[1] * sizeof(std::array<VertexId, 4>) +
                                sizeof(std::int32_t) + sizeof(double);
}
std::uint64_t closure_payload_bytes(const std::array<std::uint64_t, 4>& c) {  // nodes, picks, foreign
  return c[3] ? 0 : c[0] * 24 + c[1] * 8 + c[2] * 12;
}
}  // namespace

std::uint64_t checksum64(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = kGolden ^ size;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = mix64(h ^ w) + kGolden;
  }
  std::uint64_t tail = 0;
  std::memcpy(&tail, p + i, size - i);
  return mix64(h ^ tail);
}

TileStore::TileStore(std::string dir, std::uint64_t run_key) : dir_(std::move(dir)), run_key_(run_key) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw OutputError(dir_ + ": cannot create the work directory" + (ec ? ": " + ec.message() : std::string()));
}

// tile_<index>.<ext>, for each kind of tile file.
static std::string tile_file(const std::string& dir, std::uint32_t tile, const char* ext) {
  char name[40];
  std::snprintf(name, sizeof name, "tile_%07u.%s", tile, ext);
  return dir + "/" + name;
}

std::string TileStore::path(std::uint32_t tile) const { return tile_file(dir_, tile, "ist"); }
std::string TileStore::closure_path(std::uint32_t tile) const { return tile_file(dir_, tile, "isc"); }
std::string TileStore::pieces_path(std::uint32_t tile) const { return tile_file(dir_, tile, "isp"); }

void TileStore::write_pieces(std::uint32_t tile, std::span<const std::uint32_t> pieces,
                             std::span<const std::uint8_t> bc_facets) const {
  if (bc_facets.size() != pieces.size()) throw std::logic_error("TileStore::write_pieces: a piece and BC0 facets per cell");
  PayloadWriter w(pieces_path(tile), kPiecesMagic, tile, run_key_, {pieces.size(), bc_facets.size(), 0, 0},
                  pieces.size_bytes() + bc_facets.size_bytes());
  w.put(pieces.data(), pieces.size());
  w.put(bc_facets.data(), bc_facets.size());
  w.commit();
}

TileStore::CellPieces TileStore::read_pieces_or_throw(std::uint32_t tile, std::size_t count) const {
  const std::string file = pieces_path(tile);
  Payload got = read_file(file, kPiecesMagic, tile, run_key_, [](const std::array<std::uint64_t, 4>& c) {
    return c[1] != c[0] || c[2] || c[3] ? 0 : c[0] * (sizeof(std::uint32_t) + 1);
  });
  if (got.status == Status::missing) throw TileStoreError(file + ": tile file missing (removed during the run?)");
  if (got.status == Status::damaged) throw TileStoreError(got.problem);
  if (got.counts[0] != count) throw TileStoreError(file + ": holds another tile's cells");
  CellPieces out;
  out.pieces.resize(count), out.bc_facets.resize(count);
  Reader r{got.bytes.data()};
  r.get(out.pieces.data(), count);
  r.get(out.bc_facets.data(), count);
  return out;
}

// The triangulation's payload: global ids, owned flags, points, cells, rounds, initial halo.
void TileStore::write(const TileRecord& r) const {
  if (r.owned.size() != r.global.size() || r.points.size() != r.global.size())
    throw std::logic_error("TileStore::write: a tile record needs an owned flag and a point per vertex");
  PayloadWriter w(path(r.tile), kTileMagic, r.tile, run_key_, {r.global.size(), r.cells.size(), 0, 0},
                  tile_payload_bytes({r.global.size(), r.cells.size(), 0, 0}));
  w.put(r.global.data(), r.global.size());
  w.put(r.owned.data(), r.owned.size());
  w.put(r.points.data(), r.points.size());
  w.put(r.cells.data(), r.cells.size());
  w.put(&r.rounds, 1);
  w.put(&r.initial_halo, 1);
  w.commit();
}

TileStore::ReadResult TileStore::read(std::uint32_t tile) const {
  ReadResult out;
  Payload got = read_file(path(tile), kTileMagic, tile, run_key_, tile_payload_bytes);
  out.status = got.status;
  out.problem = std::move(got.problem);
  if (got.status != Status::ok) return out;
  TileRecord& r = out.record;
  r.tile = tile;
  r.global.resize(got.counts[0]);
  r.owned.resize(got.counts[0]);
  r.points.resize(got.counts[0]);
  r.cells.resize(got.counts[1]);
  Reader in{got.bytes.data()};
  in.get(r.global.data(), r.global.size());
  in.get(r.owned.data(), r.owned.size());
  in.get(r.points.data(), r.points.size());
  in.get(r.cells.data(), r.cells.size());
  in.get(&r.rounds, 1);
  in.get(&r.initial_halo, 1);
  return out;
}

// The closure's payload: nodes, node edges, picks, foreign triangles.
void TileStore::write(const TileClosure& c) const {
  const std::array<std::uint64_t, 4> counts{c.nodes.size(), c.picks.size(), c.foreign.size(), 0};
  PayloadWriter w(closure_path(c.tile), kClosureMagic, c.tile, run_key_, counts, closure_payload_bytes(counts));
  w.put(c.nodes.data(), c.nodes.size());
  w.put(c.node_edges.data(), c.node_edges.size());
  w.put(c.picks.data(), c.picks.size());
  w.put(c.foreign.data(), c.foreign.size());
  w.commit();
}

TileClosure TileStore::read_closure_or_throw(std::uint32_t tile) const {
  const std::string file = closure_path(tile);
  Payload got = read_file(file, kClosureMagic, tile, run_key_, closure_payload_bytes);
  if (got.status == Status::missing) throw TileStoreError(file + ": tile file missing (removed during the run?)");
  if (got.status == Status::damaged) throw TileStoreError(got.problem);
  TileClosure c;
  c.tile = tile;
  c.nodes.resize(got.counts[0]);
  c.node_edges.resize(got.counts[0]);
  c.picks.resize(got.counts[1]);
  c.foreign.resize(got.counts[2]);
  Reader in{got.bytes.data()};
  in.get(c.nodes.data(), c.nodes.size());
  in.get(c.node_edges.data(), c.node_edges.size());
  in.get(c.picks.data(), c.picks.size());
  in.get(c.foreign.data(), c.foreign.size());
  // Intact by its checksum; the indices are checked too, so that a wrong file cannot reach memory
  // out of bounds.
  for (const auto& e : c.node_edges)
    for (std::uint32_t x : e)
      if (x >= c.picks.size()) throw TileStoreError(file + ": inconsistent closure table");
  for (const auto& p : c.picks)
    for (std::uint32_t x : p)
      if (x != kNone && (x & TileClosure::kForeign ? (x & ~TileClosure::kForeign) >= c.foreign.size() : x >= c.nodes.size()))
        throw TileStoreError(file + ": inconsistent closure table");
  return c;
}

TileRecord TileStore::read_or_throw(std::uint32_t tile) const {
  ReadResult r = read(tile);
  if (r.status == Status::missing) throw TileStoreError(path(tile) + ": tile file missing (removed during the run?)");
  if (r.status == Status::damaged) throw TileStoreError(r.problem);
  return std::move(r.record);
}

void TileStore::remove_files(std::span<const std::uint32_t> tiles) const {
  std::error_code ec;
  for (std::uint32_t t : tiles) std::filesystem::remove(path(t), ec), std::filesystem::remove(closure_path(t), ec),
                                   std::filesystem::remove(pieces_path(t), ec);
  if (std::filesystem::is_empty(dir_, ec)) std::filesystem::remove(dir_, ec);
}

}  // namespace ishape
