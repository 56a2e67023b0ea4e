#include "ishape/recon3d/sculpt3d.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>

#include "ishape/core/union_find.h"
#include "ishape/recon3d/geometry3d.h"

namespace ishape {

namespace {
constexpr int kOutside = 0, kBubble = -1;

// Σ H_e over the surface edges at the given vertices (each edge once).
double local_mean_curvature(const LabelState3d& s, std::span<const VertexId> vertices) {
  const FlatDt3& dt = *s.dt;
  std::vector<EdgeId> edges;
  for (VertexId v : vertices)
    for_each_triangle_at(dt, v, [&](TriangleId t) {
      if (s.on_surface(t))
        for (EdgeId e : dt.tri_e[t]) edges.push_back(e);
    });
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  double sum = 0;
  for (EdgeId e : edges) sum += surface_edge_curvature(s, e).value_or(0);
  return sum;
}
}  // namespace

std::optional<double> surface_edge_curvature(const LabelState3d& s, EdgeId e) {
  const FlatDt3& dt = *s.dt;
  const VertexId x = dt.edge_v[e][0], y = dt.edge_v[e][1];
  VertexId apex[2];
  int k = 0;
  for (TriangleId t : dt.triangles_around(e)) {
    if (!s.on_surface(t)) continue;
    if (k == 2) return std::nullopt;
    for (VertexId w : dt.tri_v[t])
      if (w != x && w != y) apex[k] = w;
    ++k;
  }
  if (k == 0) return 0.0;
  if (k == 1) return std::nullopt;
  const auto& P = dt.points;
  return geom::edge_mean_curvature(P[x], P[y], P[apex[0]], P[apex[1]]);
}

double surface_mean_curvature(const LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  // Each surface triangle hands its apex to its three edges, in triangle order, which is the
  // order in which surface_edge_curvature meets them around an edge: the same two apexes in the
  // same order, without walking every triangle around every edge (3·10^6 edges at 10^6 points:
  // 0.38 -> 0.23 s). Only edges with exactly two surface triangles have a curvature; summed in edge
  // order, as over every edge, since the others add exactly 0.
  struct Apexes {
    VertexId first, second;
    std::uint32_t count;
  };
  std::vector<Apexes> at(dt.num_edges(), {kNone, kNone, 0});
  for (TriangleId t : surface_triangles(s))
    for (int k = 0; k < 3; ++k) {
      Apexes& a = at[dt.tri_e[t][k]];
      // Edges v0v1, v0v2, v1v2 (tri_e's order) have apexes v2, v1, v0.
      const VertexId apex = dt.tri_v[t][2 - k];
      (a.count == 0 ? a.first : a.second) = apex;
      ++a.count;
    }
  std::vector<EdgeId> edges;
  for (EdgeId e = 0; e < dt.num_edges(); ++e)
    if (at[e].count == 2) edges.push_back(e);
  std::vector<double> h(edges.size(), 0);
  const auto& P = dt.points;
  parallel_for_range(edges.size(), [&](std::size_t k) {
    const EdgeId e = edges[k];
    h[k] = geom::edge_mean_curvature(P[dt.edge_v[e][0]], P[dt.edge_v[e][1]], P[at[e].first], P[at[e].second]);
  });
  double sum = 0;
  for (double x : h) sum += x;
  return sum;
}

Sculpture3d sculpt_3d(LabelState3d& s, std::span<const std::uint8_t> wall) {
  const FlatDt3& dt = *s.dt;
  const VertexId n = dt.num_vertices();
  const CellId nc = dt.num_cells();
  const auto& P = dt.points;
  Sculpture3d r;
  std::vector<std::array<VertexId, 2>> scratch;

  // Inside parts split by the walls; a vertex is thin when surface and inner walls form one fan.
  const auto inner = cell_components(
      dt, [&](CellId c) { return !s.outside[c]; }, [&](TriangleId t) { return t != kNone && !wall[t]; });
  auto kept = [&](TriangleId t) {
    const auto& c = dt.tri_c[t];
    return s.on_surface(t) || (wall[t] && !s.outside[c[0]] && !s.outside[c[1]]);
  };
  std::vector<std::uint8_t> interior(nc, 0);  // per inner component
  std::vector<TriangleId> kept_triangles;
  for (TriangleId t = 0; t < dt.num_triangles(); ++t)
    if (kept(t)) kept_triangles.push_back(t);
  const std::vector<FanStatus> thin = fan_statuses(dt, kept_triangles);
  for (VertexId v = 0; v < n; ++v) {
    if (thin[v] != FanStatus::one_fan) continue;
    for (CellId c : dt.cells_around(v))
      if (!s.outside[c]) interior[inner[c]] = 1;
  }
  // Labels: 0 outside, k > 0 the k-th interior component, -1 bubble.
  std::vector<int> label(nc, kOutside);
  std::vector<int> interior_label(nc, 0);
  for (CellId c = 0; c < nc; ++c) {
    if (s.outside[c]) continue;
    const std::uint32_t k = inner[c];
    if (!interior[k]) {
      label[c] = kBubble;
      ++r.bubble_cells;
      continue;
    }
    if (!interior_label[k]) interior_label[k] = int(++r.interior_components);
    label[c] = interior_label[k];
  }
  {
    std::vector<std::uint8_t> seen(nc, 0);
    for (CellId c = 0; c < nc; ++c)
      if (label[c] == kBubble && !seen[inner[c]]) seen[inner[c]] = 1, ++r.bubbles;
  }

  // The facet of smallest circumradius of each bubble cell (ties: smaller triangle id), cached.
  std::vector<std::int8_t> small_facet(nc, -1);
  auto smallest_circle_facet = [&](CellId q) {
    if (small_facet[q] >= 0) return int(small_facet[q]);
    int best = 0;
    double best_r = INFINITY;
    for (int i = 0; i < 4; ++i) {
      const auto& v = dt.tri_v[dt.cell_t[q][i]];
      const double rad = geom::circumradius(P[v[0]], P[v[1]], P[v[2]]);
      if (rad < best_r || (rad == best_r && dt.cell_t[q][i] < dt.cell_t[q][best])) best = i, best_r = rad;
    }
    small_facet[q] = std::int8_t(best);
    return best;
  };
  // The cells around a vertex (or an edge) are connected through its triangles, so it lies on
  // component a's boundary exactly when some of them are in a and some are not.
  auto vertex_on_boundary = [&](VertexId v, int a) {
    bool in = false, out = false;
    for (CellId c : dt.cells_around(v)) {
      (label[c] == a ? in : out) = true;
      if (in && out) return true;
    }
    return false;
  };
  auto edge_on_boundary = [&](VertexId x, VertexId y, int a) {
    bool in = false, out = false;
    for (CellId c : dt.cells_around(x)) {
      const auto& v = dt.cell_v[c];
      if (v[0] != y && v[1] != y && v[2] != y && v[3] != y) continue;
      (label[c] == a ? in : out) = true;
      if (in && out) return true;
    }
    return false;
  };
  // Priority of moving bubble cell q into component a: λ of its largest shared facet, or < 0.
  auto priority = [&](CellId q, int a) -> double {
    if (label[q] != kBubble) return -1;
    int shared[4], count = 0;
    for (int i = 0; i < 4; ++i)
      if (label[dt.cell_n[q][i]] == a) shared[count++] = i;
    if (count == 0 || count > 2) return -1;
    const int small = smallest_circle_facet(q);
    for (int k = 0; k < count; ++k)
      if (shared[k] == small) return -1;
    if (count == 1 && vertex_on_boundary(dt.cell_v[q][shared[0]], a)) return -1;
    if (count == 2 && edge_on_boundary(dt.cell_v[q][shared[0]], dt.cell_v[q][shared[1]], a))
      return -1;
    double best = 0;
    for (int k = 0; k < count; ++k) best = std::max(best, dt.tri_len2[dt.cell_t[q][shared[k]]]);
    return best;
  };
  using Entry = std::tuple<double, CellId, int>;
  auto later = [](const Entry& x, const Entry& y) {  // largest first, then smaller cell, label
    if (std::get<0>(x) != std::get<0>(y)) return std::get<0>(x) < std::get<0>(y);
    if (std::get<1>(x) != std::get<1>(y)) return std::get<1>(x) > std::get<1>(y);
    return std::get<2>(x) > std::get<2>(y);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> heap(later);
  auto push_cell = [&](CellId q) {
    if (label[q] != kBubble) return;
    int seen[4], m = 0;
    for (int i = 0; i < 4; ++i) {
      const int a = label[dt.cell_n[q][i]];
      if (a == kBubble || std::find(seen, seen + m, a) != seen + m) continue;
      seen[m++] = a;
      if (const double p = priority(q, a); p >= 0) heap.push({p, q, a});
    }
  };
  for (CellId q = 0; q < nc; ++q) push_cell(q);
  while (!heap.empty()) {
    const auto [p, q, a] = heap.top();
    heap.pop();
    const double now = priority(q, a);
    if (now < 0) continue;
    if (now != p) {
      heap.push({now, q, a});
      continue;
    }
    label[q] = a;
    if (a == kOutside) s.outside[q] = 1, ++r.moved_outside;
    else ++r.moved_inside;
    // Only q's face neighbours can gain a priority or a higher one (their facets shared with a
    // changed). Any other bubble cell around q's vertices keeps its facets' labels; a vertex or
    // edge of q can only become part of a's boundary, never leave it (q only joined a), so such a
    // cell's moves can only turn illegal, which the check at the pop above catches.
    for (CellId c : dt.cell_n[q])
      if (label[c] == kBubble) push_cell(c);
  }

  // Membranes: what is left of each bubble, face-connected, in the order of its smallest cell.
  const auto groups = cell_components(
      dt, [&](CellId c) { return label[c] == kBubble; }, [](TriangleId t) { return t != kNone; });
  std::vector<std::vector<CellId>> members;
  for (CellId c = 0; c < nc; ++c) {
    if (groups[c] == kNone) continue;
    if (groups[c] >= members.size()) members.resize(groups[c] + 1);
    members[groups[c]].push_back(c);
  }
  // Outside regions (face-connected), merged as membranes join them: a membrane whose removal
  // lowers the Euler characteristic by more than the regions it merges would open a handle.
  std::vector<std::uint32_t> region;
  CompactSets merged;
  std::vector<EdgeId> euler_scratch;
  auto handles_opened = [&](std::span<const CellId> cells, std::span<const VertexId> vertices, long euler_inside) {
    const long drop = euler_inside - surface_euler_near(s, vertices, euler_scratch);
    if (drop <= 0) return false;  // no region needed (their count is at least 1)
    if (region.empty()) {
      region = cell_components(
          dt, [&](CellId c) { return s.outside[c] && label[c] == kOutside; }, [](TriangleId t) { return t != kNone; });
      std::uint32_t count = 0;
      for (std::uint32_t x : region)
        if (x != kNone) count = std::max(count, x + 1);
      merged.reset(count);
    }
    std::vector<std::uint32_t> roots;
    for (CellId c : cells)
      for (int i = 0; i < 4; ++i) {
        const CellId d = dt.cell_n[c][i];
        if (label[d] == kOutside && region[d] != kNone) roots.push_back(merged.find(region[d]));
      }
    std::sort(roots.begin(), roots.end());
    roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
    return drop > 2 * (long(roots.size()) - 1);
  };
  auto merge_regions = [&](std::span<const CellId> cells) {
    if (region.empty()) return;
    std::uint32_t first = kNone;
    for (CellId c : cells)
      for (int i = 0; i < 4; ++i) {
        const CellId d = dt.cell_n[c][i];
        if (label[d] != kOutside || region[d] == kNone) continue;
        if (first == kNone) first = region[d];
        else merged.unite(first, region[d]);
      }
  };
  for (const auto& cells : members) {
    bool touches_outside = false;
    std::vector<VertexId> vertices;
    for (CellId c : cells) {
      for (int i = 0; i < 4; ++i) touches_outside |= s.outside[dt.cell_n[c][i]] != 0;
      for (VertexId v : dt.cell_v[c]) vertices.push_back(v);
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    auto violations = [&] {
      std::size_t bad = 0;
      for (VertexId v : vertices) bad += surface_fan_status(s, v, scratch) != FanStatus::one_fan;
      return bad;
    };
    const std::size_t bad_inside = violations();
    bool give_outside = false;
    if (touches_outside) {
      const double h_inside = local_mean_curvature(s, vertices);
      const long euler_inside = bad_inside == 0 ? surface_euler_near(s, vertices, euler_scratch) : 0;
      for (CellId c : cells) s.outside[c] = 1;
      const std::size_t bad_outside = violations();
      const double h_outside = local_mean_curvature(s, vertices);
      if (bad_outside == 0 && (bad_inside > 0 || h_outside < h_inside)) {
        give_outside = bad_inside > 0 || !handles_opened(cells, vertices, euler_inside);
      } else if (bad_outside > 0 && bad_inside > 0) {
        give_outside = bad_outside < bad_inside;
        ++r.membranes_no_legal_choice;
      }
      if (!give_outside)
        for (CellId c : cells) s.outside[c] = 0;
    } else if (bad_inside > 0) {
      ++r.membranes_no_legal_choice;
    }
    if (give_outside) merge_regions(cells);
    for (CellId c : cells) label[c] = give_outside ? kOutside : kBubble;
    ++(give_outside ? r.membranes_outside : r.membranes_inside);
  }
  return r;
}

}  // namespace ishape
