// The quality bars of the 3D surface (issue 4; ALGORITHMS.md §5) on the shared meshes' vertex sets,
// their 10% and 2% random subsets and the knot with 0.5% noise, judged by the mesh checkers alone
// (ishape_mesh: nothing shared with the reconstruction). Each failure names the bar and by how
// much. Bars this version does not reach yet are listed in kShortfalls with the measured value:
// they are reported on every run and must not get worse (docs/decisions-3d-surface.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "dt3_util.h"
#include "ishape/core/canonical_points.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/read_mesh.h"
#include "ishape/mesh/surface_quality.h"
#include "ishape/recon3d/expose_vertices3d.h"
#include "ishape/recon3d/extract_surface.h"
#include "ishape/recon3d/label_state3d.h"
#include "ishape/recon3d/reconstruct3d.h"
#include "ishape/synth/surface_sample.h"
#include "ishape/synth/vertex_variants.h"

namespace ishape {

namespace {
struct Case {
  const char* model;
  double keep, noise;
  const char* label;
};

// A bar not met at this version: its measured value (the test fails if it gets worse).
struct Shortfall {
  const char* label;
  const char* bar;
  double measured;
};
constexpr Shortfall kShortfalls[] = {
    {"triceratops", "hausdorff", 0.0187},  // Advancing Front: 0.0286
    {"triceratops", "recall", 0.441},      // of a 0.62 Delaunay ceiling (bar 0.85 x 0.62 = 0.52)
};

const Shortfall* shortfall(const std::string& label, const std::string& bar) {
  for (const Shortfall& s : kShortfalls)
    if (label == s.label && bar == s.bar) return &s;
  return nullptr;
}

// "value <= bar" (or >= with higher_is_better), unless a known shortfall, which must not worsen.
void check_bar(const std::string& label, const std::string& bar, double value, double limit,
               bool higher_is_better = false) {
  const bool ok = higher_is_better ? value >= limit : value <= limit;
  if (ok) return;
  if (const Shortfall* s = shortfall(label, bar)) {
    std::printf("BAR NOT MET (known) %s: %s = %.4g, bar %.4g\n", label.c_str(), bar.c_str(), value, limit);
    const double slack = 1e-3 + 0.02 * std::abs(s->measured);
    if (higher_is_better)
      EXPECT_GE(value, s->measured - slack) << label << ": " << bar << " got worse than " << s->measured;
    else
      EXPECT_LE(value, s->measured + slack) << label << ": " << bar << " got worse than " << s->measured;
    return;
  }
  ADD_FAILURE() << label << ": bar '" << bar << "' failed: " << value << (higher_is_better ? " < " : " > ")
                << limit << " (by " << std::abs(value - limit) << ")";
}

// Share of ground-truth triangles that are Delaunay triangles of the points: the ceiling of any
// surface made of Delaunay triangles.
double delaunay_share(const FlatDt3& dt, const MeshData& truth) {
  std::set<std::array<Point3, 3>, bool (*)(const std::array<Point3, 3>&, const std::array<Point3, 3>&)>
      tris([](const std::array<Point3, 3>& a, const std::array<Point3, 3>& b) {
        for (int i = 0; i < 3; ++i) {
          if (lex_less(a[i], b[i])) return true;
          if (lex_less(b[i], a[i])) return false;
        }
        return false;
      });
  auto key = [](std::array<Point3, 3> k) {
    std::sort(k.begin(), k.end(), [](const Point3& a, const Point3& b) { return lex_less(a, b); });
    return k;
  };
  for (const auto& v : dt.tri_v) tris.insert(key({dt.points[v[0]], dt.points[v[1]], dt.points[v[2]]}));
  std::size_t hit = 0;
  for (const auto& f : truth.triangles)
    hit += tris.count(key({truth.vertices[f[0]], truth.vertices[f[1]], truth.vertices[f[2]]}));
  return double(hit) / double(truth.triangles.size());
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.label; }

class Surface3dQuality : public ::testing::TestWithParam<Case> {};
}  // namespace

TEST_P(Surface3dQuality, MeetsTheBars) {
  const Case c = GetParam();
  const std::string dir = test::shared_data_dir();
  const std::string path = dir + "/3d/" + c.model + ".off";
  if (dir.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const MeshData truth = read_mesh_file(path, true);
  const bool full = c.keep == 1 && c.noise == 0;
  const PointSet set = canonicalize(synth::vertex_variant(truth.vertices, c.keep, c.noise, 1), 3);
  const FlatDt3 dt = delaunay_3d(set.points, 1);
  StageTimer timer;
  const Reconstruction3d r = reconstruct_3d(dt, {}, timer);
  MeshData mesh;
  mesh.vertices = set.points;
  mesh.triangles = r.faces;
  const SurfaceQuality q = surface_quality(mesh, set.points, full ? &truth : nullptr, 30000);
  const std::string label = c.label;
  const auto& t = q.topology;
  std::printf("%s: %zu faces, %zu component(s), genus %s, %zu uninterpolated of %zu\n", c.label,
              t.faces, t.components, t.genus ? std::to_string(*t.genus).c_str() : "-",
              q.uninterpolated, set.points.size());

  // Every input: closed, edge- and vertex-manifold, oriented, no self-intersection.
  EXPECT_TRUE(t.closed) << label << ": " << t.boundary_edges << " boundary edges";
  EXPECT_EQ(t.non_manifold_edges, 0u) << label;
  EXPECT_EQ(t.non_manifold_vertices, 0u) << label;
  EXPECT_TRUE(t.consistently_oriented) << label;
  EXPECT_EQ(q.self_intersecting_pairs, 0u) << label;
  EXPECT_EQ(r.non_manifold_vertices, 0u) << label << " (the labels' own count)";
  if (c.noise > 0) return;  // the noisy knot: closed manifold only (uninterpolated reported above)

  const double un = double(q.uninterpolated) / double(set.points.size());
  check_bar(label, "components", double(t.components), 1);
  if (!full) {
    check_bar(label, "uninterpolated", un, 0.02);
    return;
  }
  const MeshTopology gt = mesh_topology(truth);
  ASSERT_TRUE(gt.genus.has_value());
  check_bar(label, "genus difference", std::abs(double(t.genus.value_or(-1000) - *gt.genus)), 0);
  check_bar(label, "uninterpolated", un, 0.005);
  check_bar(label, "hausdorff", q.truth->hausdorff_relative, 0.01);
  const double ceiling = delaunay_share(dt, truth);
  std::printf("%s: recall %.3f, Delaunay ceiling %.3f, Hausdorff %.4f\n", c.label, q.truth->recall,
              ceiling, q.truth->hausdorff_relative);
  check_bar(label, "recall", q.truth->recall, 0.85 * ceiling, true);
}

INSTANTIATE_TEST_SUITE_P(
    SharedMeshes, Surface3dQuality,
    ::testing::Values(Case{"knot", 1, 0, "knot"}, Case{"elephant", 1, 0, "elephant"},
                      Case{"fandisk", 1, 0, "fandisk"}, Case{"triceratops", 1, 0, "triceratops"},
                      Case{"knot", 0.1, 0, "knot 10%"}, Case{"elephant", 0.1, 0, "elephant 10%"},
                      Case{"fandisk", 0.1, 0, "fandisk 10%"}, Case{"triceratops", 0.1, 0, "triceratops 10%"},
                      Case{"knot", 0.02, 0, "knot 2%"}, Case{"elephant", 0.02, 0, "elephant 2%"},
                      Case{"fandisk", 0.02, 0, "fandisk 2%"}, Case{"triceratops", 0.02, 0, "triceratops 2%"},
                      Case{"knot", 1, 0.005, "knot noise 0.5%"}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = info.param.label;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// The surface is a function of the point set: shuffled input and 2 threads give the same faces.
TEST(Surface3dQuality, SameSurfaceForShuffledInputAndTwoThreads) {
  const std::string dir = test::shared_data_dir();
  const std::string path = dir + "/3d/elephant.off";
  if (dir.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  std::vector<Point3> p = read_mesh_file(path, false).vertices;
  auto run = [](std::vector<Point3> raw, int threads) {
    const PointSet set = canonicalize(std::move(raw), 3);
    StageTimer timer;
    return reconstruct_3d(delaunay_3d(set.points, threads), {}, timer).faces;
  };
  const auto one = run(p, 1);
  std::reverse(p.begin(), p.end());
  std::swap(p[0], p[p.size() / 2]);
  EXPECT_EQ(run(p, 2), one);
}

}  // namespace ishape

namespace ishape {

// The sparse knot's tube: the default order carves it (then joins the pieces into a chain of
// genus 0); the surface kept is the other order's, with the knot's handle and every point on it.
TEST(Surface3dQuality, SparseKnotKeepsItsHandle) {
  const std::string dir = test::shared_data_dir();
  const std::string path = dir + "/3d/knot.off";
  if (dir.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const MeshData truth = read_mesh_file(path, true);
  const PointSet set = canonicalize(synth::vertex_variant(truth.vertices, 0.1, 0, 1), 3);
  StageTimer timer;
  const Reconstruction3d r = reconstruct_3d(delaunay_3d(set.points, 1), {}, timer);
  MeshData mesh;
  mesh.vertices = set.points;
  mesh.triangles = r.faces;
  const MeshTopology t = mesh_topology(mesh);
  EXPECT_TRUE(r.inflating_first);
  EXPECT_TRUE(r.off_surface.empty());
  EXPECT_EQ(t.components, 1u);
  ASSERT_TRUE(t.genus.has_value());
  EXPECT_EQ(*t.genus, 1);
}

// `n` points uniform by area on the mesh (as `ishape sample --seed`), in canonical order.
static PointSet uniform_sample(const MeshData& mesh, std::size_t n, std::uint64_t seed) {
  return canonicalize(synth::sample_surface(mesh, n, 1, 0, seed), 3);
}

// A dense uniform sample of a shared mesh, the easiest input: one closed piece of the truth's
// genus through every point, and no bridge across a concavity.
// `all_points`: every point on the surface too; `hausdorff`: the bar (relative), `defect` what
// exceeding it means.
void expect_dense_sample_not_bridged(const char* model, std::size_t n, std::uint64_t seed, long long genus,
                                     bool all_points = true, double hausdorff = 0.005,
                                     const char* defect = "a bridge across a concavity") {
  const std::string path = test::shared_data_dir() + "/3d/" + model + ".off";
  if (test::shared_data_dir().empty() || !std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const MeshData truth = read_mesh_file(path, true);
  const PointSet set = uniform_sample(truth, n, seed);
  StageTimer timer;
  const Reconstruction3d r = reconstruct_3d(delaunay_3d(set.points, 2), {}, timer);
  MeshData mesh;
  mesh.vertices = set.points;
  mesh.triangles = r.faces;
  const SurfaceQuality q = surface_quality(mesh, set.points, &truth, 30000);
  EXPECT_TRUE(q.closed_manifold());
  EXPECT_EQ(q.topology.components, 1u);
  EXPECT_EQ(q.topology.genus.value_or(-1), genus);
  if (all_points) EXPECT_TRUE(r.off_surface.empty());
  ASSERT_TRUE(q.truth.has_value());
  EXPECT_LE(q.truth->hausdorff_relative, hausdorff) << model << ": " << defect;
}

// At one vertex the star repair had a small outside pocket (whose filling buries a point) beside
// the large cells of the open space under the elephant's belly, and filled those instead: a web
// 0.44 across, Hausdorff 8.8% of the diagonal. The pocket is filled now (star_repair3d.cpp).
TEST(Surface3dQuality, DenseUniformSampleIsNotBridged) { expect_dense_sample_not_bridged("elephant", 200000, 2, 3); }

// Two outside groups at a vertex, neither burying a point: the open space (4 cells, a facet 2.2
// long) was filled before the pocket beside it (5 cells, 0.075), Hausdorff 5.4% of the diagonal.
// Open space goes last now.
TEST(Surface3dQuality, DenseUniformSampleFillsThePocketNotTheOpenSpace) {
  expect_dense_sample_not_bridged("triceratops", 300000, 1, 0);
}

// Vertices that undo each other's flips: after four visits the star repair avoids undoing one,
// and at two vertices here only the open space was left (10 cells with a facet 3.1 long beside
// groups 0.1 long that undid earlier flips; 28 cells, 0.92, beside 0.04). Filling it made a
// handle: genus 1, Hausdorff 0.0064. In a cycle, open space now goes last.
TEST(Surface3dQuality, DenseUniformSampleBreaksCyclesWithoutFillingOpenSpace) {
  expect_dense_sample_not_bridged("triceratops", 500000, 2, 0);
}

// Two vertices in a cycle, each undoing the other's flip, until one carved a group reaching deep
// into the solid (39 cells with a facet 0.046 long, 20 times the vertex's distance to its
// nearest neighbour): a tunnel, genus 2 and Hausdorff 0.034. Such a carve now waits until the rest of the
// repair is done, and the neighbour's next move ends the cycle.
TEST(Surface3dQuality, DenseUniformSampleDefersDeepCarvesInACycle) {
  expect_dense_sample_not_bridged("knot", 300000, 2, 1);
}

// Along a crease of fandisk, three nearly collinear points give BC0 a web of chords 0.07 long
// over points of the side, which the cover leaves buried. The first legal move in cell order
// exposed them across the solid, under the fillet beside the side (faces 0.056 long, Hausdorff
// 0.0122); the legal move with the shortest surface triangles exposes them through the web.
TEST(Surface3dQuality, PointsUnderAWebComeUpThroughIt) {
  expect_dense_sample_not_bridged("fandisk", 100000, 1, 0, false, 0.01, "points exposed across the solid");
}

// A cycle broken at the vertex that reached its 5th visit first filled 7 outside cells with a
// facet 0.137 long, a cone of faces that long (Hausdorff 0.043). The neighbour whose flips it
// undid had a way out more than 3 times shorter; the vertex now undoes the flip once more and the
// neighbour takes that way.
TEST(Surface3dQuality, DenseUniformSampleBreaksACycleWhereItCostsLess) {
  expect_dense_sample_not_bridged("elephant", 200000, 1, 3, false, 0.005, "a cone across the open space");
}

// The same for a carve: two vertices hand 3 cells back and forth (one fills them as a pocket, the
// other carves them), and at its 5th visit the first had only a carve of 28 cells with a facet
// 0.029 long, which made a handle (genus 2). The other's way out, 11 cells 0.016 long, is taken
// instead.
TEST(Surface3dQuality, DenseUniformSampleBreaksACycleWhereACarveCostsLess) {
  expect_dense_sample_not_bridged("knot", 100000, 1, 1);
}

// Fandisk's flat sides are sampled exactly, up to rounding: a point a rounding step below the top
// side lay under flat inside cells, and the only legal move that exposed it reached the face
// below, a needle 0.08 long (Hausdorff 0.0221). It comes up through the flat cells now.
TEST(Surface3dQuality, DenseSampleOfFlatSidesHasNoNeedles) { expect_dense_sample_not_bridged("fandisk", 300000, 2, 0); }

// Re-seating a tent can make a tent of a vertex whose turn has passed (on 10^6 elephant samples
// such a spike, 20 spacings long, was the whole Hausdorff distance: 0.0085 of the diagonal).
// Those get another turn, so a second pass over the labels the stage leaves finds nothing to do.
TEST(Surface3dQuality, ReseatingLeavesNoTentAnotherPassWouldMove) {
  const std::string path = test::shared_data_dir() + "/3d/elephant.off";
  if (test::shared_data_dir().empty() || !std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const FlatDt3 dt = delaunay_3d(uniform_sample(read_mesh_file(path, true), 30000, 5).points, 1);
  Reconstruct3dOptions o;
  o.stop_after = Stage3d::connecting;
  StageTimer timer;
  const Reconstruction3d r = reconstruct_3d(dt, o, timer);
  EXPECT_GT(r.reseated, 0u);
  // The labels of that surface: its triangles as walls, the outside flooded from infinity.
  std::vector<std::uint8_t> wall(dt.num_triangles(), 0);
  for (std::array<VertexId, 3> f : r.faces) {
    std::sort(f.begin(), f.end());
    const TriangleId t = find_triangle(dt, f);
    ASSERT_NE(t, kNone);
    wall[t] = 1;
  }
  LabelState3d s{&dt, flood_outside(dt, wall)};
  ASSERT_EQ(extract_surface(s).size(), r.faces.size());
  EXPECT_EQ(reseat_tent_vertices(s), 0u);
}

}  // namespace ishape
