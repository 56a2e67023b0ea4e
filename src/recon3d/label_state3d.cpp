#include "ishape/recon3d/label_state3d.h"

#include <algorithm>

namespace ishape {

FanStatus surface_fan_status(const LabelState3d& s, VertexId v,
                             std::vector<std::array<VertexId, 2>>& scratch) {
  // fan_status with the surface as the set, read from the cells alone: each surface triangle at
  // v is the facet of its one outside cell towards a cell that is not, so no triangle's arrays
  // are touched (the stages call this millions of times, and those reads missed the cache).
  const FlatDt3& dt = *s.dt;
  const VertexId inf = dt.infinite_vertex();
  scratch.clear();
  for (CellId c : dt.cells_around(v)) {
    if (!s.outside[c]) continue;
    const auto& cv = dt.cell_v[c];
    for (int i = 0; i < 4; ++i) {
      if (cv[i] == v || s.outside[dt.cell_n[c][i]]) continue;
      VertexId x = kNone, y = kNone;
      for (int k = 0; k < 4; ++k)
        if (k != i && cv[k] != v) (x == kNone ? x : y) = cv[k];
      if (x == inf || y == inf) continue;  // not a triangle: the facet has the infinite vertex
      scratch.push_back({x, y});
      scratch.push_back({y, x});
    }
  }
  return link_fan_status(scratch);
}

std::vector<FanStatus> fan_statuses(const FlatDt3& dt, std::span<const TriangleId> triangles) {
  const VertexId n = dt.num_vertices();
  std::vector<std::uint32_t> begin(std::size_t(n) + 1, 0);
  for (TriangleId t : triangles)
    for (VertexId v : dt.tri_v[t]) begin[v + 1] += 2;
  for (VertexId v = 0; v < n; ++v) begin[v + 1] += begin[v];
  std::vector<std::array<VertexId, 2>> links(begin[n]);
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (TriangleId t : triangles) {
    const auto& v = dt.tri_v[t];
    for (int k = 0; k < 3; ++k) {
      const VertexId x = v[(k + 1) % 3], y = v[(k + 2) % 3];
      links[fill[v[k]]++] = {x, y};
      links[fill[v[k]]++] = {y, x};
    }
  }
  std::vector<FanStatus> out(n);
  parallel_for_range(n, [&](std::size_t v) {
    out[v] = link_fan_status(std::span(links.data() + begin[v], begin[v + 1] - begin[v]));
  });
  return out;
}

std::vector<VertexId> non_manifold_vertices(const LabelState3d& s) {
  const auto status = fan_statuses(*s.dt, surface_triangles(s));
  std::vector<VertexId> out;
  for (VertexId v = 0; v < status.size(); ++v)
    if (status[v] == FanStatus::non_manifold) out.push_back(v);
  return out;
}

std::vector<std::uint8_t> flood_outside(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                                        std::vector<std::uint32_t>* depth) {
  const CellId nc = dt.num_cells();
  std::vector<std::uint8_t> outside(nc, 0);
  if (depth) depth->assign(nc, kNone);
  // Breadth first, so the depth is the fewest crossings; the set itself does not depend on it.
  std::vector<CellId> layer, next;
  for (CellId c = 0; c < nc; ++c)
    if (dt.is_infinite(c)) outside[c] = 1, layer.push_back(c);
  for (std::uint32_t d = 0; !layer.empty(); ++d) {
    next.clear();
    for (std::size_t k = 0; k < layer.size(); ++k) {
      const CellId c = layer[k];
      // The layer's cells lie anywhere in memory: fetch their rows 16 cells ahead, and 8 ahead
      // what those rows point to (the holes stage, three floods, on 10^6 points: 6.55-6.63 ->
      // 6.06-6.07 s, the same output).
      if (k + 16 < layer.size()) {
        __builtin_prefetch(&dt.cell_t[layer[k + 16]]);
        __builtin_prefetch(&dt.cell_n[layer[k + 16]]);
      }
      if (k + 8 < layer.size()) {
        const CellId a = layer[k + 8];
        for (int i = 0; i < 4; ++i) {
          if (dt.cell_t[a][i] != kNone) __builtin_prefetch(&wall[dt.cell_t[a][i]]);
          __builtin_prefetch(&outside[dt.cell_n[a][i]]);
        }
      }
      if (depth) (*depth)[c] = d;
      for (int i = 0; i < 4; ++i) {
        const TriangleId t = dt.cell_t[c][i];
        if (t != kNone && wall[t]) continue;
        const CellId n = dt.cell_n[c][i];
        if (outside[n]) continue;
        outside[n] = 1;
        // Infinite cells are all seeded at depth 0, so crossing an infinite triangle never
        // reaches a new cell; every step here crosses one finite triangle.
        next.push_back(n);
      }
    }
    layer.swap(next);
  }
  return outside;
}

std::vector<TriangleId> surface_triangles(const LabelState3d& s) {
  std::vector<TriangleId> out;
  for_each_surface_triangle(s, [&](TriangleId t) { out.push_back(t); });
  return out;
}

}  // namespace ishape

namespace ishape {
std::size_t fill_cavities(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  std::vector<std::uint8_t> reached(dt.num_cells(), 0);
  std::vector<CellId> stack;
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (dt.is_infinite(c)) reached[c] = 1, stack.push_back(c);
  while (!stack.empty()) {
    const CellId c = stack.back();
    stack.pop_back();
    for (CellId d : dt.cell_n[c])
      if (s.outside[d] && !reached[d]) reached[d] = 1, stack.push_back(d);
  }
  std::size_t filled = 0;
  for (CellId c = 0; c < dt.num_cells(); ++c)
    if (s.outside[c] && !reached[c]) s.outside[c] = 0, ++filled;
  return filled;
}

long surface_euler_near(const LabelState3d& s, std::span<const VertexId> vertices,
                        std::vector<EdgeId>& edges) {
  const FlatDt3& dt = *s.dt;
  auto in = [&](VertexId w) { return std::binary_search(vertices.begin(), vertices.end(), w); };
  long v_count = 0, f_count = 0;
  edges.clear();
  for (VertexId v : vertices) {
    bool on = false;
    for_each_triangle_at(dt, v, [&](TriangleId t) {
      if (!s.on_surface(t)) return;
      on = true;
      const auto& tv = dt.tri_v[t];
      if (tv[0] == v && in(tv[1]) && in(tv[2])) ++f_count;  // once, from its smallest vertex
      for (EdgeId e : dt.tri_e[t])
        if (dt.edge_v[e][0] == v && in(dt.edge_v[e][1])) edges.push_back(e);
    });
    v_count += on;
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return v_count - long(edges.size()) + f_count;
}

}  // namespace ishape
