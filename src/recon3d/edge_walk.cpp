#include "ishape/recon3d/edge_walk.h"

#include <numbers>
#include <stdexcept>

#include "ishape/recon3d/geometry3d.h"

namespace ishape {

namespace {
VertexId apex_of(const FlatDt3& dt, TriangleId t, VertexId x, VertexId y) {
  for (VertexId v : dt.tri_v[t])
    if (v != x && v != y) return v;
  return kNone;
}

// 2π minus the angles of the finite cells around edge xy, found by one turn around it.
double angle_outside_hull(const FlatDt3& dt, CellId q, VertexId x, VertexId y, VertexId a) {
  const auto& P = dt.points;
  const VertexId inf = dt.infinite_vertex();
  double finite = 0;
  const CellId start = q;
  for (int guard = 0; guard < 1 << 20; ++guard) {
    const RingStep s = next_around_edge(dt, q, x, y, a);
    if (a != inf && s.apex != inf) finite += geom::halfplane_angle(P[x], P[y], P[a], P[s.apex]);
    q = dt.cell_n[q][s.facet];
    a = s.apex;
    if (q == start) return 2 * std::numbers::pi - finite;
  }
  throw std::logic_error("angle_outside_hull: the ring around an edge does not close");
}
}  // namespace

EdgeWalkEnd walk_to_wall(const FlatDt3& dt, std::span<const std::uint8_t> wall, TriangleId t,
                         VertexId x, VertexId y, CellId q, bool with_angle) {
  const auto& P = dt.points;
  const VertexId inf = dt.infinite_vertex();
  VertexId a = apex_of(dt, t, x, y);
  double angle = 0;
  bool hull_counted = false;
  for (int guard = 0; guard < 1 << 20; ++guard) {
    const RingStep s = next_around_edge(dt, q, x, y, a);
    if (with_angle) {
      if (a != inf && s.apex != inf) {
        angle += geom::halfplane_angle(P[x], P[y], P[a], P[s.apex]);
      } else if (!hull_counted) {  // the first of the two infinite cells around the edge
        angle += angle_outside_hull(dt, q, x, y, a);
        hull_counted = true;
      }
    }
    const TriangleId next = dt.cell_t[q][s.facet];
    if (next != kNone && wall[next]) return {next, q, angle};
    q = dt.cell_n[q][s.facet];
    a = s.apex;
  }
  throw std::logic_error("walk_to_wall: no wall around an edge");
}

}  // namespace ishape
