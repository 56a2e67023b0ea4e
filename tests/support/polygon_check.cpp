#include "polygon_check.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/intersections.h>

#include <algorithm>

namespace ishape::test {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t,
                                                        CGAL::Box_intersection_d::ID_EXPLICIT>;
}  // namespace

std::string simple_polygon_defect(std::span<const Point2> points, std::span<const VertexId> cycle) {
  const std::size_t m = cycle.size();
  if (m < 3) return "fewer than 3 vertices";
  std::vector<int> seen(points.size(), 0);
  for (VertexId v : cycle) {
    if (v >= points.size()) return "vertex id out of range";
    if (seen[v]++) return "vertex " + std::to_string(v) + " appears twice";
  }
  std::vector<K::Segment_2> seg(m);
  std::vector<Box> boxes;
  boxes.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    const Point2& a = points[cycle[i]];
    const Point2& b = points[cycle[(i + 1) % m]];
    seg[i] = K::Segment_2(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y));
    boxes.emplace_back(seg[i].bbox(), i);
  }
  std::string defect;
  auto report = [&](const Box& ba, const Box& bb) {
    if (!defect.empty()) return;
    std::size_t i = ba.info(), j = bb.info();
    if (i > j) std::swap(i, j);
    const bool adjacent = j == i + 1 || (i == 0 && j == m - 1);
    if (!adjacent) {
      if (CGAL::do_intersect(seg[i], seg[j]))
        defect = "edges " + std::to_string(i) + " and " + std::to_string(j) + " intersect";
      return;
    }
    // Adjacent edges share one endpoint; they may only touch there, not fold back onto each other.
    const K::Segment_2& s = seg[i];
    const K::Segment_2& t = seg[j];
    const K::Point_2 shared = (s.target() == t.source() || s.target() == t.target()) ? s.target()
                                                                                     : s.source();
    const K::Point_2 p = s.source() == shared ? s.target() : s.source();
    const K::Point_2 q = t.source() == shared ? t.target() : t.source();
    if (CGAL::collinear(p, shared, q) && CGAL::angle(p, shared, q) == CGAL::ACUTE)
      defect = "adjacent edges " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), report);
  return defect;
}

bool same_cycle(std::span<const VertexId> a, std::span<const VertexId> b) {
  const std::size_t m = a.size();
  if (m != b.size()) return false;
  if (m == 0) return true;
  const auto it = std::find(b.begin(), b.end(), a[0]);
  if (it == b.end()) return false;
  const std::size_t s = std::size_t(it - b.begin());
  bool forward = true, backward = true;
  for (std::size_t i = 0; i < m; ++i) {
    if (a[i] != b[(s + i) % m]) forward = false;
    if (a[i] != b[(s + m - i) % m]) backward = false;
  }
  return forward || backward;
}

}  // namespace ishape::test

#include <CGAL/Polygon_2_algorithms.h>

namespace ishape::test {

bool strictly_inside(std::span<const Point2> points, std::span<const VertexId> cycle,
                     const Point2& q) {
  std::vector<K::Point_2> poly;
  poly.reserve(cycle.size());
  for (VertexId v : cycle) poly.emplace_back(points[v].x, points[v].y);
  return CGAL::bounded_side_2(poly.begin(), poly.end(), K::Point_2(q.x, q.y), K()) ==
         CGAL::ON_BOUNDED_SIDE;
}

}  // namespace ishape::test
