// Geometric checks of triangle meshes with CGAL's exact predicates and AABB trees.
#include "ishape/mesh/mesh_geometry.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "ishape/core/errors.h"
#include "ishape/synth/surface_sample.h"

namespace ishape {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t,
                                                      CGAL::Box_intersection_d::ID_EXPLICIT>;

P3 cgal(const Point3& p) { return P3(p.x, p.y, p.z); }

bool degenerate(const MeshData& m, const std::array<VertexId, 3>& f) {
  return f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
         CGAL::collinear(cgal(m.vertices[f[0]]), cgal(m.vertices[f[1]]), cgal(m.vertices[f[2]]));
}

bool faces_intersect(const MeshData& m, const std::array<VertexId, 3>& f, const std::array<VertexId, 3>& g) {
  std::vector<int> shared_f, shared_g;  // corner indices of shared vertices
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (f[i] == g[j]) shared_f.push_back(i), shared_g.push_back(j);
  const K::Triangle_3 tf(cgal(m.vertices[f[0]]), cgal(m.vertices[f[1]]), cgal(m.vertices[f[2]]));
  const K::Triangle_3 tg(cgal(m.vertices[g[0]]), cgal(m.vertices[g[1]]), cgal(m.vertices[g[2]]));
  if (shared_f.empty()) return CGAL::do_intersect(tf, tg);
  if (shared_f.size() == 3) return true;  // the same triangle twice
  if (shared_f.size() == 2) {
    // Sharing an edge: they overlap only when coplanar with both third corners on the same side.
    const int a = 3 - shared_f[0] - shared_f[1], b = 3 - shared_g[0] - shared_g[1];
    const P3 p = cgal(m.vertices[f[shared_f[0]]]), q = cgal(m.vertices[f[shared_f[1]]]);
    const P3 r = cgal(m.vertices[f[a]]), s = cgal(m.vertices[g[b]]);
    if (!CGAL::coplanar(p, q, r, s)) return false;
    return CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  // Sharing one vertex: the opposite edge of either meets the other triangle.
  const int a = shared_f[0], b = shared_g[0];
  const K::Segment_3 ef(cgal(m.vertices[f[(a + 1) % 3]]), cgal(m.vertices[f[(a + 2) % 3]]));
  const K::Segment_3 eg(cgal(m.vertices[g[(b + 1) % 3]]), cgal(m.vertices[g[(b + 2) % 3]]));
  if (CGAL::do_intersect(ef, tg) || CGAL::do_intersect(eg, tf)) return true;
  // Coplanar and overlapping near the shared vertex, without edge crossings (one inside the other).
  const P3 v = cgal(m.vertices[f[a]]);
  if (CGAL::coplanar(tf[0], tf[1], tf[2], eg.source()) && CGAL::coplanar(tf[0], tf[1], tf[2], eg.target())) {
    // g's edges at v point into f's angle at v, or f's into g's: a shared wedge.
    auto inside_angle = [&](const P3& apex, const P3& x, const P3& y, const P3& d) {
      return CGAL::coplanar_orientation(apex, x, d) == CGAL::coplanar_orientation(apex, x, y) &&
             CGAL::coplanar_orientation(apex, y, d) == CGAL::coplanar_orientation(apex, y, x) &&
             CGAL::coplanar_orientation(apex, x, d) != CGAL::COLLINEAR;
    };
    if (inside_angle(v, ef.source(), ef.target(), eg.source()) ||
        inside_angle(v, ef.source(), ef.target(), eg.target()) ||
        inside_angle(v, eg.source(), eg.target(), ef.source()) ||
        inside_angle(v, eg.source(), eg.target(), ef.target()))
      return true;
  }
  return false;
}

// The vertices and `count` area-uniform points on the mesh.
std::vector<P3> samples_of(const MeshData& m, std::size_t count) {
  std::vector<P3> out;
  std::vector<bool> used(m.vertices.size(), false);
  for (const auto& f : m.triangles)
    for (VertexId v : f) used[v] = true;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (used[v]) out.push_back(cgal(m.vertices[v]));
  if (count == 0 || m.triangles.empty()) return out;
  try {
    for (const Point3& p : synth::sample_surface(m, count, 1, 0, 12345)) out.push_back(cgal(p));
  } catch (const InputError&) {  // no area: the vertices are all there is
  }
  return out;
}

// max over `from` of the distance to the triangles of `to`, and where it is reached.
struct Farthest {
  double distance = 0;
  Point3 at{0, 0, 0};
};
Farthest one_sided(const std::vector<P3>& from, const MeshData& to) {
  using Triangles = std::vector<K::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  Triangles tris;
  for (const auto& f : to.triangles)
    tris.emplace_back(cgal(to.vertices[f[0]]), cgal(to.vertices[f[1]]), cgal(to.vertices[f[2]]));
  if (tris.empty()) return {std::numeric_limits<double>::infinity(), {0, 0, 0}};
  Tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  double worst = 0;
  Point3 at{0, 0, 0};
  for (const P3& p : from)
    if (const double d = tree.squared_distance(p); d > worst) worst = d, at = {p.x(), p.y(), p.z()};
  return {std::sqrt(worst), at};
}

std::set<std::array<Point3, 3>, bool (*)(const std::array<Point3, 3>&, const std::array<Point3, 3>&)>
make_set() {
  return std::set<std::array<Point3, 3>, bool (*)(const std::array<Point3, 3>&, const std::array<Point3, 3>&)>(
      [](const std::array<Point3, 3>& a, const std::array<Point3, 3>& b) {
        return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                            [](const Point3& p, const Point3& q) { return lex_less(p, q); });
      });
}

std::array<Point3, 3> sorted_corners(const MeshData& m, const std::array<VertexId, 3>& f) {
  std::array<Point3, 3> c = {m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]};
  std::sort(c.begin(), c.end(), [](const Point3& a, const Point3& b) { return lex_less(a, b); });
  return c;
}
}  // namespace

std::size_t self_intersecting_pairs(const MeshData& m) {
  std::vector<Box> boxes;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& f = m.triangles[i];
    if (degenerate(m, f)) continue;
    const CGAL::Bbox_3 b = cgal(m.vertices[f[0]]).bbox() + cgal(m.vertices[f[1]]).bbox() +
                           cgal(m.vertices[f[2]]).bbox();
    boxes.emplace_back(b, i);
  }
  std::size_t count = 0;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    if (faces_intersect(m, m.triangles[a.info()], m.triangles[b.info()])) ++count;
  });
  return count;
}

std::vector<std::size_t> uninterpolated_points(const MeshData& mesh, std::span<const Point3> points) {
  const auto less = [](const Point3& a, const Point3& b) { return lex_less(a, b); };
  std::vector<Point3> used;
  for (const auto& f : mesh.triangles)
    for (VertexId v : f) used.push_back(mesh.vertices[v]);
  std::sort(used.begin(), used.end(), less);
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::binary_search(used.begin(), used.end(), points[i], less)) missing.push_back(i);
  return missing;
}

GroundTruthComparison compare_with_ground_truth(const MeshData& mesh, const MeshData& truth,
                                                std::size_t samples_per_mesh) {
  GroundTruthComparison r;
  double diag = 0;
  if (!truth.vertices.empty()) {
    Point3 lo = truth.vertices[0], hi = truth.vertices[0];
    for (const Point3& p : truth.vertices) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    diag = std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) +
                     (hi.z - lo.z) * (hi.z - lo.z));
  }
  const Farthest to = one_sided(samples_of(mesh, samples_per_mesh), truth);
  const Farthest from = one_sided(samples_of(truth, samples_per_mesh), mesh);
  const double scale = diag > 0 ? diag : 1;
  r.to_truth_relative = to.distance / scale, r.to_truth_at = to.at;
  r.from_truth_relative = from.distance / scale, r.from_truth_at = from.at;
  r.hausdorff_relative = std::max(to.distance, from.distance) / scale;
  auto gt = make_set(), ours = make_set();
  for (const auto& f : truth.triangles) gt.insert(sorted_corners(truth, f));
  for (const auto& f : mesh.triangles) ours.insert(sorted_corners(mesh, f));
  std::size_t found = 0, correct = 0;
  for (const auto& t : gt) found += ours.count(t);
  for (const auto& t : ours) correct += gt.count(t);
  r.recall = gt.empty() ? 0 : double(found) / double(gt.size());
  r.precision = ours.empty() ? 0 : double(correct) / double(ours.size());
  return r;
}

}  // namespace ishape
