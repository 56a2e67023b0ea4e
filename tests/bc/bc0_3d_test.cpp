// BC0 in 3D: the invariants of ALGORITHMS.md §3.2 on the shared meshes' vertex sets, the greedy
// form against the plain Algorithm 2 oracle, order and thread independence, degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "dt3_check.h"
#include "dt3_util.h"
#include "ishape/bc/greedy_bc0.h"
#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/core/errors.h"
#include "ishape/core/union_find.h"
#include "ishape/io/read_mesh.h"
#include "ishape/synth/curves2d.h"
#include "ishape/synth/surface_sample.h"

namespace ishape {

namespace {
// The invariants every boundary complex has, checked from the triangle list alone (plus a fresh
// CGAL triangulation for "is a Delaunay triangle").
void expect_boundary_complex(const FlatDt3& dt, const std::vector<TriangleId>& bc) {
  std::vector<int> on_vertex(dt.num_vertices(), 0);
  std::map<std::array<VertexId, 2>, int> per_edge;
  UnionFind uf(dt.num_vertices());
  std::vector<std::array<VertexId, 3>> tris;
  for (TriangleId t : bc) {
    const auto v = dt.tri_v[t];
    tris.push_back(v);
    for (VertexId x : v) ++on_vertex[x];
    ++per_edge[{v[0], v[1]}], ++per_edge[{v[0], v[2]}], ++per_edge[{v[1], v[2]}];
    uf.unite(v[0], v[1]), uf.unite(v[0], v[2]);
  }
  int lonely = 0, thin = 0;
  for (int c : on_vertex) lonely += c == 0;
  for (const auto& [e, c] : per_edge) thin += c < 2;
  EXPECT_EQ(lonely, 0) << "points on no BC0 triangle";
  EXPECT_EQ(thin, 0) << "BC0 edges with fewer than 2 BC0 triangles";
  EXPECT_EQ(uf.components(), 1u) << "BC0 is not connected";
  const auto delaunay = test::are_delaunay_facets(dt.points, tris);
  EXPECT_EQ(std::count(delaunay.begin(), delaunay.end(), false), 0) << "non-Delaunay triangles";
}

FlatDt3 dt_of(std::vector<Point3> raw, int threads = 1) {
  return delaunay_3d(canonicalize(std::move(raw), 3).points, threads);
}

std::vector<Point3> grid(int k) {
  std::vector<Point3> p;
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y)
      for (int z = 0; z < k; ++z) p.push_back({double(x), double(y), double(z)});
  return p;
}

std::vector<Point3> shuffled(std::vector<Point3> p, std::uint64_t seed) {
  synth::shuffle(p, seed);
  return p;
}
}  // namespace

TEST(Bc0_3d, SharedMeshesBothDefinitionsAreBoundaryComplexes) {
  const auto files = test::shared_3d_meshes();
  if (files.empty()) GTEST_SKIP() << "../shared/data/3d not found (set ISHAPE_SHARED_DATA)";
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const FlatDt3 dt = delaunay_3d(read_points(f).points);
    const auto s = spanning_triangles(dt, all_triangles(dt));
    const auto local = local_bc0(dt, s);
    const auto greedy = greedy_bc0(dt, s);
    expect_boundary_complex(dt, local);
    expect_boundary_complex(dt, greedy);
    // The greedy BC0 is contained in the local one.
    EXPECT_TRUE(std::includes(local.begin(), local.end(), greedy.begin(), greedy.end()));
    // S-then-closure equals the plain one-queue Algorithm 2.
    EXPECT_EQ(greedy, greedy_bc0_reference(dt));
    // The closure does not depend on the worklist order.
    for (std::uint64_t order : {1, 2, 3}) EXPECT_EQ(local_bc0(dt, s, order), local);
    std::printf("[ bc0 3d ] %s: %u points, |S| %zu, greedy %zu, local %zu (%.3f)\n",
                std::filesystem::path(f).filename().c_str(), dt.num_vertices(), s.size(),
                greedy.size(), local.size(), double(local.size()) / double(greedy.size()));
  }
}

TEST(Bc0_3d, PointsSampledFromSharedMeshesGiveBoundaryComplexes) {
  const auto files = test::shared_3d_meshes();
  if (files.empty()) GTEST_SKIP() << "../shared/data/3d not found (set ISHAPE_SHARED_DATA)";
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const MeshData mesh = read_mesh_file(f, true);
    // Non-uniform (factor 3) and slightly noisy, as scans are.
    const auto pts = synth::sample_surface(mesh, 3000, 3, 0.0005, 17);
    const FlatDt3 dt = dt_of(pts);
    const auto s = spanning_triangles(dt, all_triangles(dt));
    const auto local = local_bc0(dt, s), greedy = greedy_bc0(dt, s);
    expect_boundary_complex(dt, local);
    expect_boundary_complex(dt, greedy);
    EXPECT_TRUE(std::includes(local.begin(), local.end(), greedy.begin(), greedy.end()));
    EXPECT_EQ(greedy, greedy_bc0_reference(dt));
  }
}

TEST(Bc0_3d, SameTrianglesForShuffledInputAndTwoThreads) {
  std::vector<Point3> p;
  std::uint64_t seed = 5;
  for (int i = 0; i < 3000; ++i) {  // a noisy sphere shell
    const double u = synth::uniform01(seed) * 2 - 1, a = synth::uniform01(seed) * 6.283185307179586;
    const double r = 1 + 0.02 * synth::uniform01(seed), s = std::sqrt(1 - u * u);
    p.push_back({r * s * std::cos(a), r * s * std::sin(a), r * u});
  }
  const FlatDt3 one = dt_of(p);
  const auto bc_one = local_bc0(one, spanning_triangles(one, all_triangles(one)));
  const auto hash = test::triangle_set_hash(one, bc_one);
  const FlatDt3 two = dt_of(shuffled(p, 9), 2);
  const auto bc_two = local_bc0(two, spanning_triangles(two, all_triangles(two)));
  EXPECT_EQ(test::triangle_set_hash(two, bc_two), hash);
  EXPECT_EQ(bc_two.size(), bc_one.size());
  const auto greedy_one = greedy_bc0(one, spanning_triangles(one, all_triangles(one)));
  const auto greedy_two = greedy_bc0(two, spanning_triangles(two, all_triangles(two)));
  EXPECT_EQ(test::triangle_set_hash(one, greedy_one), test::triangle_set_hash(two, greedy_two));
}

// Ids are canonical: the flat arrays do not depend on input order or thread count (later stages
// break ties by id).
TEST(FlatDt3, IdsAreCanonicalForShuffledInputAndTwoThreads) {
  std::vector<Point3> p;
  std::uint64_t seed = 11;
  for (int i = 0; i < 4000; ++i)
    p.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
  const FlatDt3 one = dt_of(p), two = dt_of(shuffled(p, 4), 2);
  ASSERT_EQ(one.num_cells(), two.num_cells());
  for (CellId c = 0; c < one.num_cells(); ++c) {
    auto a = one.cell_v[c], b = two.cell_v[c];
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a, b) << "cell " << c;
    if (c > 0) {
      auto prev = one.cell_v[c - 1];
      std::sort(prev.begin(), prev.end());
      ASSERT_LT(prev, a) << "cells not in sorted-tuple order at " << c;
    }
  }
  EXPECT_EQ(one.tri_v, two.tri_v);
  EXPECT_EQ(one.tri_c, two.tri_c);
  EXPECT_EQ(one.tri_e, two.tri_e);
  EXPECT_EQ(one.edge_v, two.edge_v);
  EXPECT_EQ(one.edge_tris, two.edge_tris);
  EXPECT_EQ(one.vertex_cells, two.vertex_cells);
}

// cell_edge reads a facet's edges; find_edge searches the sorted edge list: the same ids.
TEST(FlatDt3, CellEdgeIsTheEdgeFindEdgeFinds) {
  std::vector<Point3> raw;
  std::uint64_t seed = 17;
  for (int i = 0; i < 400; ++i) raw.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
  const FlatDt3 dt = dt_of(raw);
  std::size_t checked = 0;
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    if (dt.is_infinite(c)) continue;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        if (i == j) continue;
        ASSERT_EQ(cell_edge(dt, c, i, j), find_edge(dt, dt.cell_v[c][i], dt.cell_v[c][j])) << c << " " << i << " " << j;
        ++checked;
      }
  }
  EXPECT_GT(checked, 10000u);
}

TEST(Bc0_3d, RegularGridManyCosphericalPoints) {
  const auto p = grid(6);
  const FlatDt3 dt = dt_of(p);
  const auto s = spanning_triangles(dt, all_triangles(dt));
  const auto local = local_bc0(dt, s);
  expect_boundary_complex(dt, local);
  expect_boundary_complex(dt, greedy_bc0(dt, s));
  EXPECT_EQ(greedy_bc0(dt, s), greedy_bc0_reference(dt));
  // Symbolic perturbation makes the triangulation, hence BC0, independent of order and threads.
  const FlatDt3 other = dt_of(shuffled(p, 3), 2);
  EXPECT_EQ(test::triangle_set_hash(other, local_bc0(other, spanning_triangles(other, all_triangles(other)))),
            test::triangle_set_hash(dt, local));
}

TEST(Bc0_3d, CubeCornersAndDuplicates) {
  std::vector<Point3> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  for (int i = 0; i < 8; ++i) p.push_back(p[i]);  // every corner twice
  const PointSet set = canonicalize(p, 3);
  EXPECT_EQ(set.points.size(), 8u);
  EXPECT_EQ(set.duplicates_merged, 8u);
  const FlatDt3 dt = delaunay_3d(set.points);
  const auto s = spanning_triangles(dt, all_triangles(dt));
  expect_boundary_complex(dt, local_bc0(dt, s));
  EXPECT_EQ(greedy_bc0(dt, s), greedy_bc0_reference(dt));
}

TEST(Bc0_3d, TetrahedronBc0IsItsBoundary) {
  const FlatDt3 dt = dt_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_EQ(dt.num_cells(), 5u);  // one finite, four infinite
  EXPECT_EQ(dt.num_triangles(), 4u);
  const auto s = spanning_triangles(dt, all_triangles(dt));
  EXPECT_EQ(s.size(), 2u);  // the first triangle spans three vertices, the second the fourth
  EXPECT_EQ(local_bc0(dt, s).size(), 4u);
  EXPECT_EQ(greedy_bc0(dt, s).size(), 4u);
}

TEST(Bc0_3d, CoplanarAndCollinearSetsAreRejected) {
  EXPECT_THROW(dt_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 3, 0}}), InputError);
  EXPECT_THROW(dt_of({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}), InputError);
  EXPECT_THROW(dt_of({{0, 0, 0}, {1, 1, 1}, {2, 2, 5}}), InputError);
}

}  // namespace ishape
