// The mesh checks behind `ishape inspect`, on the ground-truth meshes and on meshes broken on
// purpose (a hole, a non-manifold edge, a pinched vertex, a flipped face, an intersection).
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "dt3_util.h"
#include "ishape/io/read_mesh.h"
#include "ishape/mesh/mesh_geometry.h"
#include "ishape/mesh/mesh_topology.h"

namespace ishape {

namespace {
// A tetrahedron with outward faces.
MeshData tetrahedron() {
  MeshData m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}
}  // namespace

TEST(MeshCheck, GroundTruthMeshesAreClosedManifoldsOfTheListedGenus) {
  const auto files = test::shared_3d_meshes();
  if (files.empty()) GTEST_SKIP() << "../shared/data/3d not found (set ISHAPE_SHARED_DATA)";
  const std::map<std::string, long long> genus = {
      {"knot.off", 1}, {"elephant.off", 3}, {"triceratops.off", 0}, {"fandisk.off", 0}};
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const MeshData m = read_mesh_file(f, true);
    const MeshTopology t = mesh_topology(m);
    EXPECT_TRUE(t.closed);
    EXPECT_TRUE(t.manifold);
    EXPECT_TRUE(t.consistently_oriented);
    EXPECT_EQ(t.components, 1u);
    const auto name = std::filesystem::path(f).filename().string();
    ASSERT_TRUE(t.genus.has_value());
    EXPECT_EQ(*t.genus, genus.at(name));
    EXPECT_EQ(self_intersecting_pairs(m), 0u);
    EXPECT_TRUE(uninterpolated_points(m, m.vertices).empty());
    const auto c = compare_with_ground_truth(m, m, 2000);
    EXPECT_EQ(c.recall, 1.0);
    EXPECT_LT(c.hausdorff_relative, 1e-12);
  }
}

TEST(MeshCheck, TetrahedronIsAGenusZeroSphere) {
  const MeshTopology t = mesh_topology(tetrahedron());
  EXPECT_TRUE(t.closed && t.manifold && t.consistently_oriented);
  EXPECT_EQ(t.euler_characteristic, 2);
  EXPECT_EQ(*t.genus, 0);
}

TEST(MeshCheck, HoleIsDetected) {
  MeshData m = tetrahedron();
  m.triangles.pop_back();
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.boundary_edges, 3u);
  EXPECT_FALSE(t.closed);
  EXPECT_FALSE(t.genus.has_value());
}

TEST(MeshCheck, NonManifoldEdgeIsDetected) {
  MeshData m = tetrahedron();
  m.vertices.push_back({1, 1, -1});
  m.triangles.push_back({0, 1, 4});  // a fin on edge 0-1: three faces there
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_FALSE(t.manifold);
}

TEST(MeshCheck, PinchedVertexIsDetected) {
  MeshData m = tetrahedron();
  // A second tetrahedron sharing only vertex 3.
  const VertexId b = VertexId(m.vertices.size());
  m.vertices.push_back({0, 0, 2}), m.vertices.push_back({1, 0, 2}), m.vertices.push_back({0, 1, 2});
  m.triangles.push_back({3, b, b + 1}), m.triangles.push_back({3, b + 2, b});
  m.triangles.push_back({3, b + 1, b + 2}), m.triangles.push_back({b, b + 2, b + 1});
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.non_manifold_vertices, 1u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.components, 2u);  // components are edge-connected
}

TEST(MeshCheck, DuplicateAndDegenerateFacesAreCounted) {
  MeshData m = tetrahedron();
  const auto f = m.triangles[1];
  m.triangles.push_back({f[1], f[2], f[0]});  // the same corners, rotated
  m.triangles.push_back({f[2], f[1], f[0]});  // and reversed
  m.triangles.push_back({0, 0, 1});           // a repeated corner
  const MeshTopology t = mesh_topology(m);
  EXPECT_EQ(t.duplicate_faces, 2u);
  EXPECT_EQ(t.degenerate_faces, 1u);
  EXPECT_EQ(t.non_manifold_edges, 3u);  // f's edges carry three faces each
  EXPECT_FALSE(t.genus.has_value());
}

TEST(MeshCheck, FlippedFaceIsNotConsistentlyOriented) {
  MeshData m = tetrahedron();
  std::swap(m.triangles[0][0], m.triangles[0][1]);
  EXPECT_FALSE(mesh_topology(m).consistently_oriented);
}

TEST(MeshCheck, SelfIntersectionsAreFound) {
  MeshData m;
  // Two triangles crossing through each other, plus one touching only at a shared vertex.
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, 1.5, 1},
                {0, 0, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_EQ(self_intersecting_pairs(m), 1u);
  MeshData fan;  // two faces sharing vertex 0 only, not crossing
  fan.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0.5}, {0, -1, 0.5}};
  fan.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ(self_intersecting_pairs(fan), 0u);
  MeshData folded;  // two coplanar faces sharing an edge and folded onto each other
  folded.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.4, 0}};
  folded.triangles = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_EQ(self_intersecting_pairs(folded), 1u);
}

TEST(MeshCheck, UninterpolatedPointsAndRecall) {
  MeshData m = tetrahedron();
  std::vector<Point3> pts = {{0, 0, 0}, {5, 5, 5}, {0, 0, 1}};
  EXPECT_EQ(uninterpolated_points(m, pts), (std::vector<std::size_t>{1}));
  MeshData half = m;
  half.triangles.resize(2);
  const auto c = compare_with_ground_truth(half, m, 1000);
  EXPECT_DOUBLE_EQ(c.recall, 0.5);
  EXPECT_DOUBLE_EQ(c.precision, 1.0);
  EXPECT_GT(c.hausdorff_relative, 0.0);
}

TEST(MeshCheck, ReadsFacesFromEveryFormat) {
  const std::string dir = test::temp_dir("mesh_formats");
  std::ofstream(dir + "/t.off") << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream(dir + "/t.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1/1 2/2 4/4\nf -4 -1 -2\nf 2 3 4\n";
  std::ofstream(dir + "/q.off") << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  for (const char* f : {"/t.off", "/t.obj"}) {
    const MeshTopology t = mesh_topology(read_mesh_file(dir + f, true));
    EXPECT_TRUE(t.closed && t.manifold && t.consistently_oriented) << f;
  }
  const MeshData q = read_mesh_file(dir + "/q.off", true);
  EXPECT_EQ(q.triangles.size(), 2u);
  EXPECT_EQ(q.polygons_split, 1u);
}

}  // namespace ishape
