// The 3D surface stages on tiny configurations whose answer is known by hand: fan status, flood,
// outward faces, the minimum-cut cover of one hull-hole, repair of a pinched vertex, joining two
// pieces, exposing a buried point, and the whole pipeline on points in convex position.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "ishape/core/canonical_points.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/recon3d/connect_components3d.h"
#include "ishape/recon3d/expose_vertices3d.h"
#include "ishape/recon3d/extract_surface.h"
#include "ishape/recon3d/hole_cover3d.h"
#include "ishape/recon3d/inflate3d.h"
#include "ishape/recon3d/label_state3d.h"
#include "ishape/recon3d/geometry3d.h"
#include "ishape/recon3d/reconstruct3d.h"
#include "ishape/recon3d/star_repair3d.h"
#include "ishape/synth/curves2d.h"

namespace ishape {

namespace {
FlatDt3 triangulate(std::vector<Point3> raw) {
  return delaunay_3d(canonicalize(std::move(raw), 3).points, 1);
}

// Points on a sphere (all in convex position) plus, optionally, its centre.
std::vector<Point3> sphere(int n, bool centre, std::uint64_t seed = 7) {
  std::vector<Point3> p;
  for (int i = 0; i < n; ++i) {
    const double u = synth::uniform01(seed) * 2 - 1, a = synth::uniform01(seed) * 6.283185307179586;
    const double s = std::sqrt(1 - u * u);
    p.push_back({s * std::cos(a), s * std::sin(a), u});
  }
  if (centre) p.push_back({0, 0, 0});
  return p;
}

std::size_t count_status(const LabelState3d& s, FanStatus want) {
  std::vector<std::array<VertexId, 2>> scratch;
  std::size_t k = 0;
  for (VertexId v = 0; v < s.dt->num_vertices(); ++v) k += surface_fan_status(s, v, scratch) == want;
  return k;
}

LabelState3d all_finite_inside(const FlatDt3& dt) {
  LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 0)};
  for (CellId c = 0; c < dt.num_cells(); ++c) s.outside[c] = dt.is_infinite(c);
  return s;
}

// Signed volume sign of (a, b, c, d): > 0 when d is on the side the normal of abc points away from.
double orient(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double wx = d.x - a.x, wy = d.y - a.y, wz = d.z - a.z;
  return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}
}  // namespace

TEST(Recon3dStages, ConvexHullIsOneFanAtEveryVertexAndFacesPointOutward) {
  const FlatDt3 dt = triangulate(sphere(60, true));
  const LabelState3d s = all_finite_inside(dt);
  EXPECT_EQ(count_status(s, FanStatus::one_fan), 60u);      // the sphere points
  EXPECT_EQ(count_status(s, FanStatus::none), 1u);          // the centre
  const auto faces = extract_surface(s);
  EXPECT_EQ(faces.size(), 2 * 60 - 4u);                     // a triangulated sphere: F = 2V - 4
  const Point3 centre{0, 0, 0};
  for (const auto& f : faces) {
    EXPECT_LT(orient(dt.points[f[0]], dt.points[f[1]], dt.points[f[2]], centre), 0)
        << "face " << f[0] << " " << f[1] << " " << f[2] << " points inward";
    EXPECT_LT(f[0], f[1]);
    EXPECT_LT(f[0], f[2]);  // starts at its smallest vertex
  }
}

// surface_fan_status reads the cells alone; fan_status over the triangles on the surface is its
// definition.
TEST(Recon3dStages, SurfaceFanStatusAgreesWithTheFanOfTheSurfaceTriangles) {
  const FlatDt3 dt = triangulate(sphere(100, true, 13));
  std::vector<std::array<VertexId, 2>> scratch, links;
  std::array<std::size_t, 3> seen{};
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    LabelState3d s = all_finite_inside(dt);
    std::uint64_t pick = seed;
    for (CellId c = 0; c < dt.num_cells(); ++c)
      if (!dt.is_infinite(c) && synth::uniform01(pick) < 0.2 * double(seed)) s.outside[c] = 1;
    for (VertexId v = 0; v < dt.num_vertices(); ++v) {
      const FanStatus want = fan_status(dt, v, [&](TriangleId t) { return s.on_surface(t); }, links);
      EXPECT_EQ(surface_fan_status(s, v, scratch), want) << "vertex " << v << ", seed " << seed;
      ++seen[int(want)];
    }
  }
  for (std::size_t k : seen) EXPECT_GT(k, 10u);  // every status occurs
}

// V - E + F counted from the extracted faces alone (no edge or triangle ids of the triangulation).
long euler_of_faces(const std::vector<std::array<VertexId, 3>>& faces) {
  std::set<VertexId> vertices;
  std::set<std::pair<VertexId, VertexId>> edges;
  for (const auto& f : faces)
    for (int i = 0; i < 3; ++i) {
      vertices.insert(f[i]);
      edges.insert(std::minmax(f[i], f[(i + 1) % 3]));
    }
  return long(vertices.size()) - long(edges.size()) + long(faces.size());
}

// With every vertex the count is the whole surface's; around a changed group of cells, its
// difference is the change of the whole surface's V - E + F.
TEST(Recon3dStages, EulerCharacteristicNearCellsCountsTheWholeChange) {
  const FlatDt3 dt = triangulate(sphere(120, true, 21));
  std::vector<VertexId> all(dt.num_vertices());
  for (VertexId v = 0; v < dt.num_vertices(); ++v) all[v] = v;
  std::vector<EdgeId> scratch;
  LabelState3d s = all_finite_inside(dt);
  EXPECT_EQ(surface_euler_near(s, all, scratch), 2);  // the hull: a sphere
  std::uint64_t pick = 5;
  std::size_t changed = 0;
  for (int round = 0; round < 200; ++round) {
    // A finite cell and its finite neighbours flip together.
    CellId c = CellId(synth::uniform01(pick) * dt.num_cells());
    if (dt.is_infinite(c)) continue;
    std::vector<CellId> group{c};
    for (CellId d : dt.cell_n[c])
      if (!dt.is_infinite(d) && synth::uniform01(pick) < 0.5) group.push_back(d);
    std::vector<VertexId> near;
    for (CellId g : group)
      for (VertexId v : dt.cell_v[g]) near.push_back(v);
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    const long whole_before = euler_of_faces(extract_surface(s));
    const long near_before = surface_euler_near(s, near, scratch);
    for (CellId g : group) s.outside[g] ^= 1;
    const long whole_after = euler_of_faces(extract_surface(s));
    EXPECT_EQ(surface_euler_near(s, near, scratch) - near_before, whole_after - whole_before)
        << "round " << round;
    EXPECT_EQ(surface_euler_near(s, all, scratch), whole_after) << "round " << round;
    changed += whole_after != whole_before;
  }
  EXPECT_GT(changed, 20u);  // the labellings did change the topology
}

TEST(Recon3dStages, PinchedVertexIsNotOneFan) {
  // Two inside cells meeting only at one vertex.
  const FlatDt3 dt = triangulate(sphere(80, true, 3));
  const VertexId centre = [&] {
    for (VertexId v = 0; v < dt.num_vertices(); ++v)
      if (dt.points[v] == Point3{0, 0, 0}) return v;
    return kNone;
  }();
  const auto around = dt.cells_around(centre);
  CellId a = around[0], b = kNone;
  for (CellId c : around) {
    int shared = 0;
    for (VertexId x : dt.cell_v[c])
      for (VertexId y : dt.cell_v[a]) shared += x == y;
    if (shared == 1) b = c;
  }
  ASSERT_NE(b, kNone);
  LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 1)};
  s.outside[a] = s.outside[b] = 0;
  std::vector<std::array<VertexId, 2>> scratch;
  EXPECT_EQ(surface_fan_status(s, centre, scratch), FanStatus::non_manifold);
  // Star repair changes one group (never the infinite side): afterwards every vertex is manifold.
  const StarRepair3d r = repair_stars_3d(s);
  EXPECT_GT(r.group_flips, 0u);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
}

TEST(Recon3dStages, InflatingRemovesNonManifoldVertices) {
  const FlatDt3 dt = triangulate(sphere(80, true, 5));
  LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 1)};
  // Every third finite cell inside: many pinches and non-manifold edges.
  for (CellId c = 0; c < dt.num_cells(); c += 3)
    if (!dt.is_infinite(c)) s.outside[c] = 0;
  ASSERT_GT(count_status(s, FanStatus::non_manifold), 0u);
  const Inflation3d r = inflate_3d(s);
  EXPECT_GT(r.moves, 0u);
  EXPECT_EQ(r.non_manifold_after, 0u);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
}

// Inflating by its definition, step by step: of the outside finite cells with a non-manifold
// vertex (recomputed from scratch) and a facet on the surface, the one with the largest Σλ over
// those facets moves inside, ties to the smallest id; until there is none.
void inflate_by_scanning(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  std::vector<std::array<VertexId, 2>> scratch;
  for (;;) {
    std::vector<std::uint8_t> bad(dt.num_vertices(), 0);
    for (VertexId v = 0; v < dt.num_vertices(); ++v)
      bad[v] = surface_fan_status(s, v, scratch) == FanStatus::non_manifold;
    double best = -1;
    CellId pick = kNone;
    for (CellId q = 0; q < dt.num_cells(); ++q) {
      if (!s.outside[q] || dt.is_infinite(q)) continue;
      if (!bad[dt.cell_v[q][0]] && !bad[dt.cell_v[q][1]] && !bad[dt.cell_v[q][2]] && !bad[dt.cell_v[q][3]])
        continue;
      double sum = 0;
      bool any = false;
      for (int i = 0; i < 4; ++i)
        if (!s.outside[dt.cell_n[q][i]]) sum += std::sqrt(dt.tri_len2[dt.cell_t[q][i]]), any = true;
      if (any && sum > best) best = sum, pick = q;  // ascending ids: the first of equals stays
    }
    if (pick == kNone) return;
    s.outside[pick] = 0;
  }
}

TEST(Recon3dStages, InflatingMovesTheCellsItsDefinitionPicksInThatOrder) {
  for (std::uint64_t seed : {5u, 9u, 23u}) {
    const FlatDt3 dt = triangulate(sphere(150, true, seed));
    LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 1)};
    std::uint64_t pick = seed;
    for (CellId c = 0; c < dt.num_cells(); ++c)
      if (!dt.is_infinite(c) && synth::uniform01(pick) < 0.35) s.outside[c] = 0;
    LabelState3d reference = s;
    const Inflation3d r = inflate_3d(s);
    inflate_by_scanning(reference);
    EXPECT_GT(r.moves, 10u) << "seed " << seed;
    EXPECT_EQ(s.outside, reference.outside) << "seed " << seed;
  }
}

TEST(Recon3dStages, FloodStopsAtWallsAndMinCutClosesOneHullHole) {
  const FlatDt3 dt = triangulate(sphere(50, true, 11));
  // Walls: the hull triangles; everything finite is inside.
  std::vector<std::uint8_t> wall(dt.num_triangles(), 0);
  std::vector<TriangleId> hull;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (dt.is_infinite(dt.tri_c[t][0]) || dt.is_infinite(dt.tri_c[t][1])) wall[t] = 1, hull.push_back(t);
  std::vector<std::uint32_t> depth;
  auto outside = flood_outside(dt, wall, &depth);
  for (CellId c = 0; c < dt.num_cells(); ++c) EXPECT_EQ(outside[c], dt.is_infinite(c) ? 1 : 0);
  // Open one hull triangle: the flood leaks into every cell, the cover closes exactly that hole.
  const TriangleId hole = hull[hull.size() / 2];
  wall[hole] = 0;
  outside = flood_outside(dt, wall, &depth);
  for (CellId c = 0; c < dt.num_cells(); ++c) EXPECT_EQ(outside[c], 1);
  const std::vector<std::uint8_t> opened = wall;
  const HoleCover3d cover = cover_holes_min_cut(dt, wall);
  ASSERT_EQ(cover.added.size(), 1u);
  EXPECT_EQ(cover.added[0], hole);
  outside = flood_outside(dt, wall);
  for (CellId c = 0; c < dt.num_cells(); ++c) EXPECT_EQ(outside[c], dt.is_infinite(c) ? 1 : 0);
  // The flood it hands back is the one under the final walls: its last round's own (a second
  // round that adds nothing), or a fresh one when the rounds ran out right after a change.
  for (int rounds : {1, 2, 6}) {
    std::vector<std::uint8_t> w = opened, final_outside;
    cover_holes_min_cut(dt, w, rounds, &final_outside);
    EXPECT_EQ(w, wall) << rounds << " rounds";
    EXPECT_EQ(final_outside, flood_outside(dt, w)) << rounds << " rounds";
  }
}

TEST(Recon3dStages, TwoSeparatePiecesAreJoined) {
  std::vector<Point3> p = sphere(40, false, 13);
  for (Point3 q : sphere(40, false, 17)) p.push_back({q.x + 3, q.y, q.z});
  const FlatDt3 dt = triangulate(p);
  LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 1)};
  // Inside: the cells whose vertices all lie on one of the two spheres.
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    if (dt.is_infinite(c)) continue;
    int left = 0;
    for (VertexId v : dt.cell_v[c]) left += dt.points[v].x < 1.5;
    if (left == 0 || left == 4) s.outside[c] = 0;
  }
  std::uint32_t count = 0;
  label_regions(dt, s.outside, 0, count);
  ASSERT_EQ(count, 2u);
  const Connection3d r = connect_pieces_3d(s, 0);
  label_regions(dt, s.outside, 0, count);
  EXPECT_EQ(count, 1u);
  EXPECT_EQ(r.bridges, 1u);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
}

// A sphere of radius 1 around one of radius 0.5: the shell between them inside, the inner ball
// outside, a cavity: the outside is two regions.
LabelState3d hollow_ball(const FlatDt3& dt) {
  LabelState3d s = all_finite_inside(dt);
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    if (dt.is_infinite(c)) continue;
    bool inner = true;
    for (VertexId v : dt.cell_v[c]) {
      const Point3& q = dt.points[v];
      inner = inner && q.x * q.x + q.y * q.y + q.z * q.z < 0.5;
    }
    if (inner) s.outside[c] = 1;
  }
  return s;
}

std::vector<Point3> two_spheres() {
  std::vector<Point3> p = sphere(80, false, 41);
  for (const Point3& q : sphere(30, false, 43)) p.push_back({q.x * 0.5, q.y * 0.5, q.z * 0.5});
  return p;
}

TEST(Recon3dStages, FillingCavitiesLeavesOneOutsideRegion) {
  const FlatDt3 dt = triangulate(two_spheres());
  LabelState3d s = hollow_ball(dt);
  std::uint32_t count = 0;
  label_regions(dt, s.outside, 1, count);
  ASSERT_EQ(count, 2u);
  std::size_t void_cells = 0;
  for (CellId c = 0; c < dt.num_cells(); ++c) void_cells += s.outside[c] && !dt.is_infinite(c);
  EXPECT_EQ(fill_cavities(s), void_cells);
  label_regions(dt, s.outside, 1, count);
  EXPECT_EQ(count, 1u);
  for (CellId c = 0; c < dt.num_cells(); ++c) EXPECT_EQ(s.outside[c], dt.is_infinite(c) ? 1 : 0);
}

TEST(Recon3dStages, JoiningCavitiesLeavesOneOutsideRegion) {
  // The cavity is bridged to the outside: one outside region, and manifold vertices.
  const FlatDt3 dt = triangulate(two_spheres());
  LabelState3d s = hollow_ball(dt);
  const Connection3d r = connect_pieces_3d(s, 1);
  EXPECT_EQ(r.pieces_before, 1u);
  EXPECT_EQ(r.bridges, 1u);
  EXPECT_EQ(r.pieces_after, 0u);
  std::uint32_t count = 0;
  label_regions(dt, s.outside, 1, count);
  EXPECT_EQ(count, 1u);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
}

TEST(Recon3dStages, KeepingTheLargestPieceDropsTheOthers) {
  // Two balls, the left one of more points: only its cells stay inside.
  std::vector<Point3> p = sphere(60, false, 13);
  for (Point3 q : sphere(30, false, 17)) p.push_back({q.x + 3, q.y, q.z});
  const FlatDt3 dt = triangulate(p);
  LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 1)};
  std::size_t right_cells = 0;
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    if (dt.is_infinite(c)) continue;
    int left = 0;
    for (VertexId v : dt.cell_v[c]) left += dt.points[v].x < 1.5;
    if (left == 0 || left == 4) s.outside[c] = 0, right_cells += left == 0;
  }
  const std::vector<std::uint8_t> before = s.outside;
  EXPECT_EQ(keep_largest_inside_piece(s), right_cells);
  for (CellId c = 0; c < dt.num_cells(); ++c) {
    bool right = !dt.is_infinite(c);
    for (VertexId v : dt.cell_v[c]) right = right && v < dt.num_vertices() && dt.points[v].x > 1.5;
    EXPECT_EQ(s.outside[c], right ? 1 : before[c]) << c;
  }
  EXPECT_EQ(keep_largest_inside_piece(s), 0u);  // one piece: nothing to drop
}

TEST(Recon3dStages, BuriedPointUnderOneCellIsExposed) {
  const FlatDt3 dt = triangulate(sphere(30, true, 19));
  LabelState3d s = all_finite_inside(dt);
  ASSERT_EQ(count_status(s, FanStatus::none), 1u);  // the centre is buried
  // Carve all but the cells around the centre... then only one layer stands between it and the
  // outside: every hull-adjacent cell has its hull facet opposite the centre.
  EXPECT_EQ(expose_buried_vertices(s), 1u);
  EXPECT_EQ(count_status(s, FanStatus::none), 0u);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
}

// Shells of points inside a sphere, all cells inside: the outer shell's points come up first, the
// deeper ones only through what those moves opened. The passes skip points whose surroundings did
// not change since they last failed; a second call, which tries every point again, must find
// nothing left to do, or a skipped point could have come up.
TEST(Recon3dStages, ExposingBuriedShellsLeavesNothingForAnotherFullPass) {
  std::vector<Point3> p = sphere(120, false, 31);
  for (const auto& [count, radius, seed] : {std::tuple{40, 0.75, 32}, {20, 0.5, 33}, {8, 0.25, 34}})
    for (const Point3& q : sphere(count, false, seed)) p.push_back({q.x * radius, q.y * radius, q.z * radius});
  const FlatDt3 dt = triangulate(p);
  LabelState3d s = all_finite_inside(dt);
  const std::size_t buried = count_status(s, FanStatus::none);
  ASSERT_EQ(buried, 68u);
  const std::size_t moved = expose_buried_vertices(s);
  EXPECT_GT(moved, 40u);
  EXPECT_LT(count_status(s, FanStatus::none), buried - 40);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
  EXPECT_EQ(expose_buried_vertices(s), 0u);
}

// Two plates of points, each flat only up to rounding (heights of one unit in the last place), so
// the cells among a plate's points are flat; all finite cells inside. A point a rounding step below
// the top plate is buried under flat cells, and the cells beside them reach the other plate. It
// must come up through the flat cells, onto triangles of its own plate, not on a needle to the
// other plate.
TEST(Recon3dStages, PointUnderAFlatLayerComesUpThroughIt) {
  std::vector<Point3> p;
  std::uint64_t seed = 41;
  const int N = 6;  // 36 points a plate: its flat cells stay within one layer move
  const double ulp = std::ldexp(1.0, -52);
  for (const double z : {0.0, 1.0})
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const double x = i + 0.3 * synth::uniform01(seed), y = j + 0.3 * synth::uniform01(seed);
        const int step = int(synth::uniform01(seed) * 3) - 1;  // -1, 0 or 1 unit below or above
        p.push_back({x / N, y / N, z + step * (z == 0 ? 1e-17 : ulp)});
      }
  const FlatDt3 dt = triangulate(p);
  LabelState3d s = all_finite_inside(dt);
  const std::vector<VertexId> buried = vertices_off_surface(s);
  ASSERT_GE(buried.size(), 20u);  // the points of a plate below its hull (or above, the bottom)
  EXPECT_GT(expose_buried_vertices(s), 0u);
  EXPECT_EQ(count_status(s, FanStatus::none), 0u);
  EXPECT_EQ(count_status(s, FanStatus::non_manifold), 0u);
  std::size_t faces_at_buried = 0;
  for (const auto& f : extract_surface(s))
    for (VertexId v : f) {
      if (!std::binary_search(buried.begin(), buried.end(), v)) continue;
      ++faces_at_buried;
      for (VertexId w : f) EXPECT_EQ(dt.points[w].z > 0.5, dt.points[v].z > 0.5) << "a needle from " << v;
    }
  EXPECT_GE(faces_at_buried, 3 * buried.size());
  EXPECT_EQ(expose_buried_vertices(s), 0u);  // and a second full pass finds nothing left
}

TEST(Recon3dStages, EvenlySpacedPointsOnASphereGiveTheirHull) {
  std::vector<Point3> p;  // a Fibonacci lattice: even spacing, all points in convex position
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), a = 2.399963229728653 * i;
    p.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  const FlatDt3 dt = triangulate(p);
  StageTimer timer;
  const Reconstruction3d r = reconstruct_3d(dt, {}, timer);
  std::set<std::array<VertexId, 3>> hull;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (dt.is_infinite(dt.tri_c[t][0]) || dt.is_infinite(dt.tri_c[t][1])) hull.insert(dt.tri_v[t]);
  std::size_t in_hull = 0;
  for (auto f : r.faces) {
    std::sort(f.begin(), f.end());
    in_hull += hull.count(f);
  }
  EXPECT_EQ(in_hull, hull.size());
  EXPECT_EQ(r.faces.size(), hull.size());
  EXPECT_TRUE(r.off_surface.empty());
}

}  // namespace ishape

namespace ishape {

// Fairing (Algorithm 10) flips only where Σ H_e drops and keeps every vertex manifold.
TEST(Recon3dStages, FairingLowersMeanCurvatureAndKeepsAManifold) {
  std::vector<Point3> p;
  std::uint64_t seed = 29;
  for (int i = 0; i < 600; ++i) {  // a bumpy, non-uniform sphere: many edges worth flipping
    const double u = synth::uniform01(seed) * 2 - 1, a = synth::uniform01(seed) * 6.283185307179586;
    const double r = 1 + 0.08 * synth::uniform01(seed), s = std::sqrt(1 - u * u);
    p.push_back({r * s * std::cos(a), r * s * std::sin(a), r * u});
  }
  const FlatDt3 dt = delaunay_3d(canonicalize(p, 3).points, 1);
  StageTimer timer;
  Reconstruct3dOptions o;
  o.fairing = Fairing::off;
  const Reconstruction3d plain = reconstruct_3d(dt, o, timer);
  o.fairing = Fairing::strong;  // only flips that at least halve their cell's Σ H_e
  const Reconstruction3d strong = reconstruct_3d(dt, o, timer);
  EXPECT_DOUBLE_EQ(strong.fairing.mean_curvature_before, plain.mean_curvature);
  EXPECT_LE(strong.fairing.mean_curvature_after, strong.fairing.mean_curvature_before);
  EXPECT_EQ(strong.non_manifold_vertices, 0u);
  EXPECT_EQ(strong.off_surface.size(), plain.off_surface.size());
  o.fairing = Fairing::thesis;
  const Reconstruction3d faired = reconstruct_3d(dt, o, timer);
  EXPECT_GT(faired.fairing.flips, strong.fairing.flips);
  EXPECT_GT(faired.fairing.flips, 0u);
  EXPECT_LT(faired.fairing.mean_curvature_after, faired.fairing.mean_curvature_before);
  EXPECT_DOUBLE_EQ(faired.fairing.mean_curvature_before, plain.mean_curvature);
  EXPECT_DOUBLE_EQ(faired.fairing.mean_curvature_after, faired.mean_curvature);
  // The reported Σ H_e (taken from the fairing when it ran last) against the output faces' own:
  // each edge with its two faces' third vertices, summed here in another order.
  for (const Reconstruction3d* rec : {&plain, &strong, &faired}) {
    std::map<std::pair<VertexId, VertexId>, std::vector<VertexId>> apexes;
    for (const auto& f : rec->faces)
      for (int k = 0; k < 3; ++k) {
        const VertexId a = f[k], b = f[(k + 1) % 3];
        apexes[{std::min(a, b), std::max(a, b)}].push_back(f[(k + 2) % 3]);
      }
    double sum = 0;
    for (const auto& [e, w] : apexes) {
      ASSERT_EQ(w.size(), 2u);
      sum += geom::edge_mean_curvature(dt.points[e.first], dt.points[e.second], dt.points[w[0]], dt.points[w[1]]);
    }
    EXPECT_NEAR(rec->mean_curvature, sum, 1e-9 * sum);
  }
  EXPECT_EQ(faired.non_manifold_vertices, 0u);
  EXPECT_EQ(faired.off_surface.size(), plain.off_surface.size());  // a flip moves no point off
  // Closed and oriented: every directed edge appears once, its reverse once.
  std::map<std::pair<VertexId, VertexId>, int> directed;
  for (const auto& f : faired.faces)
    for (int i = 0; i < 3; ++i) ++directed[{f[i], f[(i + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
}

}  // namespace ishape

namespace ishape {

// Two separate objects: joined into one surface by default, kept apart with connect = false
// (`--keep-pieces`).
TEST(Recon3dStages, SeparateObjectsAreJoinedUnlessPiecesAreKept) {
  std::vector<Point3> p;
  const int n = 200;
  for (double shift : {0.0, 3.0})
    for (int i = 0; i < n; ++i) {
      const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), a = 2.399963229728653 * i;
      p.push_back({shift + r * std::cos(a), r * std::sin(a), z});
    }
  const FlatDt3 dt = delaunay_3d(canonicalize(p, 3).points, 1);
  auto pieces = [&](bool connect) {
    Reconstruct3dOptions o;
    o.connect = connect;
    StageTimer timer;
    const Reconstruction3d r = reconstruct_3d(dt, o, timer);
    EXPECT_EQ(r.non_manifold_vertices, 0u);
    EXPECT_TRUE(r.off_surface.empty());
    // Count edge-connected pieces of the result from its faces alone.
    std::map<std::pair<VertexId, VertexId>, std::vector<std::size_t>> by_edge;
    for (std::size_t k = 0; k < r.faces.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        VertexId a = r.faces[k][i], b = r.faces[k][(i + 1) % 3];
        by_edge[{std::min(a, b), std::max(a, b)}].push_back(k);
      }
    std::vector<std::size_t> parent(r.faces.size());
    for (std::size_t k = 0; k < parent.size(); ++k) parent[k] = k;
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const auto& [e, fs] : by_edge)
      for (std::size_t f : fs) parent[find(f)] = find(fs[0]);
    std::size_t count = 0;
    for (std::size_t k = 0; k < parent.size(); ++k) count += find(k) == k;
    return count;
  };
  EXPECT_EQ(pieces(false), 2u);
  EXPECT_EQ(pieces(true), 1u);
}

}  // namespace ishape

#include "ishape/mesh/mesh_topology.h"

namespace ishape {

// A tent across a thin gap: two plates (layers z = -1, 0 and z = 2, 3 of jittered 4 x 4 grids);
// a point v of the upper plate's lower face is carved out of it and reached instead by the gap
// cell from three points of the lower plate. Re-seating gives that cell back to the gap and puts
// v back on the upper plate, where the surface is smaller; the mesh stays closed and manifold,
// with the same components and genus (checked by the mesh checker, not the labels).
TEST(Recon3dStages, ATentAcrossAGapIsReseatedOnTheNearerSheet) {
  std::vector<Point3> p;
  std::uint64_t seed = 41;
  for (double z : {-1.0, 0.0, 2.0, 3.0})
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        p.push_back({i + 0.1 * synth::uniform01(seed), j + 0.1 * synth::uniform01(seed),
                     z + 0.1 * synth::uniform01(seed)});
  const FlatDt3 dt = triangulate(p);
  auto lowest = [&](CellId c) {
    double z = 1e9;
    for (VertexId w : dt.cell_v[c]) z = std::min(z, dt.points[w].z);
    return z;
  };
  auto highest = [&](CellId c) {
    double z = -1e9;
    for (VertexId w : dt.cell_v[c]) z = std::max(z, dt.points[w].z);
    return z;
  };
  // v: the apex of a gap cell on three lower-plate points, inside the upper grid (not its rim).
  VertexId v = kNone;
  CellId tent = kNone;
  for (CellId c = 0; c < dt.num_cells() && tent == kNone; ++c) {
    if (dt.is_infinite(c)) continue;
    int low = 0;
    VertexId apex = kNone;
    for (VertexId w : dt.cell_v[c]) dt.points[w].z < 1 ? void(++low) : void(apex = w);
    if (low != 3) continue;
    const Point3& a = dt.points[apex];
    if (a.x > 0.5 && a.x < 2.5 && a.y > 0.5 && a.y < 2.5) v = apex, tent = c;
  }
  ASSERT_NE(tent, kNone);
  LabelState3d s{&dt, std::vector<std::uint8_t>(dt.num_cells(), 1)};
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (!dt.is_infinite(c) && (highest(c) < 1 || lowest(c) > 1)) s.outside[c] = 0;  // the plates
  ASSERT_TRUE(non_manifold_vertices(s).empty());
  auto topology = [&] {
    MeshData m;
    m.vertices = dt.points;
    m.triangles = extract_surface(s);
    return mesh_topology(m);
  };
  EXPECT_EQ(topology().components, 2u);
  // The tent: v's upper cells leave the plate, the gap cell on three lower-plate points comes in.
  for (CellId c : dt.cells_around(v))
    if (!dt.is_infinite(c) && lowest(c) > 1) s.outside[c] = 1;
  s.outside[tent] = 0;
  const std::vector<std::uint8_t> tented = s.outside;
  std::vector<std::array<VertexId, 2>> scratch;
  ASSERT_EQ(surface_fan_status(s, v, scratch), FanStatus::one_fan);
  ASSERT_TRUE(non_manifold_vertices(s).empty());
  const MeshTopology before = topology();
  ASSERT_TRUE(before.closed && before.manifold);
  auto area = [&] {
    double sum = 0;
    for (const auto& f : extract_surface(s)) {
      const Point3 &a = dt.points[f[0]], &b = dt.points[f[1]], &c = dt.points[f[2]];
      const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
      const double wx = c.x - a.x, wy = c.y - a.y, wz = c.z - a.z;
      const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
      sum += 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
    }
    return sum;
  };
  const double area_before = area();
  // (Points of the outer layers that the jitter puts inside the hull are buried: not our case.)
  const std::vector<VertexId> off_before = vertices_off_surface(s);

  EXPECT_GE(reseat_tent_vertices(s), 1u);
  EXPECT_TRUE(s.outside[tent]);
  EXPECT_LT(area(), area_before);
  std::size_t at_v = 0;
  for (const auto& f : extract_surface(s)) {
    if (f[0] != v && f[1] != v && f[2] != v) continue;
    ++at_v;
    for (VertexId w : f) EXPECT_GT(dt.points[w].z, 1) << "v is seated on the upper plate";
  }
  EXPECT_GE(at_v, 3u);
  EXPECT_TRUE(non_manifold_vertices(s).empty());
  EXPECT_EQ(vertices_off_surface(s), off_before);
  const MeshTopology after = topology();
  EXPECT_TRUE(after.closed && after.manifold);
  EXPECT_EQ(after.components, before.components);
  EXPECT_EQ(after.genus, before.genus);
  // Nothing left to re-seat: a second pass changes nothing.
  const std::vector<std::uint8_t> seated = s.outside;
  EXPECT_EQ(reseat_tent_vertices(s), 0u);
  EXPECT_EQ(s.outside, seated);
  EXPECT_NE(seated, tented);
}

}  // namespace ishape

namespace ishape {

// Algorithm 11's strip test on a torus's surface: the link of a vertex separates the surface (a
// strip from one side never reaches the other); a ring around the tube does not.
TEST(Recon3dStages, AStripCrossesALoopAroundTheTubeButNotAVertexLink) {
  const int nu = 24, nv = 10;
  std::vector<Point3> p;
  std::uint64_t seed = 5;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = (i + 0.02 * synth::uniform01(seed)) * 2 * M_PI / nu;
      const double v = (j + 0.02 * synth::uniform01(seed)) * 2 * M_PI / nv;
      p.push_back({(1 + 0.3 * std::cos(v)) * std::cos(u), (1 + 0.3 * std::cos(v)) * std::sin(u), 0.3 * std::sin(v)});
    }
  const FlatDt3 dt = triangulate(p);
  StageTimer timer;
  const Reconstruction3d r = reconstruct_3d(dt, {}, timer);
  MeshData m;
  m.vertices = dt.points;
  m.triangles = r.faces;
  const MeshTopology topo = mesh_topology(m);
  ASSERT_TRUE(topo.closed && topo.manifold);
  ASSERT_EQ(topo.genus, 1);
  std::set<std::array<VertexId, 3>> faces;
  for (auto f : r.faces) std::sort(f.begin(), f.end()), faces.insert(f);
  auto in_hull = [&](TriangleId t) { return faces.count(dt.tri_v[t]) > 0; };
  auto id_of = [&](const Point3& q) {
    for (VertexId w = 0; w < dt.num_vertices(); ++w)
      if (dt.points[w].x == q.x && dt.points[w].y == q.y && dt.points[w].z == q.z) return w;
    return kNone;
  };
  // The ring around the tube at u index 0.
  std::vector<EdgeId> ring;
  for (int j = 0; j < nv; ++j) {
    const EdgeId e = find_edge(dt, id_of(p[j]), id_of(p[(j + 1) % nv]));
    ASSERT_NE(e, kNone) << j;
    bool on_surface = false;
    for (TriangleId t : dt.triangles_around(e)) on_surface = on_surface || in_hull(t);
    ASSERT_TRUE(on_surface) << j;
    ring.push_back(e);
  }
  EXPECT_TRUE(strip_crosses_loop(dt, ring, in_hull));
  // The link of a vertex of that ring: the edges opposite it in its surface triangles.
  const VertexId v = id_of(p[3]);
  std::vector<EdgeId> link;
  for (const auto& f : faces) {
    if (f[0] != v && f[1] != v && f[2] != v) continue;
    VertexId a = kNone, b = kNone;
    for (VertexId w : f)
      if (w != v) (a == kNone ? a : b) = w;
    link.push_back(find_edge(dt, a, b));
  }
  ASSERT_GE(link.size(), 3u);
  EXPECT_FALSE(strip_crosses_loop(dt, link, in_hull));
  // An edge without exactly two hull triangles gives no sides: counted as crossing.
  const std::vector<EdgeId> lone{link.front()};
  EXPECT_TRUE(strip_crosses_loop(dt, lone, [&](TriangleId t) { return in_hull(t) && false; }));
}

}  // namespace ishape
