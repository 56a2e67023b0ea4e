// Conforming (Algorithm 12) in label form. Every flag of an edge or a vertex is read from the
// labels and walls of its own star, so after cells change only the edges and vertices of those
// cells are looked at again: the "local operation" of the thesis' Lemma 12. The outside itself is
// re-flooded after each pass, since a filled cell can seal a pocket off from infinity.
#include "ishape/recon3d/conform3d.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "ishape/core/parallel.h"
#include "ishape/core/union_find.h"
#include "ishape/recon3d/connect_components3d.h"
#include "ishape/recon3d/label_state3d.h"

namespace ishape {

namespace {


struct Scratch {
  std::vector<CellId> cells;
  CompactSets sets;  // over the few cells of one star or ring
  std::vector<EdgeId> edges;
  std::vector<std::array<VertexId, 2>> links;
  std::vector<VertexId> link_vertices, required;
  std::vector<std::uint32_t> components;
};

bool hull_wall(const FlatDt3& dt, std::span<const std::uint8_t> wall,
               std::span<const std::uint8_t> outside, TriangleId t) {
  return wall[t] && (outside[dt.tri_c[t][0]] || outside[dt.tri_c[t][1]]);
}

// `cc_of(c)`: the closed component of a non-outside cell (any id that is the same exactly for
// cells of one face-connected non-outside region).
template <class CcOf>
std::uint8_t edge_flags(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                        std::span<const std::uint8_t> outside, EdgeId e, Scratch& s, CcOf&& cc_of) {
  const auto ring = dt.triangles_around(e);
  bool hull = false;
  for (TriangleId t : ring) hull = hull || hull_wall(dt, wall, outside, t);
  if (!hull) return 0;
  s.cells.clear();
  for (TriangleId t : ring)
    for (CellId c : dt.tri_c[t])
      if (std::find(s.cells.begin(), s.cells.end(), c) == s.cells.end()) s.cells.push_back(c);
  auto slot = [&](CellId c) {
    return std::uint32_t(std::find(s.cells.begin(), s.cells.end(), c) - s.cells.begin());
  };
  s.sets.reset(s.cells.size());
  // Outside cells join across non-walls; non-outside cells across any triangle (an interior wall
  // does not split a closed sheet).
  for (TriangleId t : ring) {
    const CellId a = dt.tri_c[t][0], b = dt.tri_c[t][1];
    if (outside[a] != outside[b] || (outside[a] && wall[t])) continue;
    s.sets.unite(slot(a), slot(b));
  }
  // The two infinite cells of a hull edge meet across their infinite facet, never a wall.
  std::uint32_t infinite = kNone;
  for (std::uint32_t i = 0; i < s.cells.size(); ++i)
    if (dt.is_infinite(s.cells[i])) infinite == kNone ? void(infinite = i) : s.sets.unite(infinite, i);
  unsigned outside_arcs = 0, inside_arcs = 0;
  s.components.clear();
  for (std::uint32_t i = 0; i < s.cells.size(); ++i)
    if (s.sets.find(i) == i) {
      if (outside[s.cells[i]]) ++outside_arcs;
      else ++inside_arcs, s.components.push_back(cc_of(s.cells[i]));
    }
  std::sort(s.components.begin(), s.components.end());
  const bool two_ccs = std::unique(s.components.begin(), s.components.end()) - s.components.begin() > 1;
  return std::uint8_t((outside_arcs > 1 ? kEdgeDeflated : 0) | (two_ccs ? kEdgePinched : 0));
}

// Whether link edges (one per deflated triangle at a vertex) and required link vertices (one per
// deflated edge) can all lie on one cycle of the link: each link vertex on at most two link
// edges, and a closed cycle only if it is everything there is.
bool one_umbrella_possible(Scratch& s) {
  auto& lv = s.link_vertices;
  lv.clear();
  for (const auto& l : s.links) lv.push_back(l[0]), lv.push_back(l[1]);
  std::sort(lv.begin(), lv.end());
  for (std::size_t i = 0; i + 2 < lv.size(); ++i)
    if (lv[i] == lv[i + 2]) return false;  // degree > 2
  lv.erase(std::unique(lv.begin(), lv.end()), lv.end());
  auto slot = [&](VertexId x) {
    return std::uint32_t(std::lower_bound(lv.begin(), lv.end(), x) - lv.begin());
  };
  s.sets.reset(lv.size());
  bool cycle = false;
  for (const auto& l : s.links) {
    const std::uint32_t a = s.sets.find(slot(l[0])), b = s.sets.find(slot(l[1]));
    if (a == b) cycle = true;
    else s.sets.unite(a, b);
  }
  if (!cycle) return true;
  std::size_t pieces = 0;
  for (std::uint32_t i = 0; i < lv.size(); ++i) pieces += s.sets.find(i) == i;
  if (pieces > 1) return false;
  for (VertexId w : s.required)
    if (!std::binary_search(lv.begin(), lv.end(), w)) return false;
  return true;
}

std::uint8_t vertex_flags(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                          std::span<const std::uint8_t> outside,
                          std::span<const std::uint8_t> edge_flag, VertexId v, Scratch& s) {
  bool hull = false;
  s.links.clear(), s.edges.clear(), s.required.clear();
  for_each_triangle_at(dt, v, [&](TriangleId t) {
    const auto& c = dt.tri_c[t];
    hull = hull || hull_wall(dt, wall, outside, t);
    if (wall[t] && outside[c[0]] && outside[c[1]]) {
      const auto& tv = dt.tri_v[t];
      s.links.push_back(tv[0] == v ? std::array{tv[1], tv[2]}
                        : tv[1] == v ? std::array{tv[0], tv[2]}
                                     : std::array{tv[0], tv[1]});
    }
    for (EdgeId e : dt.tri_e[t])
      if (dt.edge_v[e][0] == v || dt.edge_v[e][1] == v) s.edges.push_back(e);
  });
  if (!hull) return 0;
  // Outside groups: outside cells of the star joined across non-wall triangles at v.
  const auto star = dt.cells_around(v);  // ascending
  s.sets.reset(star.size());
  for (std::uint32_t k = 0; k < star.size(); ++k) {
    const CellId c = star[k];
    if (!outside[c]) continue;
    for (int i = 0; i < 4; ++i) {
      if (dt.cell_v[c][i] == v) continue;
      const TriangleId t = dt.cell_t[c][i];
      if (t != kNone && wall[t]) continue;
      const CellId d = dt.cell_n[c][i];
      s.sets.unite(k, std::uint32_t(std::lower_bound(star.begin(), star.end(), d) - star.begin()));
    }
  }
  std::size_t groups = 0;
  for (std::uint32_t k = 0; k < star.size(); ++k) groups += outside[star[k]] && s.sets.find(k) == k;
  std::sort(s.edges.begin(), s.edges.end());
  s.edges.erase(std::unique(s.edges.begin(), s.edges.end()), s.edges.end());
  for (EdgeId e : s.edges)
    if (edge_flag[e] & kEdgeDeflated)
      s.required.push_back(dt.edge_v[e][0] == v ? dt.edge_v[e][1] : dt.edge_v[e][0]);
  std::uint8_t f = 0;
  if (groups > 1) f |= kVertexDeflated;
  if (groups > 1 && s.required.empty()) f |= kVertexIsolated;
  const bool in_deflated_part = groups > 1 || !s.links.empty() || !s.required.empty();
  if (in_deflated_part && !one_umbrella_possible(s)) f |= kVertexNoUmbrella;
  return f;
}

// An entity: a vertex (key = id) or an edge (key = 2^32 + id); keys order vertices before edges.
using Entity = std::uint64_t;
constexpr Entity kEdgeKey = Entity(1) << 32;

class Conformer {
 public:
  Conformer(const FlatDt3& dt, std::vector<std::uint8_t>& wall)
      : dt_(dt), wall_(wall), outside_(flood_outside(dt, wall)),
        flags_(conformity_flags(dt, wall, outside_)) {
    closed_.reset(dt.num_cells());
    for (CellId c = 0; c < dt.num_cells(); ++c)
      if (!outside_[c]) join_closed(c);
  }

  std::vector<Entity> nonconforming() const {
    std::vector<Entity> x;
    for (VertexId v = 0; v < dt_.num_vertices(); ++v)
      if (flags_.vertex[v] & (kVertexIsolated | kVertexNoUmbrella)) x.push_back(v);
    for (EdgeId e = 0; e < dt_.num_edges(); ++e)
      if (flags_.edge[e] & kEdgePinched) x.push_back(kEdgeKey + e);
    return x;
  }
  bool bad(Entity x) const {
    return x < kEdgeKey ? (flags_.vertex[x] & (kVertexIsolated | kVertexNoUmbrella)) != 0
                        : (flags_.edge[x - kEdgeKey] & kEdgePinched) != 0;
  }
  std::uint8_t vertex_flag(VertexId v) const { return flags_.vertex[v]; }

  // The first loop of Algorithm 12: the outside cells at x spanned by x's 1-neighbourhood on the
  // hull (the vertices of the hull triangles containing x).
  std::size_t fill_hull(Entity x) {
    std::vector<VertexId> ring;
    for_each_hull_triangle(x, [&](TriangleId t) {
      for (VertexId v : dt_.tri_v[t]) ring.push_back(v);
    });
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    std::size_t filled = 0;
    for (CellId c : cells_at(x)) {
      bool spanned = !dt_.is_infinite(c) && outside_[c];
      for (VertexId v : dt_.cell_v[c]) spanned = spanned && std::binary_search(ring.begin(), ring.end(), v);
      if (spanned) filled += fill(c);
    }
    return filled;
  }

  // The second loop: the outside cells on x's hull triangles, smallest Σλ of their triangles
  // that are not walls yet first (ties by cell id), until x conforms; else its whole star.
  void fill_addable(Entity x, Conforming3d& r) {
    auto cost = [&](CellId c) {
      double sum = 0;
      for (TriangleId t : dt_.cell_t[c])
        if (t != kNone && !wall_[t]) sum += std::sqrt(dt_.tri_len2[t]);
      return sum;
    };
    using Item = std::pair<double, CellId>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    auto push_candidates = [&] {
      for_each_hull_triangle(x, [&](TriangleId t) {
        for (CellId c : dt_.tri_c[t])
          if (!dt_.is_infinite(c) && outside_[c]) heap.push({cost(c), c});
      });
    };
    push_candidates();
    while (bad(x)) {
      if (heap.empty()) {
        r.star_cells += fill_star(x);
        recheck();
        return;
      }
      const auto [k, c] = heap.top();
      heap.pop();
      if (!outside_[c]) continue;
      if (const double now = cost(c); now != k) {
        heap.push({now, c});
        continue;
      }
      r.addable_cells += fill(c);
      recheck();
      push_candidates();
    }
  }

  std::size_t fill_star(Entity x) {
    std::size_t filled = 0;
    for (CellId c : cells_at(x)) filled += fill(c);
    return filled;
  }

  // The outside anew (a filled cell may have sealed a pocket), then the flags of what changed.
  void reflood() {
    std::vector<std::uint8_t> now = flood_outside(dt_, wall_);
    const std::size_t first = touched_.size();
    for (CellId c = 0; c < dt_.num_cells(); ++c)
      if (now[c] != outside_[c]) touched_.push_back(c);
    outside_ = std::move(now);
    for (std::size_t i = first; i < touched_.size(); ++i) join_closed(touched_[i]);
    recheck();
  }

  // The flags of the edges, then the vertices,, of the cells changed since the last call.
  void recheck() {
    std::vector<EdgeId> edges;
    std::vector<VertexId> vertices;
    for (CellId c : touched_) {
      for (TriangleId t : dt_.cell_t[c])
        if (t != kNone) edges.insert(edges.end(), dt_.tri_e[t].begin(), dt_.tri_e[t].end());
      for (VertexId v : dt_.cell_v[c])
        if (v != dt_.infinite_vertex()) vertices.push_back(v);
    }
    touched_.clear();
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    auto cc_of = [&](CellId c) { return closed_.find(c); };
    for (EdgeId e : edges) flags_.edge[e] = edge_flags(dt_, wall_, outside_, e, scratch_, cc_of);
    for (VertexId v : vertices)
      flags_.vertex[v] = vertex_flags(dt_, wall_, outside_, flags_.edge, v, scratch_);
  }
 private:
  std::size_t fill(CellId c) {
    if (dt_.is_infinite(c) || !outside_[c]) return 0;
    outside_[c] = 0;
    for (TriangleId t : dt_.cell_t[c])
      if (t != kNone) wall_[t] = 1;
    join_closed(c);
    touched_.push_back(c);
    return 1;
  }

  // Closed components only ever merge here (cells leave the outside, never join it).
  void join_closed(CellId c) {
    for (CellId d : dt_.cell_n[c])
      if (!outside_[d]) closed_.unite(c, d);
  }



  std::vector<CellId> cells_at(Entity x) const {
    if (x < kEdgeKey) {
      const auto star = dt_.cells_around(VertexId(x));
      return {star.begin(), star.end()};
    }
    std::vector<CellId> cells;
    for (TriangleId t : dt_.triangles_around(EdgeId(x - kEdgeKey)))
      for (CellId c : dt_.tri_c[t]) cells.push_back(c);
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    return cells;
  }

  template <class F>
  void for_each_hull_triangle(Entity x, F&& f) const {
    auto visit = [&](TriangleId t) {
      if (hull_wall(dt_, wall_, outside_, t)) f(t);
    };
    if (x < kEdgeKey) for_each_triangle_at(dt_, VertexId(x), visit);
    else
      for (TriangleId t : dt_.triangles_around(EdgeId(x - kEdgeKey))) visit(t);
  }

  const FlatDt3& dt_;
  std::vector<std::uint8_t>& wall_;
  std::vector<std::uint8_t> outside_;
  ConformityFlags flags_;
  CompactSets closed_;  // closed components: face-connected non-outside cells
  std::vector<CellId> touched_;
  Scratch scratch_;
};

}  // namespace

ConformityFlags conformity_flags(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                                 std::span<const std::uint8_t> outside) {
  ConformityFlags f;
  f.edge.assign(dt.num_edges(), 0);
  f.vertex.assign(dt.num_vertices(), 0);
  std::uint32_t count = 0;
  const std::vector<std::uint32_t> cc = label_regions(dt, outside, 0, count);
  parallel_for_range(f.edge.size(), [&](std::size_t e) {
    thread_local Scratch s;
    f.edge[e] = edge_flags(dt, wall, outside, EdgeId(e), s, [&](CellId c) { return cc[c]; });
  });
  parallel_for_range(f.vertex.size(), [&](std::size_t v) {
    thread_local Scratch s;
    f.vertex[v] = vertex_flags(dt, wall, outside, f.edge, VertexId(v), s);
  });
  return f;
}

Conforming3d conform_3d(const FlatDt3& dt, std::vector<std::uint8_t>& wall) {
  Conforming3d r;
  Conformer k(dt, wall);
  std::vector<Entity> x = k.nonconforming();
  for (Entity e : x) {
    if (e >= kEdgeKey) ++r.pinched_edges;
    else if (k.vertex_flag(VertexId(e)) & kVertexIsolated) ++r.isolated_vertices;
    else ++r.no_umbrella_vertices;
  }
  std::vector<Entity> seen = x;
  auto note = [&] {
    x = k.nonconforming();
    std::vector<Entity> merged;
    std::set_union(seen.begin(), seen.end(), x.begin(), x.end(), std::back_inserter(merged));
    seen = std::move(merged);
  };
  // Each pass fills at least one cell (a non-conforming entity always has an outside finite cell
  // at it: with its whole finite star filled it conforms), so the loop ends.
  while (!x.empty()) {
    ++r.passes;
    // First loop, while it changes the set (the flags follow each fill; pockets sealed off from
    // infinity are found by the one flood after the loop).
    for (int repeat = 0; repeat < 8; ++repeat) {
      const std::vector<Entity> before = x;
      std::size_t filled = 0;
      for (Entity e : x) filled += k.fill_hull(e);
      if (filled == 0) break;
      r.hull_cells += filled;
      k.recheck();
      note();
      if (x.empty() || x == before) break;
    }
    k.reflood();
    note();
    if (x.empty()) break;
    const std::size_t before = r.hull_cells + r.addable_cells + r.star_cells;
    for (Entity e : x)
      if (k.bad(e)) k.fill_addable(e, r);
    if (r.hull_cells + r.addable_cells + r.star_cells == before) break;  // cannot happen (above)
    k.reflood();
    note();
  }
  r.left = x.size();
  r.repaired = seen.size() - r.left;
  return r;
}

}  // namespace ishape
