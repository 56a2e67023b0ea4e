// Tiled BC0 and the tiles' stitched triangulation equal the one-tile results exactly.
#include "ishape/tiles/tiled_bc0.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <map>

#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/core/canonical_points.h"
#include "ishape/core/errors.h"
#include "ishape/io/read_mesh.h"
#include "ishape/synth/curves2d.h"
#include "ishape/synth/surface_sample.h"
#include "ishape/synth/vertex_variants.h"
#include "ishape/tiles/tile_delaunay.h"
#include "expect_same_classes.h"
#include "test_paths.h"

namespace ishape {

namespace {
struct Reference {
  FlatDt3 dt;
  std::vector<std::array<VertexId, 3>> bc0;
};
Reference one_global_run(std::span<const Point3> points) {
  Reference r;
  r.dt = delaunay_3d(points);
  for (TriangleId t : local_bc0(r.dt, spanning_triangles(r.dt, all_triangles(r.dt)))) r.bc0.push_back(r.dt.tri_v[t]);
  std::sort(r.bc0.begin(), r.bc0.end());
  return r;
}

// Tile sides giving about `per_tile` points per tile over the box's volume.
double side_for(std::span<const Point3> points, double per_tile) {
  const Box3 b = bounding_box(points);
  double v = 1;
  for (int k = 0; k < 3; ++k) v *= std::max(b.hi[k] - b.lo[k], 1e-9);
  return std::cbrt(v * per_tile / double(points.size()));
}

// The tiles' classification against classify_bc0 on the global triangulation.
void expect_classes_equal(const TiledBc0& tiled, const Reference& ref, const std::string& what) {
  std::vector<TriangleId> bc;  // in the order of tiled.triangles (sorted triples)
  for (TriangleId t = 0; t < ref.dt.num_triangles(); ++t)
    if (std::binary_search(ref.bc0.begin(), ref.bc0.end(), ref.dt.tri_v[t])) bc.push_back(t);
  std::sort(bc.begin(), bc.end(), [&](TriangleId a, TriangleId b) { return ref.dt.tri_v[a] < ref.dt.tri_v[b]; });
  test::expect_same_classes(tiled.classes, classify_bc0(ref.dt, bc), what);
  EXPECT_EQ(tiled.delaunay_cells, ref.dt.num_cells()) << what;
  EXPECT_EQ(tiled.delaunay_triangles, ref.dt.num_triangles()) << what;
  EXPECT_EQ(tiled.delaunay_edges, ref.dt.num_edges()) << what;
  // BC0's distinct edges, counted tile by tile, against BC0 itself; each is scanned once by a
  // one-tile closure, at least once by the tiles.
  std::vector<std::array<VertexId, 2>> edges;
  for (const auto& g : ref.bc0) edges.push_back({g[0], g[1]}), edges.push_back({g[0], g[2]}), edges.push_back({g[1], g[2]});
  std::sort(edges.begin(), edges.end()), edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  EXPECT_EQ(tiled.bc0_edges, edges.size()) << what;
  if (tiled.tiles == 1) EXPECT_EQ(tiled.closure_edge_scans, edges.size()) << what;
  else EXPECT_GE(tiled.closure_edge_scans, edges.size()) << what;
}

void expect_tiles_exact(std::span<const Point3> points, const std::string& what,
                        std::initializer_list<double> per_tile = {1e18, 4000, 500}) {
  const Reference ref = one_global_run(points);
  for (double pt : per_tile) {
    TilingOptions o;
    o.tile_size = pt >= 1e18 ? 0 : side_for(points, pt);
    o.classify = true;
    const TiledBc0 tiled = tiled_local_bc0(points, o);
    EXPECT_EQ(tiled.triangles, ref.bc0) << what << ", " << tiled.tiles << " tiles";
    const FlatDt3 stitched = flat_dt3_from_cells({points.begin(), points.end()}, tiled.cells);
    expect_classes_equal(tiled, ref, what + ", " + std::to_string(tiled.tiles) + " tiles");
    EXPECT_EQ(stitched.cell_v, ref.dt.cell_v) << what << ", " << tiled.tiles << " tiles";
    EXPECT_EQ(stitched.cell_n, ref.dt.cell_n) << what;
    EXPECT_EQ(stitched.tri_v, ref.dt.tri_v) << what;
    if (pt == 4000) {  // as bc0 runs: no cells delivered, BC0 listed by the closure
      o.keep_cells = false;
      const TiledBc0 lean = tiled_local_bc0(points, o);
      EXPECT_TRUE(lean.cells.empty()) << what;
      EXPECT_EQ(lean.triangles, ref.bc0) << what << ", " << lean.tiles << " tiles, no cells";
      expect_classes_equal(lean, ref, what + ", " + std::to_string(lean.tiles) + " tiles, no cells");
    }
  }
}

std::vector<Point3> canonical(std::vector<Point3> raw) { return canonicalize(std::move(raw), 3).points; }

// `n` points on the plane z = 0.3x + 0.2y + 0.1 over the unit square, rounded: nearly coplanar,
// so the Delaunay cells on it are nearly flat, with huge spheres.
std::vector<Point3> tilted_plane(std::uint64_t& seed, int n) {
  std::vector<Point3> raw;
  for (int i = 0; i < n; ++i) {
    const double x = synth::uniform01(seed), y = synth::uniform01(seed);
    raw.push_back({x, y, 0.3 * x + 0.2 * y + 0.1});
  }
  return raw;
}

// The ids of the points inside `box` (closed), ascending.
std::vector<VertexId> points_in(std::span<const Point3> points, const Box3& box) {
  std::vector<VertexId> ids;
  for (VertexId v = 0; v < points.size(); ++v)
    if (box.contains(points[v])) ids.push_back(v);
  return ids;
}

// Every cell around an owned point of `td` is a cell of the global triangulation, and the reverse.
void expect_owned_stars_global(std::span<const Point3> points, std::span<const VertexId> owned, const TileDelaunay& td) {
  const FlatDt3 global = delaunay_3d(points);
  std::vector<std::array<VertexId, 4>> want, got;
  for (VertexId v : owned)
    for (CellId c : global.cells_around(v)) want.push_back(global.cell_v[c]);
  for (VertexId q = 0; q < td.global.size(); ++q)
    if (td.owned[q])
      for (CellId c : td.dt.cells_around(q)) {
        std::array<VertexId, 4> g;
        for (int k = 0; k < 4; ++k)
          g[k] = td.dt.cell_v[c][k] == td.dt.infinite_vertex() ? VertexId(points.size()) : td.global[td.dt.cell_v[c][k]];
        got.push_back(g);
      }
  std::sort(want.begin(), want.end()), want.erase(std::unique(want.begin(), want.end()), want.end());
  std::sort(got.begin(), got.end()), got.erase(std::unique(got.begin(), got.end()), got.end());
  EXPECT_EQ(got, want);
}
}  // namespace

TEST(TiledBc0, RandomCubeAndSheetEqualOneTile) {
  std::uint64_t seed = 11;
  std::vector<Point3> cube, sheet;
  for (int i = 0; i < 3000; ++i) {
    cube.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
    sheet.push_back({synth::uniform01(seed), synth::uniform01(seed), 0.02 * synth::uniform01(seed)});
  }
  expect_tiles_exact(canonical(cube), "cube");
  expect_tiles_exact(canonical(sheet), "sheet");
}

TEST(TiledBc0, RegularGridWithCosphericalPointsEqualsOneTile) {
  std::vector<Point3> grid;
  for (int x = 0; x < 12; ++x)
    for (int y = 0; y < 12; ++y)
      for (int z = 0; z < 12; ++z) grid.push_back({double(x), double(y), double(z)});
  expect_tiles_exact(canonical(grid), "grid", {1e18, 400, 60});
}

TEST(TiledBc0, TwoThreadsShuffledInputAndAnIndexThatDropsItsPagesGiveTheSameTriangles) {
  std::uint64_t seed = 5;
  std::vector<Point3> raw;
  for (int i = 0; i < 4000; ++i) {
    const double a = 6.283185307 * synth::uniform01(seed), b = 6.283185307 * synth::uniform01(seed);
    raw.push_back({(2 + std::cos(a)) * std::cos(b), (2 + std::cos(a)) * std::sin(b), std::sin(a)});
  }
  TilingOptions o;
  o.tile_size = 1.5;
  const TiledBc0 one = [&] {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    return tiled_local_bc0(canonical(raw), o);
  }();
  synth::shuffle(raw, 9);
  const TiledBc0 two = [&] {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    return tiled_local_bc0(canonical(raw), o);
  }();
  // The points' index with a one-byte cache: each page it gathers drops the others.
  o.index_cache_bytes = 1;
  const TiledBc0 dropping = [&] {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    return tiled_local_bc0(canonical(raw), o);
  }();
  EXPECT_GT(one.tiles, 8u);
  EXPECT_EQ(one.triangles, two.triangles);
  EXPECT_EQ(one.cells, two.cells);
  EXPECT_EQ(one.triangles, dropping.triangles);
  EXPECT_EQ(one.cells, dropping.cells);
  EXPECT_GT(dropping.index_points_gathered, two.index_points_gathered);
  EXPECT_LE(two.index_points_gathered, raw.size());  // without drops, each page once at most
  EXPECT_EQ(one.triangles, one_global_run(canonical(raw)).bc0);
}

TEST(TiledBc0, DefaultTileSizeKeepsEveryTileWithinItsPointsAndFlightBytesBoundTheTilesAtOnce) {
  std::uint64_t seed = 21;
  std::vector<Point3> raw;
  for (int i = 0; i < 6000; ++i)  // denser in one corner, so tiles differ in size
    raw.push_back({std::pow(synth::uniform01(seed), 2.0), synth::uniform01(seed), 0.3 * synth::uniform01(seed)});
  const std::vector<Point3> points = canonical(raw);
  EXPECT_EQ(default_tile_size(points, 6000), 0.0);
  for (std::size_t max_points : {3000u, 700u, 150u}) {
    const double side = default_tile_size(points, max_points);
    ASSERT_GT(side, 0.0);
    // Counted here, independently of the code under test: cubes of that side from the low corner.
    const Box3 box = bounding_box(points);
    std::map<std::array<long, 3>, std::size_t> count;
    std::size_t largest = 0;
    for (const Point3& p : points) {
      const std::array<long, 3> key{long(std::floor((p.x - box.lo[0]) / side)), long(std::floor((p.y - box.lo[1]) / side)),
                                    long(std::floor((p.z - box.lo[2]) / side))};
      largest = std::max(largest, ++count[key]);
    }
    EXPECT_LE(largest, max_points) << "side " << side;
    EXPECT_GT(largest, max_points / 16) << "side " << side << ": far smaller tiles than needed";
  }
  TilingOptions o;
  o.tile_size = default_tile_size(points, 700);
  o.flight_bytes = 1;  // less than any tile: one at a time
  o.classify = true;    // the closure and the classification claim the budget too
  std::vector<std::pair<std::string, std::size_t>> steps;  // (step, tiles done) as told
  o.step_progress = [&](const char* step, std::size_t done, std::size_t total) {
    EXPECT_GT(total, 1u);
    steps.push_back({step, done});
  };
  const TiledBc0 tiled = [&] {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    return tiled_local_bc0(points, o);
  }();
  EXPECT_EQ(tiled.tiles_in_flight, 1);
  // Each of the classification's passes tells every tile once, in order, the passes one after
  // the other.
  ASSERT_EQ(steps.size(), 3 * tiled.tiles);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].first, "classification, pass " + std::to_string(k / tiled.tiles + 1) + " of 3") << k;
    EXPECT_EQ(steps[k].second, k % tiled.tiles + 1) << k;
  }
  o.step_progress = {};
  EXPECT_LE(tiled.largest_tile, 700u);
  const Reference ref = one_global_run(points);
  const auto& one_tile = ref.bc0;
  EXPECT_EQ(tiled.triangles, one_tile);
  expect_classes_equal(tiled, ref, "one tile in flight");
  // Two in flight by their owned points, but their halos (several held per owned point at 700
  // a tile) claim more than that as they grow: tiles wait for each other, and nothing changes.
  o.flight_bytes = std::uint64_t(2 * kTileBytesPerOwnedPoint * double(tiled.largest_tile));
  const TiledBc0 two = [&] {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    return tiled_local_bc0(points, o);
  }();
  EXPECT_EQ(two.tiles_in_flight, 2);
  EXPECT_GE(double(two.flight_peak_bytes), kTileBytesPerHeldPoint * double(two.most_held) - 1)
      << "the claims do not count the points a tile holds";
  EXPECT_GT(double(two.local_points) / double(points.size()), 2.2) << "no tile outgrew its owned estimate";
  EXPECT_EQ(two.triangles, one_tile);
  expect_classes_equal(two, ref, "two tiles in flight");
}

TEST(TileDelaunay, ACellWhoseSphereHoldsAPointBeyondTheHaloIsNotCertified) {
  // A tile around the origin with no halo: the cells near its border have circumspheres that
  // reach points of the neighbouring region, so the first round cannot certify them; the
  // tile fetches those points and its owned stars become the global ones.
  std::uint64_t seed = 3;
  std::vector<Point3> raw;
  for (int i = 0; i < 2000; ++i) raw.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
  const std::vector<Point3> points = canonical(raw);
  const PointIndex buckets(points);
  const Box3 tile{{0.4, 0.4, 0.4}, {0.6, 0.6, 0.6}};
  const std::vector<VertexId> owned = points_in(points, tile);
  const TileDelaunay td = certified_tile_delaunay(points, buckets, tile, owned, 0.0);
  EXPECT_GE(td.rounds, 2);
  EXPECT_GT(td.global.size(), owned.size());
  expect_owned_stars_global(points, owned, td);
}

TEST(TileDelaunay, EachFallbackForSlowTilesKeepsTheCertificateAndDoublingTheFetchHoldsLessThanTheBox) {
  // A tilted plane of points (rounded, so nearly coplanar: nearly flat cells with huge spheres)
  // in a cloud. With the fallbacks of HaloRounds from the first rounds on, the owned stars are
  // still the global ones, and doubling the fetch per cell holds fewer points than doubling the
  // halo box (on a 2·10^7-point sample the box took in 365 534 points for a tile of 1 751).
  std::uint64_t seed = 11;
  std::vector<Point3> raw = tilted_plane(seed, 20000);
  for (int i = 0; i < 20000; ++i) raw.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed) * 2 - 1});
  const std::vector<Point3> points = canonical(raw);
  const PointIndex buckets(points);
  const Box3 tile{{0.45, 0.45, -1}, {0.55, 0.55, 1}};
  const std::vector<VertexId> owned = points_in(points, tile);
  const TileDelaunay plain = certified_tile_delaunay(points, buckets, tile, owned);
  const TileDelaunay fetch = certified_tile_delaunay(points, buckets, tile, owned, -1, {1, 2, 1000});
  const TileDelaunay box = certified_tile_delaunay(points, buckets, tile, owned, -1, {1, 1000, 2});
  for (const TileDelaunay* td : {&plain, &fetch, &box}) expect_owned_stars_global(points, owned, *td);
  EXPECT_GT(fetch.rounds, 2);
  EXPECT_GT(box.rounds, 2);
  EXPECT_LT(fetch.global.size(), box.global.size());
}

TEST(TileDelaunay, FlatCellsOnAPlaneWithNothingBeyondItAreCertifiedExactly) {
  // Rounded points on a tilted plane, a few far above it and none below: the nearly flat cells
  // on the plane have huge spheres that bulge below it, so they are final with empty spheres,
  // proved by the slab bound of the search (without it every point of the plane beyond the halo
  // was tested for each). Tiles on the plane, in its middle and at its edge.
  std::uint64_t seed = 13;
  std::vector<Point3> raw = tilted_plane(seed, 20000);
  for (int i = 0; i < 8; ++i) raw.push_back({synth::uniform01(seed), synth::uniform01(seed), 1.5});
  const std::vector<Point3> points = canonical(raw);
  const PointIndex buckets(points);
  for (const Box3& tile : {Box3{{0.45, 0.45, -1}, {0.55, 0.55, 2}}, Box3{{0.0, 0.3, -1}, {0.1, 0.4, 2}}}) {
    const std::vector<VertexId> owned = points_in(points, tile);
    ASSERT_GT(owned.size(), 100u);
    expect_owned_stars_global(points, owned, certified_tile_delaunay(points, buckets, tile, owned));
  }
}

TEST(TileDelaunay, EachCallStartsFromCleanMarksAlsoAfterOneThatThrew) {
  // The per-point marks are kept by the thread between tiles: a call after another point set,
  // and after a call that threw half way (a coplanar set), must give the same tile.
  std::uint64_t seed = 5;
  std::vector<Point3> raw, flat_raw;
  for (int i = 0; i < 1500; ++i) raw.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
  for (int i = 0; i < 1500; ++i) flat_raw.push_back({synth::uniform01(seed), synth::uniform01(seed), 0.0});
  const std::vector<Point3> points = canonical(raw), flat = canonical(flat_raw);
  ASSERT_EQ(points.size(), flat.size());  // the same size: the thread's array is reused as is
  const PointIndex buckets(points), flat_buckets(flat);
  const Box3 tile{{0.3, 0.3, 0.3}, {0.7, 0.7, 0.7}};
  const std::vector<VertexId> owned = points_in(points, tile);
  const TileDelaunay first = certified_tile_delaunay(points, buckets, tile, owned, 0.0);
  const Box3 flat_tile{{0.3, 0.3, -1}, {0.7, 0.7, 1}};
  EXPECT_THROW(certified_tile_delaunay(flat, flat_buckets, flat_tile, points_in(flat, flat_tile), 0.0), InputError);
  const TileDelaunay again = certified_tile_delaunay(points, buckets, tile, owned, 0.0);
  const TileDelaunay third = certified_tile_delaunay(points, buckets, tile, owned, 0.0);
  for (const TileDelaunay* t : {&again, &third}) {
    EXPECT_EQ(t->global, first.global);
    EXPECT_EQ(t->owned, first.owned);
    EXPECT_EQ(t->dt.cell_v, first.dt.cell_v);
    EXPECT_EQ(t->rounds, first.rounds);
  }
}

TEST(TiledBc0, SharedMeshesAndTheirSubsetsEqualOneTile) {
  const std::string dir = test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data not found";
  for (const char* name : {"knot", "elephant", "fandisk", "triceratops"}) {
    const MeshData mesh = read_mesh_file(dir + "/3d/" + name + ".off", true);
    expect_tiles_exact(canonical(mesh.vertices), name);
    expect_tiles_exact(canonical(synth::vertex_variant(mesh.vertices, 0.02, 0.0, 1)), std::string(name) + " 2%",
                       {1e18, 200, 40});
  }
}

}  // namespace ishape

namespace ishape {
TEST(TiledBc0, DenseAndNonUniformSurfaceSamplesEqualOneTile) {
  // The cases where halos matter most: points on a surface, whose stars span the solid.
  const std::string dir = test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data not found";
  const MeshData elephant = read_mesh_file(dir + "/3d/elephant.off", true);
  expect_tiles_exact(canonical(synth::sample_surface(elephant, 200000, 1, 0, 1)), "200k elephant samples",
                     {1e18, 8000});
  const MeshData knot = read_mesh_file(dir + "/3d/knot.off", true);
  expect_tiles_exact(canonical(synth::sample_surface(knot, 30000, 20, 0, 3)), "30k knot samples, non-uniform 20",
                     {1e18, 3000, 500});
}
}  // namespace ishape
