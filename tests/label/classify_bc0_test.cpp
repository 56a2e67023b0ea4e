// Classification of BC0 in 3D on configurations whose labels can be worked out by hand.
#include "ishape/label/classify_bc0.h"

#include <gtest/gtest.h>

#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/core/canonical_points.h"
#include "dt3_util.h"
#include "ishape/synth/curves2d.h"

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

}  // namespace ishape
