// Conforming (Algorithm 12) on configurations whose non-conforming entities are known by hand —
// one for each property of thesis §5.5.2 — and its deflated edges and vertices checked against
// the separate BC0 classification on sampled surfaces.
#include "ishape/recon3d/conform3d.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dt3_util.h"
#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/io/read_mesh.h"
#include "ishape/label/classify_bc0.h"
#include "ishape/recon3d/label_state3d.h"
#include "ishape/synth/curves2d.h"
#include "ishape/synth/vertex_variants.h"

namespace ishape {

namespace {
FlatDt3 triangulate(std::vector<Point3> raw) {
  return delaunay_3d(canonicalize(std::move(raw), 3).points, 1);
}

VertexId vertex_at(const FlatDt3& dt, Point3 p) {
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (dt.points[v].x == p.x && dt.points[v].y == p.y && dt.points[v].z == p.z) return v;
  ADD_FAILURE() << "no vertex at (" << p.x << ", " << p.y << ", " << p.z << ")";
  return kNone;
}

TriangleId triangle_of(const FlatDt3& dt, std::array<VertexId, 3> v) {
  std::sort(v.begin(), v.end());
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (dt.tri_v[t] == v) return t;
  ADD_FAILURE() << "no triangle " << v[0] << " " << v[1] << " " << v[2];
  return kNone;
}

CellId cell_of(const FlatDt3& dt, std::array<VertexId, 4> v) {
  std::sort(v.begin(), v.end());
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    auto w = dt.cell_v[c];
    std::sort(w.begin(), w.end());
    if (w == v) return c;
  }
  ADD_FAILURE() << "no cell";
  return kNone;
}

void wall_cell(const FlatDt3& dt, CellId c, std::vector<std::uint8_t>& wall) {
  for (TriangleId t : dt.cell_t[c])
    if (t != kNone) wall[t] = 1;
}

// Non-conforming entities left, by an explicit scan of the flags.
std::size_t nonconforming_left(const FlatDt3& dt, const std::vector<std::uint8_t>& wall) {
  const ConformityFlags f = conformity_flags(dt, wall, flood_outside(dt, wall));
  std::size_t n = 0;
  for (auto x : f.edge) n += (x & kEdgePinched) != 0;
  for (auto x : f.vertex) n += (x & (kVertexIsolated | kVertexNoUmbrella)) != 0;
  return n;
}

// An octahedron around the z axis: the axis (0,0,±1) is its shortest diagonal, so its Delaunay
// triangulation is the four cells around the axis, A B C D between equator points 0-1, 1-2, 2-3, 3-0.
struct Octahedron {
  FlatDt3 dt;
  VertexId bottom, top;
  std::array<VertexId, 4> equator;
  CellId cell(int i) const { return cell_of(dt, {bottom, top, equator[i], equator[(i + 1) % 4]}); }
  TriangleId page(int i) const { return triangle_of(dt, {bottom, top, equator[i]}); }
};
Octahedron octahedron() {
  const double r = 1.3;
  const std::vector<Point3> p{{0, 0, -1}, {0, 0, 1}, {r, 0, 0}, {0, r, 0}, {-r, 0, 0}, {0, -r, 0}};
  Octahedron o{triangulate(p), 0, 0, {}};
  o.bottom = vertex_at(o.dt, p[0]), o.top = vertex_at(o.dt, p[1]);
  for (int i = 0; i < 4; ++i) o.equator[i] = vertex_at(o.dt, p[2 + i]);
  return o;
}
}  // namespace

TEST(Conform3d, TwoCellsOnOneEdgeOnlyArePinchedThereAndTheCellsBetweenThemFillIt) {
  // Property 2: walls = the faces of A and C, opposite across the axis. Around the axis the
  // cells alternate inside A, outside B, inside C, outside D: the axis lies in two closed
  // components and the deflated part. Its 1-neighbourhood on the hull is all six points, which
  // span B and D: the first loop fills both and the axis is interior.
  const Octahedron o = octahedron();
  ASSERT_EQ(o.dt.num_cells(), 4u + 8u);
  std::vector<std::uint8_t> wall(o.dt.num_triangles(), 0);
  wall_cell(o.dt, o.cell(0), wall);
  wall_cell(o.dt, o.cell(2), wall);
  const ConformityFlags f = conformity_flags(o.dt, wall, flood_outside(o.dt, wall));
  const EdgeId axis = find_edge(o.dt, o.bottom, o.top);
  for (EdgeId e = 0; e < o.dt.num_edges(); ++e)
    EXPECT_EQ(f.edge[e], e == axis ? kEdgeDeflated | kEdgePinched : 0) << e;
  for (VertexId v = 0; v < o.dt.num_vertices(); ++v) EXPECT_EQ(f.vertex[v], 0) << v;

  const Conforming3d r = conform_3d(o.dt, wall);
  EXPECT_EQ(r.pinched_edges, 1u);
  EXPECT_EQ(r.isolated_vertices + r.no_umbrella_vertices, 0u);
  EXPECT_EQ(r.hull_cells, 2u);
  EXPECT_EQ(r.addable_cells + r.star_cells, 0u);
  EXPECT_EQ(r.repaired, 1u);
  EXPECT_EQ(r.left, 0u);
  const std::vector<std::uint8_t> outside = flood_outside(o.dt, wall);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(outside[o.cell(i)]) << i;
  EXPECT_EQ(nonconforming_left(o.dt, wall), 0u);
}

TEST(Conform3d, ThreeDeflatedPagesOnOneEdgeHaveNoUmbrellaAndTheSpannedCellsFillThem) {
  // Property 3: walls = three triangles on the axis (to equator points 0, 1, 2), all with the
  // outside on both sides. In the link of either axis end the pages are three link edges at the
  // other end: no umbrella holds them. Their 1-neighbourhood spans A and B (not C, D, which
  // need equator point 3): the first loop fills them, page 1 becomes interior, pages 0 and 2
  // surface.
  const Octahedron o = octahedron();
  std::vector<std::uint8_t> wall(o.dt.num_triangles(), 0);
  for (int i = 0; i < 3; ++i) wall[o.page(i)] = 1;
  const ConformityFlags f = conformity_flags(o.dt, wall, flood_outside(o.dt, wall));
  for (VertexId v = 0; v < o.dt.num_vertices(); ++v) {
    const bool axis_end = v == o.bottom || v == o.top;
    EXPECT_EQ((f.vertex[v] & kVertexNoUmbrella) != 0, axis_end) << v;
    EXPECT_FALSE(f.vertex[v] & kVertexIsolated) << v;
  }
  EXPECT_EQ(f.edge[find_edge(o.dt, o.bottom, o.top)], kEdgeDeflated);

  const Conforming3d r = conform_3d(o.dt, wall);
  EXPECT_EQ(r.no_umbrella_vertices, 2u);
  EXPECT_EQ(r.pinched_edges + r.isolated_vertices, 0u);
  EXPECT_EQ(r.hull_cells, 2u);
  EXPECT_EQ(r.addable_cells + r.star_cells, 0u);
  const std::vector<std::uint8_t> outside = flood_outside(o.dt, wall);
  EXPECT_FALSE(outside[o.cell(0)]);
  EXPECT_FALSE(outside[o.cell(1)]);
  EXPECT_TRUE(outside[o.cell(2)]);
  EXPECT_TRUE(outside[o.cell(3)]);
  EXPECT_EQ(nonconforming_left(o.dt, wall), 0u);
}

TEST(Conform3d, ABeltAroundAVertexLeavesItIsolatedAndCapCellsFillItByTheSmallestSum) {
  // Property 1: a centre point inside two rings of six (an antiprism) and two poles, all near
  // the unit sphere, so every cell is a cone from the centre over a hull facet. Walls = the
  // boundary of the belt of cells over the antiprism's side: around the centre the outside is
  // two caps that touch nowhere — a deflated vertex on no deflated edge. The hull of its
  // 1-neighbourhood (the rings) spans no outside cell, so the second loop fills cap cells.
  std::vector<Point3> p{{0, 0, 0}, {0, 0, 1.0}, {0, 0, -1.01}};
  for (int i = 0; i < 6; ++i) {
    const double a = i * M_PI / 3, b = a + M_PI / 6, ru = 1 + 0.003 * i, rl = 0.995 + 0.002 * i;
    p.push_back({ru * 0.866 * std::cos(a), ru * 0.866 * std::sin(a), ru * 0.5});
    p.push_back({rl * 0.866 * std::cos(b), rl * 0.866 * std::sin(b), -rl * 0.5});
  }
  const FlatDt3 dt = triangulate(p);
  const VertexId centre = vertex_at(dt, p[0]), north = vertex_at(dt, p[1]), south = vertex_at(dt, p[2]);
  auto has = [&](CellId c, VertexId v) {
    const auto& w = dt.cell_v[c];
    return std::find(w.begin(), w.end(), v) != w.end();
  };
  std::vector<std::uint8_t> wall(dt.num_triangles(), 0);
  std::size_t belt = 0, caps = 0;
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    if (dt.is_infinite(c)) continue;
    ASSERT_TRUE(has(c, centre));
    if (has(c, north) || has(c, south)) ++caps;
    else wall_cell(dt, c, wall), ++belt;
  }
  ASSERT_EQ(belt, 12u);
  ASSERT_EQ(caps, 12u);
  const ConformityFlags f = conformity_flags(dt, wall, flood_outside(dt, wall));
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    EXPECT_EQ(f.vertex[v], v == centre ? kVertexDeflated | kVertexIsolated : 0) << v;
  for (EdgeId e = 0; e < dt.num_edges(); ++e) EXPECT_EQ(f.edge[e], 0) << e;

  const std::vector<std::uint8_t> before = flood_outside(dt, wall);
  const Conforming3d r = conform_3d(dt, wall);
  EXPECT_EQ(r.isolated_vertices, 1u);
  EXPECT_EQ(r.pinched_edges + r.no_umbrella_vertices, 0u);
  EXPECT_EQ(r.hull_cells, 0u);
  EXPECT_GE(r.addable_cells, 1u);
  EXPECT_EQ(r.left, 0u);
  const std::vector<std::uint8_t> after = flood_outside(dt, wall);
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    if (before[c] && !after[c]) {
      EXPECT_TRUE(has(c, north) || has(c, south)) << "filled a belt cell";
    }
  }
  EXPECT_EQ(nonconforming_left(dt, wall), 0u);
}

TEST(Conform3d, DeflatedEdgesAndVerticesAgreeWithTheBc0ClassificationAndRepairLeavesNone) {
  // The flags' deflated edges and vertices against classify_bc0 (a separate implementation of
  // the same definitions: ring walks and union-finds over the whole triangulation) on BC0 of a
  // noisy torus sample and of the shared meshes' vertex sets; then every repair ends conforming.
  std::vector<std::vector<Point3>> inputs;
  std::uint64_t seed = 11;
  std::vector<Point3> torus;
  for (int i = 0; i < 1500; ++i) {
    const double u = synth::uniform01(seed) * 2 * M_PI, v = synth::uniform01(seed) * 2 * M_PI;
    const double rr = 0.3 + 0.01 * (synth::uniform01(seed) - 0.5);
    torus.push_back({(1 + rr * std::cos(v)) * std::cos(u), (1 + rr * std::cos(v)) * std::sin(u),
                     rr * std::sin(v)});
  }
  inputs.push_back(std::move(torus));
  for (const std::string& mesh : test::shared_3d_meshes())
    for (double keep : {1.0, 0.1}) inputs.push_back(synth::vertex_variant(read_mesh_file(mesh, false).vertices, keep, 0, 1));
  std::size_t found = 0;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const FlatDt3 dt = triangulate(inputs[k]);
    const std::vector<TriangleId> bc = local_bc0(dt, spanning_triangles(dt, all_triangles(dt)));
    std::vector<std::uint8_t> wall(dt.num_triangles(), 0);
    for (TriangleId t : bc) wall[t] = 1;
    const Bc0Classification cls = classify_bc0(dt, bc);
    const ConformityFlags f = conformity_flags(dt, wall, flood_outside(dt, wall));
    ASSERT_EQ(flood_outside(dt, wall), cls.outside);
    for (EdgeId e = 0; e < dt.num_edges(); ++e)
      ASSERT_EQ((f.edge[e] & kEdgeDeflated) != 0, cls.edge_deflated[e] != 0) << "input " << k;
    for (VertexId v = 0; v < dt.num_vertices(); ++v)
      ASSERT_EQ((f.vertex[v] & kVertexDeflated) != 0, cls.outside_groups[v] > 1) << "input " << k;
    const Conforming3d r = conform_3d(dt, wall);
    found += r.found();
    EXPECT_EQ(r.left, 0u) << "input " << k;
    EXPECT_EQ(nonconforming_left(dt, wall), 0u) << "input " << k;
    for (TriangleId t : bc) EXPECT_TRUE(wall[t]);  // walls are only ever added
  }
  EXPECT_GT(found, 0u);  // the inputs do exercise the repair
}

}  // namespace ishape
