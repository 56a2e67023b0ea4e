// Classification of BC0 in 3D on configurations whose labels can be worked out by hand.
#include "ishape/label/classify_bc0.h"

#include <gtest/gtest.h>

#include "ishape/bc/greedy_bc0.h"
#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/core/canonical_points.h"
#include "dt3_util.h"
#include "classify_bc0_reference.h"
#include "ishape/io/read_mesh.h"
#include "ishape/synth/curves2d.h"
#include "ishape/synth/vertex_variants.h"
#include "test_paths.h"
#include "expect_same_classes.h"

namespace ishape {

namespace {
struct Classified {
  FlatDt3 dt;
  std::vector<TriangleId> bc;
  Bc0Classification cls;
};
Classified run(std::vector<Point3> raw) {
  Classified r;
  r.dt = delaunay_3d(canonicalize(std::move(raw), 3).points);
  r.bc = local_bc0(r.dt, spanning_triangles(r.dt, all_triangles(r.dt)));
  r.cls = classify_bc0(r.dt, r.bc);
  return r;
}
}  // namespace

TEST(ClassifyBc0, TetrahedronIsOneClosedComponent) {
  // BC0 = the four faces: the finite cell is inside, every vertex has one umbrella.
  const Classified r = run({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_EQ(r.cls.outside_cells, 4u);
  EXPECT_EQ(r.cls.deflated_triangles, 0u);
  EXPECT_EQ(r.cls.deflated_edges, 0u);
  EXPECT_EQ(r.cls.deflated_vertices, 0u);
  for (auto u : r.cls.umbrellas) EXPECT_EQ(u, 1u);
  EXPECT_EQ(r.cls.deflated_components, 0u);
  EXPECT_EQ(r.cls.closed_components, 1u);
}

TEST(ClassifyBc0, TwoTetrahedraPinchedAtAVertex) {
  // Two small tetrahedra 10 apart. S joins them by a long triangle; its edges need second
  // triangles, which close one long cell onto a face of the first tetrahedron. So BC0 is two
  // closed components touching at one vertex of the second: a pinch, with two umbrellas but a
  // single outside group around it (not deflated).
  const Classified r = run({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                            {10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {10, 0, 1}});
  EXPECT_EQ(r.cls.closed_components, 2u);
  EXPECT_EQ(r.cls.deflated_triangles, 0u);
  EXPECT_EQ(r.cls.deflated_vertices, 0u);
  int pinched = 0;
  for (VertexId v = 0; v < r.dt.num_vertices(); ++v) {
    EXPECT_EQ(r.cls.outside_groups[v], 1u);
    pinched += r.cls.umbrellas[v] == 2;
  }
  EXPECT_EQ(pinched, 1);
}

TEST(ClassifyBc0, NoisySheetIsDeflated) {
  // A 6x6 grid with tiny z jitter: a sheet has the outside on both sides, so its triangles are
  // deflated and an inner vertex of it has two umbrellas (top and bottom).
  std::uint64_t seed = 1;
  std::vector<Point3> p;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y) p.push_back({double(x), double(y), 0.01 * synth::uniform01(seed)});
  const Classified r = run(p);
  EXPECT_GT(r.cls.deflated_triangles, 0u);
  EXPECT_GT(r.cls.deflated_vertices, 0u);
  EXPECT_GE(r.cls.deflated_components, 1u);
  int two_sided = 0;
  for (VertexId v = 0; v < r.dt.num_vertices(); ++v) two_sided += r.cls.umbrellas[v] >= 2;
  EXPECT_GT(two_sided, 0);
}

TEST(ClassifyBc0, PointInsideATetrahedronIsInterior) {
  // A big tetrahedron and a point near its centroid: BC0 closes the big faces; the center's
  // triangles to the corners are inside, so its umbrella count is 0 unless BC0 reaches it
  // from outside.
  const Classified r = run({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {2.5, 2.5, 2.5}});
  EXPECT_EQ(r.cls.deflated_triangles, 0u);
  for (VertexId v = 0; v < r.dt.num_vertices(); ++v)
    EXPECT_LE(r.cls.umbrellas[v], 1u) << "vertex " << v;
}

namespace {
// Every label and count of the fast classification equals the reference's (tests/support).
void expect_same_as_reference(const FlatDt3& dt, std::span<const TriangleId> bc, const std::string& what) {
  const Bc0Classification a = classify_bc0(dt, bc), b = test::classify_bc0_reference(dt, bc);
  EXPECT_EQ(a.outside, b.outside) << what;
  EXPECT_EQ(a.edge_deflated, b.edge_deflated) << what;
  test::expect_same_classes(a, b, what);
}
void expect_same_for_both_kinds(std::vector<Point3> raw, const std::string& what) {
  const FlatDt3 dt = delaunay_3d(canonicalize(std::move(raw), 3).points);
  const auto s = spanning_triangles(dt, all_triangles(dt));
  expect_same_as_reference(dt, local_bc0(dt, s), what + " (local)");
  expect_same_as_reference(dt, greedy_bc0(dt, s), what + " (greedy)");
  // A complex with many sheets, pinches and deflated edges: S alone plus its edges' smallest.
  expect_same_as_reference(dt, s, what + " (S only)");
}
}  // namespace

TEST(ClassifyBc0, SameLabelsAsTheReferenceOnRandomSets) {
  std::uint64_t seed = 7;
  for (int n : {5, 12, 40, 200, 2000}) {
    std::vector<Point3> cube, sheet;
    for (int i = 0; i < n; ++i) {
      cube.push_back({synth::uniform01(seed), synth::uniform01(seed), synth::uniform01(seed)});
      sheet.push_back({synth::uniform01(seed), synth::uniform01(seed), 0.01 * synth::uniform01(seed)});
    }
    expect_same_for_both_kinds(cube, "cube " + std::to_string(n));
    expect_same_for_both_kinds(sheet, "sheet " + std::to_string(n));
  }
}

TEST(ClassifyBc0, SameLabelsAsTheReferenceOnSharedMeshes) {
  const std::string dir = test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data not found";
  for (const char* name : {"knot", "elephant", "fandisk", "triceratops"}) {
    const MeshData mesh = read_mesh_file(dir + "/3d/" + name + ".off", true);
    expect_same_for_both_kinds(mesh.vertices, name);
    expect_same_for_both_kinds(synth::vertex_variant(mesh.vertices, 0.1, 0.0, 1), std::string(name) + " 10%");
    expect_same_for_both_kinds(synth::vertex_variant(mesh.vertices, 0.5, 0.002, 1), std::string(name) + " noisy");
  }
}

}  // namespace ishape
