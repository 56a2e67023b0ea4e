// include/ishape/recon3d/label_state3d.h
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "ishape/core/parallel.h"
#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// The label engine in 3D (ALGORITHMS.md §2): every cell of the Delaunay triangulation, infinite
// ones included, is outside or not; the surface is the set of triangles with an outside cell on
// one side and a non-outside cell on the other. Infinite cells are always outside and never move,
// so the surface is always closed and free of self-intersections; what the stages must watch is
// manifoldness at vertices, which `fan_status` decides.
struct LabelState3d {
  const FlatDt3* dt = nullptr;
  std::vector<std::uint8_t> outside;  // per cell

  bool on_surface(TriangleId t) const {
    const auto& c = dt->tri_c[t];
    return outside[c[0]] != outside[c[1]];
  }
};

// Calls f(t) for every surface triangle, ascending. A triangle's second cell lies anywhere in
// memory, so its label is fetched a few triangles ahead (a pass over 1.3·10^7 triangles is
// bound by those reads).
template <class F>
void for_each_surface_triangle(const LabelState3d& s, F&& f) {
  const FlatDt3& dt = *s.dt;
  const TriangleId nt = dt.num_triangles();
  for (TriangleId t = 0; t < nt; ++t) {
    if (t + 32 < nt) __builtin_prefetch(&s.outside[dt.tri_c[t + 32][1]]);
    if (s.on_surface(t)) f(t);
  }
}

// Components of the cells with `member(c)`, connected across the facets with `joins(t)` (t is
// kNone for a facet between two infinite cells), numbered from 0 in the order of their smallest
// cell; kNone for non-members. `count` gets their number. Breadth first (the components and
// their numbers do not depend on the order), so the cells to visit are known ahead and their rows
// are fetched early (a face-connected walk over 10^6 points' cells is bound by those reads);
// `fetch(c)` may prefetch what member(c) will read.
struct NoFetch {
  void operator()(CellId) const {}
};
template <class Member, class Joins, class Fetch = NoFetch>
std::vector<std::uint32_t> cell_components(const FlatDt3& dt, Member member, Joins joins,
                                           std::uint32_t* count = nullptr, Fetch fetch = {}) {
  std::vector<std::uint32_t> comp(dt.num_cells(), kNone);
  std::vector<CellId> queue;
  std::uint32_t n = 0;
  for (CellId c0 = 0; c0 < dt.num_cells(); ++c0) {
    if (!member(c0) || comp[c0] != kNone) continue;
    comp[c0] = n;
    queue.assign(1, c0);
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const CellId c = queue[k];
      if (k + 16 < queue.size()) {
        __builtin_prefetch(&dt.cell_n[queue[k + 16]]);
        __builtin_prefetch(&dt.cell_t[queue[k + 16]]);
      }
      if (k + 8 < queue.size())
        for (CellId d : dt.cell_n[queue[k + 8]]) __builtin_prefetch(&comp[d]), fetch(d);
      for (int i = 0; i < 4; ++i) {
        const CellId d = dt.cell_n[c][i];
        if (comp[d] == kNone && member(d) && joins(dt.cell_t[c][i])) comp[d] = n, queue.push_back(d);
      }
    }
    ++n;
  }
  if (count) *count = n;
  return comp;
}

// Calls f(t) once for every finite triangle containing v.
template <class F>
void for_each_triangle_at(const FlatDt3& dt, VertexId v, F&& f) {
  for (CellId c : dt.cells_around(v))
    for (int i = 0; i < 4; ++i) {
      if (dt.cell_v[c][i] == v) continue;
      const TriangleId t = dt.cell_t[c][i];
      if (t != kNone && dt.tri_c[t][0] == c) f(t);  // each triangle once, from its first cell
    }
}

// How the triangles of a set around a vertex lie: none, exactly one closed fan (the vertex is a
// manifold vertex of the set: its link is one cycle), or anything else.
enum class FanStatus : std::uint8_t { none, one_fan, non_manifold };

// `in_set(t)` says which triangles belong to the set. `scratch` avoids allocations in hot loops.
template <class InSet>
FanStatus fan_status(const FlatDt3& dt, VertexId v, InSet&& in_set,
                     std::vector<std::array<VertexId, 2>>& scratch);
// fan_status with the surface triangles as the set, read from the cells around v alone (the
// stages' hot path; tests compare it with fan_status).
FanStatus surface_fan_status(const LabelState3d& s, VertexId v,
                             std::vector<std::array<VertexId, 2>>& scratch);

// The fan status of a vertex from its half-links (both directions of the edge opposite it in
// each of its triangles); sorts them.
FanStatus link_fan_status(std::span<std::array<VertexId, 2>> links);

// The fan status of every vertex for one triangle set, given as its triangles (each once): the
// half-links are gathered per vertex by a counting sort, then each vertex is checked on its own
// in parallel (so the result does not depend on the schedule). Cheaper than asking every vertex
// of the triangulation about its whole star.
std::vector<FanStatus> fan_statuses(const FlatDt3& dt, std::span<const TriangleId> triangles);

// The surface vertices whose surface triangles are not one closed fan, ascending.
std::vector<VertexId> non_manifold_vertices(const LabelState3d& s);

// The outside of a wall set: cells reachable from the infinite cells without crossing a wall
// triangle (infinite triangles are never walls). With `depth`, also each outside cell's number of
// crossings from the infinite cells (0 for them; kNone for cells not outside).
std::vector<std::uint8_t> flood_outside(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                                        std::vector<std::uint32_t>* depth = nullptr);

// V - E + F of the surface simplices whose vertices all lie in `vertices` (sorted ascending). A
// label change of cells whose vertices are all in that set changes no other surface simplex, so
// the difference of the counts before and after is the change of the surface's Euler
// characteristic (with every vertex, the count is the whole surface's). `edges` is scratch.
long surface_euler_near(const LabelState3d& s, std::span<const VertexId> vertices,
                        std::vector<EdgeId>& edges);

// Surface triangles in id order.
std::vector<TriangleId> surface_triangles(const LabelState3d& s);

// ---------------------------------------------------------------------------------------------
template <class InSet>
FanStatus fan_status(const FlatDt3& dt, VertexId v, InSet&& in_set,
                     std::vector<std::array<VertexId, 2>>& links) {
  // Each triangle at v contributes its opposite edge to v's link, as two directed half-links.
  links.clear();
  for_each_triangle_at(dt, v, [&](TriangleId t) {
    if (!in_set(t)) return;
    const auto& tv = dt.tri_v[t];
    VertexId x = tv[0], y = tv[1];
    if (tv[0] == v) x = tv[1], y = tv[2];
    else if (tv[1] == v) y = tv[2];
    links.push_back({x, y});
    links.push_back({y, x});
  });
  return link_fan_status(links);
}

inline FanStatus link_fan_status(std::span<std::array<VertexId, 2>> links) {
  if (links.empty()) return FanStatus::none;
  std::sort(links.begin(), links.end());
  const std::size_t m = links.size();
  // One fan: every link vertex has exactly two link neighbours and the link is one cycle.
  if (m % 2 != 0) return FanStatus::non_manifold;
  for (std::size_t i = 0; i < m; i += 2)
    if (links[i][0] != links[i + 1][0] || (i + 2 < m && links[i + 2][0] == links[i][0]))
      return FanStatus::non_manifold;
  auto neighbours = [&](VertexId x) {
    const auto it = std::lower_bound(links.begin(), links.end(), std::array<VertexId, 2>{x, 0});
    return std::array<VertexId, 2>{(*it)[1], (*(it + 1))[1]};
  };
  const VertexId start = links[0][0];
  VertexId prev = start, cur = links[0][1];
  std::size_t steps = 1;
  while (cur != start) {
    const auto nb = neighbours(cur);
    const VertexId next = nb[0] != prev ? nb[0] : nb[1];
    prev = cur, cur = next;
    if (++steps > m / 2) return FanStatus::non_manifold;
  }
  return steps == m / 2 ? FanStatus::one_fan : FanStatus::non_manifold;
}

}  // namespace ishape

namespace ishape {
// Outside cells that the infinite cells cannot reach through outside cells (cavities sealed by
// earlier label changes) become inside, so the outside is always one region. Returns how many.
std::size_t fill_cavities(LabelState3d& s);
}  // namespace ishape
