// Tile files: round trip, and every kind of damage is detected (never a wrong record); a tiled
// run that reads its triangulations back from the store, or resumes from damaged files, equals
// the in-memory run.
#include "ishape/tiles/tile_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ishape/core/canonical_points.h"
#include "ishape/synth/curves2d.h"
#include "ishape/tiles/tiled_bc0.h"
#include "expect_same_classes.h"
#include "test_paths.h"

namespace ishape {

namespace {
TileRecord sample_record(std::uint32_t tile) {
  TileRecord r;
  r.tile = tile;
  for (VertexId v = 0; v < 300; ++v)
    r.global.push_back(3 * v + 1), r.owned.push_back(v % 3 == 0), r.points.push_back({0.5 * v, -1.0 * v, 0.25});
  for (VertexId c = 0; c < 1000; ++c) r.cells.push_back({c % 300, (c + 1) % 300, (c + 7) % 300, 300});
  r.rounds = 3;
  r.initial_halo = 0.125;
  return r;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}
void write_all(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

void expect_same(const TileRecord& a, const TileRecord& b) {
  EXPECT_EQ(a.tile, b.tile);
  EXPECT_EQ(a.global, b.global);
  EXPECT_EQ(a.owned, b.owned);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.rounds, b.rounds);
  EXPECT_EQ(a.initial_halo, b.initial_halo);
}

TileClosure sample_closure(std::uint32_t tile) {
  TileClosure c;
  c.tile = tile;
  for (VertexId k = 0; k < 40; ++k) c.nodes.push_back({k, k + 2, k + 5}), c.node_edges.push_back({k, k + 1, k + 2});
  for (VertexId k = 0; k < 42; ++k) c.picks.push_back({k % 40, k % 3 ? kNone : TileClosure::kForeign | (k % 7)});
  for (VertexId k = 0; k < 7; ++k) c.foreign.push_back({k + 100, k + 101, k + 102});
  return c;
}
}  // namespace

TEST(TileStore, RoundTripAndMissing) {
  const TileStore store(test::temp_dir("store_round_trip"), 42);
  EXPECT_EQ(store.read(5).status, TileStore::Status::missing);
  const TileRecord r = sample_record(5);
  store.write(r);
  const TileStore::ReadResult got = store.read(5);
  ASSERT_EQ(got.status, TileStore::Status::ok) << got.problem;
  expect_same(got.record, r);
  EXPECT_LT(std::filesystem::file_size(store.path(5)), 80 + 300 * 5 + 1000 * 16);  // compressed
}

TEST(TileStore, EveryDamageIsDetected) {
  const TileStore store(test::temp_dir("store_damage"), 42);
  store.write(sample_record(1));
  const std::string path = store.path(1), good = read_all(path);
  auto expect_damaged = [&](const std::string& bytes, const std::string& problem) {
    write_all(path, bytes);
    const TileStore::ReadResult got = store.read(1);
    EXPECT_EQ(got.status, TileStore::Status::damaged) << problem;
    EXPECT_NE(got.problem.find(problem), std::string::npos) << got.problem;
    EXPECT_NE(got.problem.find(path), std::string::npos) << got.problem;
    EXPECT_THROW(store.read_or_throw(1), TileStoreError);
  };
  expect_damaged(good.substr(0, 40), "truncated");
  expect_damaged(good.substr(0, good.size() - 1), "truncated");
  expect_damaged(good + "x", "trailing bytes");
  std::string bad = good;
  bad[0] = 'X';
  expect_damaged(bad, "bad magic");
  bad = good;
  bad[8] = 9;  // version
  expect_damaged(bad, "version");
  for (std::size_t at : {std::size_t(90), good.size() / 2, good.size() - 3}) {
    bad = good;
    bad[at] = char(bad[at] ^ 0x5a);
    expect_damaged(bad, "corrupted");
  }
  bad = good;
  bad[72] = char(bad[72] ^ 1);  // the checksum itself
  expect_damaged(bad, "checksum");
  write_all(path, good);
  EXPECT_EQ(store.read(1).status, TileStore::Status::ok);
  // The same file under another run's key, or read as another tile, is not reused.
  const TileStore other(store.dir(), 43);
  EXPECT_NE(other.read(1).problem.find("another run"), std::string::npos);
  std::filesystem::copy_file(path, store.path(2));
  EXPECT_NE(store.read(2).problem.find("not tile 2"), std::string::npos);
}

TEST(TileStore, ClosureRoundTripDamageAndBadIndices) {
  const TileStore store(test::temp_dir("store_closure"), 42);
  EXPECT_THROW(store.read_closure_or_throw(3), TileStoreError);  // missing
  const TileClosure c = sample_closure(3);
  store.write(c);
  const TileClosure got = store.read_closure_or_throw(3);
  EXPECT_EQ(got.tile, 3u);
  EXPECT_EQ(got.nodes, c.nodes);
  EXPECT_EQ(got.node_edges, c.node_edges);
  EXPECT_EQ(got.picks, c.picks);
  EXPECT_EQ(got.foreign, c.foreign);
  // Its own kind of file: neither kind is read as the other.
  std::filesystem::copy_file(store.closure_path(3), store.path(3));
  EXPECT_NE(store.read(3).problem.find("bad magic"), std::string::npos);
  const std::string path = store.closure_path(3), good = read_all(path);
  auto problem = [&] {
    try {
      store.read_closure_or_throw(3);
    } catch (const TileStoreError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string bad = good;
  bad[bad.size() / 2] = char(bad[bad.size() / 2] ^ 0x21);
  write_all(path, bad);
  EXPECT_NE(problem().find("corrupted"), std::string::npos);
  write_all(path, good.substr(0, good.size() - 2));
  EXPECT_NE(problem().find("truncated"), std::string::npos);
  // Intact files whose indices point outside the table.
  TileClosure wrong = sample_closure(3);
  wrong.picks[5][0] = 40;
  store.write(wrong);
  EXPECT_NE(problem().find("inconsistent closure table"), std::string::npos);
  wrong = sample_closure(3);
  wrong.picks[6][1] = TileClosure::kForeign | 7;
  store.write(wrong);
  EXPECT_NE(problem().find("inconsistent closure table"), std::string::npos);
  wrong = sample_closure(3);
  wrong.node_edges[0][2] = 42;
  store.write(wrong);
  EXPECT_NE(problem().find("inconsistent closure table"), std::string::npos);
}

TEST(TileStore, PiecesRoundTripAndCount) {
  const TileStore store(test::temp_dir("store_pieces"), 42);
  EXPECT_THROW(store.read_pieces_or_throw(4, 3), TileStoreError);  // missing
  const std::vector<std::uint32_t> pieces{7, kNone, 0, 3, kNone};
  const std::vector<std::uint8_t> bc_facets{0, 15, 1, 8, 6};
  store.write_pieces(4, pieces, bc_facets);
  const TileStore::CellPieces got = store.read_pieces_or_throw(4, pieces.size());
  EXPECT_EQ(got.pieces, pieces);
  EXPECT_EQ(got.bc_facets, bc_facets);
  EXPECT_THROW(store.write_pieces(5, pieces, std::vector<std::uint8_t>(4, 0)), std::logic_error);
  try {
    store.read_pieces_or_throw(4, 6);
    ADD_FAILURE() << "a pieces file of another tile's cells was read";
  } catch (const TileStoreError& e) {
    EXPECT_NE(std::string(e.what()).find(store.pieces_path(4)), std::string::npos) << e.what();
  }
  store.remove_files(std::vector<std::uint32_t>{4});
  EXPECT_FALSE(std::filesystem::exists(store.pieces_path(4)));
}

TEST(TileStore, CannotCreateTheWorkDirectory) {
  const std::string file = test::temp_dir("store_blocked") + "/plain_file";
  write_all(file, "x");
  EXPECT_THROW(TileStore(file + "/sub", 1), OutputError);
}

// 3 000 uniform points in the unit cube, canonical.
std::vector<Point3> random_cube(std::uint64_t seed) {
  std::vector<Point3> raw;
  for (int i = 0; i < 3000; ++i)
    raw.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
  return canonicalize(std::move(raw), 3).points;
}

// 27 tiles of the unit cube, BC0 classified tile by tile (bc0's run), everything in memory.
TilingOptions classified_tiles() {
  TilingOptions o;
  o.tile_size = 0.34;
  o.classify = true;
  o.keep_cells = false;
  return o;
}

// The classification's first and third passes read every tile back when none is kept (the first
// its cells alone, with their neighbours found again): the classes are those of the run that
// keeps every tile in memory.
TEST(TileStore, ClassificationFromTheStoreEqualsTheInMemoryOne) {
  const std::vector<Point3> points = random_cube(9);
  const TilingOptions memory = classified_tiles();
  const TiledBc0 ref = tiled_local_bc0(points, memory);
  ASSERT_GT(ref.tiles, 20u);
  EXPECT_EQ(ref.reloads, 0u);

  const std::string dir = test::temp_dir("store_classified");
  const TileStore store(dir, tiling_run_key(points, memory));
  TilingOptions o = memory;
  o.store = &store;
  o.keep_bytes = 0;
  const TiledBc0 stored = tiled_local_bc0(points, o);
  EXPECT_EQ(stored.triangles, ref.triangles);
  EXPECT_EQ(stored.reloads, 2 * ref.tiles);  // passes 1 and 3
  test::expect_same_classes(stored.classes, ref.classes, "classified from the store");
  EXPECT_EQ(stored.delaunay_cells, ref.delaunay_cells);
  EXPECT_EQ(stored.delaunay_triangles, ref.delaunay_triangles);
  EXPECT_EQ(stored.delaunay_edges, ref.delaunay_edges);
  std::filesystem::remove_all(dir);
}

// A run from passes over points it does not hold (as read from disk): the tiles' points go to a
// file before the index is built, and nothing indexes the input; the same triangles and classes.
TEST(TileStore, TiledRunFromPassesOverPointsNotInMemoryEqualsTheInMemoryRun) {
  const std::vector<Point3> points = random_cube(11);
  const TilingOptions memory = classified_tiles();
  const TiledBc0 ref = tiled_local_bc0(points, memory);
  ASSERT_GT(ref.tiles, 20u);

  int passes = 0;
  PointStream stream;
  stream.count = points.size();
  stream.for_each_block = [&](const PointStream::Block& f) {
    ++passes;
    for (std::size_t at = 0; at < points.size(); at += 700) {
      const std::vector<Point3> copy(points.begin() + at, points.begin() + std::min(points.size(), at + 700));
      f(VertexId(at), copy);  // a block that is gone after the call, as one read from a file
    }
  };
  EXPECT_THROW(tiled_local_bc0(stream, memory), std::logic_error);  // not in memory: needs a store
  const std::string dir = test::temp_dir("store_streamed");
  const TileStore store(dir, tiling_run_key(stream, memory));
  EXPECT_EQ(tiling_run_key(stream, memory), tiling_run_key(points, memory));
  TilingOptions o = memory;
  o.store = &store;
  o.keep_bytes = 0;
  passes = 0;
  const TiledBc0 streamed = tiled_local_bc0(stream, o);
  EXPECT_EQ(passes, 3);  // the box, the owners, the tiles' points
  EXPECT_EQ(streamed.triangles, ref.triangles);
  test::expect_same_classes(streamed.classes, ref.classes, "from passes over the points");
  EXPECT_EQ(streamed.delaunay_cells, ref.delaunay_cells);
  EXPECT_EQ(default_tile_size(stream, 500), default_tile_size(points, 500));
  // Resumed from the store with one tile file gone: that tile alone is computed again, from an
  // index built for it.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".ist") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), ref.tiles);
  std::filesystem::remove(files[7]);
  o.resume = true;
  const TiledBc0 resumed = tiled_local_bc0(stream, o);
  EXPECT_EQ(resumed.resumed, ref.tiles - 1);
  EXPECT_EQ(resumed.triangles, ref.triangles);
  test::expect_same_classes(resumed.classes, ref.classes, "resumed from passes over the points");
  std::filesystem::remove_all(dir);
}

TEST(TileStore, TiledRunFromTheStoreEqualsTheInMemoryRun) {
  const std::vector<Point3> points = random_cube(5);
  TilingOptions memory;
  memory.tile_size = 0.34;  // 27 tiles
  const TiledBc0 ref = tiled_local_bc0(points, memory);
  ASSERT_GT(ref.tiles, 20u);

  const std::string dir = test::temp_dir("store_tiled");
  const TileStore store(dir, tiling_run_key(points, memory));
  TilingOptions o = memory;
  o.store = &store;
  o.keep_bytes = 0;  // every triangulation read back for each closure round and the end
  const TiledBc0 stored = tiled_local_bc0(points, o);
  EXPECT_EQ(stored.triangles, ref.triangles);
  EXPECT_EQ(stored.cells, ref.cells);
  EXPECT_EQ(stored.reloads, ref.tiles);  // the gathering of the cells only: the closure reads its tables

  // Damage two files, remove one: --resume recomputes those and reuses the rest.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".ist") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), ref.tiles);
  std::string bytes = read_all(files[0]);
  bytes[bytes.size() / 2] ^= 0x10;
  write_all(files[0], bytes);
  write_all(files[1], read_all(files[1]).substr(0, 100));
  std::filesystem::remove(files[2]);
  std::vector<std::string> notices;
  o.resume = true;
  o.notice = [&](const std::string& line) { notices.push_back(line); };
  std::size_t calls = 0, triangulated = 0;
  o.progress = [&](std::size_t done, std::size_t total, std::size_t points_triangulated) {
    EXPECT_EQ(done, ++calls);
    EXPECT_EQ(total, ref.tiles);
    triangulated = points_triangulated;
  };
  const TiledBc0 resumed = tiled_local_bc0(points, o);
  EXPECT_EQ(calls, ref.tiles);
  // The progress counts the points of the three tiles triangulated again, not the resumed ones.
  EXPECT_GT(triangulated, 0u);
  EXPECT_LT(triangulated, points.size() / 3);
  EXPECT_EQ(resumed.triangles, ref.triangles);
  EXPECT_EQ(resumed.cells, ref.cells);
  EXPECT_EQ(resumed.recomputed, 2u);
  EXPECT_EQ(resumed.resumed, ref.tiles - 3);
  EXPECT_EQ(notices.size(), 2u);
  // A store of another run (other tile size) is never reused.
  TilingOptions other = memory;
  other.tile_size = 0.5;
  EXPECT_NE(tiling_run_key(points, other), tiling_run_key(points, memory));
}

}  // namespace ishape
