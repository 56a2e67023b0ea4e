// Tile files: a checked header, a zstd-compressed payload, atomic writes.
#include "ishape/tiles/tile_store.h"

#include <zstd.h>

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "ishape/core/atomic_file.h"
#include "ishape/core/errors.h"

namespace ishape {

static_assert(std::endian::native == std::endian::little, "tile files are written little-endian");

namespace {
constexpr char kMagic[8] = {'I', 'S', 'H', 'P', 'T', 'I', 'L', 'E'};
constexpr std::uint32_t kVersion = 1;

struct Header {
  char magic[8];
  std::uint32_t version, tile;
  std::uint64_t run_key;
  std::uint64_t vertices, cells, candidates, reserved;
  std::uint64_t payload_bytes, compressed_bytes, checksum;
};
static_assert(sizeof(Header) == 80);

// The payload: global ids, owned flags, cells, candidates, rounds, initial halo.
struct Writer {
  std::vector<char> bytes;
  template <class T>
  void put(const T* data, std::size_t n) {
    const auto* p = reinterpret_cast<const char*>(data);
    bytes.insert(bytes.end(), p, p + n * sizeof(T));
  }
};
struct Reader {  // over a payload whose size the header's counts were checked against
  const char* p;
  template <class T>
  void get(T* data, std::size_t n) {
    std::memcpy(static_cast<void*>(data), p, n * sizeof(T));
    p += n * sizeof(T);
  }
};
}  // namespace

std::uint64_t checksum64(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ size;
  auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = mix(h ^ w) + 0x9e3779b97f4a7c15ull;
  }
  std::uint64_t tail = 0;
  std::memcpy(&tail, p + i, size - i);
  return mix(h ^ tail);
}

TileStore::TileStore(std::string dir, std::uint64_t run_key) : dir_(std::move(dir)), run_key_(run_key) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw OutputError(dir_ + ": cannot create the work directory" + (ec ? ": " + ec.message() : std::string()));
}

std::string TileStore::path(std::uint32_t tile) const {
  char name[32];
  std::snprintf(name, sizeof name, "tile_%07u.ist", tile);
  return dir_ + "/" + name;
}

void TileStore::write(const TileRecord& r) const {
  Writer w;
  w.put(r.global.data(), r.global.size());
  w.put(r.owned.data(), r.owned.size());
  w.put(r.cells.data(), r.cells.size());
  for (const auto& [len2, g] : r.candidates) w.put(&len2, 1), w.put(g.data(), 3);
  w.put(&r.rounds, 1);
  w.put(&r.initial_halo, 1);
  std::vector<char> packed(ZSTD_compressBound(w.bytes.size()));
  const std::size_t n = ZSTD_compress(packed.data(), packed.size(), w.bytes.data(), w.bytes.size(), 1);
  if (ZSTD_isError(n)) throw OutputError(path(r.tile) + ": zstd: " + ZSTD_getErrorName(n));
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = kVersion;
  h.tile = r.tile;
  h.run_key = run_key_;
  h.vertices = r.global.size();
  h.cells = r.cells.size();
  h.candidates = r.candidates.size();
  h.payload_bytes = w.bytes.size();
  h.compressed_bytes = n;
  h.checksum = checksum64(w.bytes.data(), w.bytes.size());
  AtomicFile file(path(r.tile));
  file.write(reinterpret_cast<const char*>(&h), sizeof h);
  file.write(packed.data(), n);
  file.commit();
}

TileStore::ReadResult TileStore::read(std::uint32_t tile) const {
  ReadResult out;
  const std::string file = path(tile);
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return out;  // missing
  auto damaged = [&](const std::string& what) {
    if (f) std::fclose(f);
    out.status = Status::damaged;
    out.problem = file + ": " + what;
    return out;
  };
  Header h;
  if (std::fread(&h, sizeof h, 1, f) != 1) return damaged("truncated tile file (no complete header)");
  if (std::memcmp(h.magic, kMagic, 8) != 0) return damaged("not an ishape tile file (bad magic)");
  if (h.version != kVersion)
    return damaged("tile file format version " + std::to_string(h.version) + ", expected " + std::to_string(kVersion));
  if (h.tile != tile) return damaged("holds tile " + std::to_string(h.tile) + ", not tile " + std::to_string(tile));
  if (h.run_key != run_key_) return damaged("written by another run (other points or tiling)");
  const std::uint64_t expected = h.vertices * (sizeof(VertexId) + 1) + h.cells * sizeof(std::array<VertexId, 4>) +
                                 h.candidates * (sizeof(double) + 3 * sizeof(VertexId)) + sizeof(std::int32_t) +
                                 sizeof(double);
  if (h.payload_bytes != expected || h.compressed_bytes > ZSTD_compressBound(h.payload_bytes))
    return damaged("inconsistent header counts");
  std::vector<char> packed(h.compressed_bytes);
  if (std::fread(packed.data(), 1, packed.size(), f) != packed.size()) return damaged("truncated tile file");
  if (std::fgetc(f) != EOF) return damaged("trailing bytes after the compressed payload");
  std::fclose(f);
  f = nullptr;
  std::vector<char> bytes(h.payload_bytes);
  const std::size_t n = ZSTD_decompress(bytes.data(), bytes.size(), packed.data(), packed.size());
  if (ZSTD_isError(n)) return damaged(std::string("corrupted payload (zstd: ") + ZSTD_getErrorName(n) + ")");
  if (n != bytes.size()) return damaged("corrupted payload (wrong decompressed size)");
  if (checksum64(bytes.data(), bytes.size()) != h.checksum) return damaged("corrupted payload (checksum mismatch)");
  TileRecord& r = out.record;
  r.tile = tile;
  r.global.resize(h.vertices);
  r.owned.resize(h.vertices);
  r.cells.resize(h.cells);
  r.candidates.resize(h.candidates);
  Reader in{bytes.data()};
  in.get(r.global.data(), r.global.size());
  in.get(r.owned.data(), r.owned.size());
  in.get(r.cells.data(), r.cells.size());
  for (auto& [len2, g] : r.candidates) in.get(&len2, 1), in.get(g.data(), 3);
  in.get(&r.rounds, 1);
  in.get(&r.initial_halo, 1);
  out.status = Status::ok;
  return out;
}

TileRecord TileStore::read_or_throw(std::uint32_t tile) const {
  ReadResult r = read(tile);
  if (r.status == Status::missing) throw TileStoreError(path(tile) + ": tile file missing (removed during the run?)");
  if (r.status == Status::damaged) throw TileStoreError(r.problem);
  return std::move(r.record);
}

void TileStore::remove_files(std::span<const std::uint32_t> tiles) const {
  std::error_code ec;
  for (std::uint32_t t : tiles) std::filesystem::remove(path(t), ec);
  if (std::filesystem::is_empty(dir_, ec)) std::filesystem::remove(dir_, ec);
}

}  // namespace ishape
