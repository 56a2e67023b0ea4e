// The minimum-cut hull-hole cover (ALGORITHMS.md §3.9). The cover is read from the set reachable
// from the source in the residual graph, which is the same for every maximum flow (so the cover
// is a function of the input alone, whatever paths the solver finds first).
#include <algorithm>
#include <cmath>

#include "ishape/core/max_flow.h"
#include "ishape/core/morton.h"
#include "ishape/recon3d/edge_walk.h"
#include "ishape/recon3d/hole_cover3d.h"
#include "ishape/recon3d/label_state3d.h"

namespace ishape {

namespace {
using Capacity = MaxFlow::Capacity;
constexpr Capacity kInfinite = Capacity(1) << 60;
constexpr double kScale = double(1u << 31);  // λ² of the largest triangle

CellId cell_other(const FlatDt3& dt, TriangleId t, CellId c) {
  return dt.tri_c[t][0] == c ? dt.tri_c[t][1] : dt.tri_c[t][0];
}
}  // namespace

namespace {
// Source and sink terms of one round: (cell joined to the source, cell joined to the sink or
// kNone, capacity).
struct Term {
  CellId deep, shallow;
  Capacity capacity;
};

// The outside cells within `radius` crossings of the term cells (across non-wall triangles
// between outside cells), breadth first; `hops` gets each one's distance (kNone beyond), `ball`
// the finite ones, ascending.
void ball_around(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                 std::span<const std::uint8_t> outside, const std::vector<Term>& terms,
                 std::uint32_t radius, std::vector<std::uint32_t>& hops, std::vector<CellId>& ball) {
  hops.assign(dt.num_cells(), kNone);
  ball.clear();
  std::vector<CellId> layer, next;
  for (const Term& t : terms)
    for (CellId c : {t.deep, t.shallow})
      if (c != kNone && hops[c] == kNone) hops[c] = 0, layer.push_back(c);
  for (std::uint32_t d = 0; !layer.empty(); ++d) {
    for (CellId c : layer)
      if (!dt.is_infinite(c)) ball.push_back(c);
    if (d == radius) break;
    next.clear();
    for (CellId c : layer)
      for (int i = 0; i < 4; ++i) {
        const TriangleId t = dt.cell_t[c][i];
        const CellId n = dt.cell_n[c][i];
        if ((t != kNone && wall[t]) || !outside[n] || hops[n] != kNone) continue;
        hops[n] = d + 1;
        next.push_back(n);
      }
    layer.swap(next);
  }
  std::sort(ball.begin(), ball.end());
}
}  // namespace

HoleCover3d cover_holes_min_cut(const FlatDt3& dt, std::vector<std::uint8_t>& wall,
                                int max_rounds, std::vector<std::uint8_t>* final_outside) {
  HoleCover3d result;
  const TriangleId nt = dt.num_triangles();
  const CellId nc = dt.num_cells();
  double largest = 0;
  for (double l2 : dt.tri_len2) largest = std::max(largest, l2);
  auto weight = [&](TriangleId t) {
    return std::max<Capacity>(1, Capacity(std::llround(dt.tri_len2[t] / largest * kScale)));
  };
  std::vector<std::uint32_t> depth, node(nc), hops;
  // The graph's nodes are numbered in the Morton order of the cells' centroids, not by cell id
  // (the lexicographic sweep in x), so that a node's neighbours are mostly near it in memory:
  // the max-flow is bound by memory latency, and on 10^6 elephant samples round 0's solve took
  // 4.7-4.8 s instead of 7.3 s. The cover does not depend on the order: it is read from the
  // least minimum cut, which is one set whatever the numbering.
  std::vector<CellId> layout;  // the finite cells in that order, once a round has terms
  auto lay_out = [&] {
    if (!layout.empty()) return;
    const MortonFrame frame = morton_frame(dt.points);
    std::vector<std::pair<std::uint64_t, CellId>> keyed;
    keyed.reserve(nc);
    for (CellId c = 0; c < nc; ++c) {
      if (dt.is_infinite(c)) continue;
      const auto& v = dt.cell_v[c];
      const Point3 &a = dt.points[v[0]], &b = dt.points[v[1]], &d = dt.points[v[2]], &e = dt.points[v[3]];
      const Point3 centroid{(a.x + b.x + d.x + e.x) / 4, (a.y + b.y + d.y + e.y) / 4, (a.z + b.z + d.z + e.z) / 4};
      keyed.push_back({morton_code(centroid, frame), c});
    }
    std::sort(keyed.begin(), keyed.end());
    layout.reserve(keyed.size());
    for (const auto& [code, c] : keyed) layout.push_back(c);
  };
  std::vector<std::uint8_t> outside;
  bool outside_current = false;  // whether `outside` is the flood under the walls as they are now
  std::vector<CellId> infinite_cells, ball;
  for (CellId c = 0; c < nc; ++c)
    if (dt.is_infinite(c)) infinite_cells.push_back(c);
  // node[] is reset before each graph: everywhere after a graph of every outside cell, else only
  // where the last ball set it.
  bool node_everywhere = true;
  auto reset_nodes = [&] {
    if (node_everywhere) std::fill(node.begin(), node.end(), kNone);
    else
      for (CellId c : ball) node[c] = kNone;
    for (CellId c : infinite_cells) node[c] = kNone;
    node_everywhere = false;
  };
  for (int round = 0; round < max_rounds; ++round) {
    HoleCoverRound info;
    info.oriented = round > 0;  // orientation on the bare BC0 is a coin flip (§3.9)
    outside = flood_outside(dt, wall, &depth);
    outside_current = true;
    const std::vector<CellId> inside =
        info.oriented ? orient_deflated_walls(dt, wall, outside) : std::vector<CellId>();
    // Terms: every deflated wall with a deep side; caps for oriented ones.
    std::vector<Term> terms;
    std::vector<std::uint8_t> capped(info.oriented ? nt : 0, 0);
    for (TriangleId t = 0; t < nt; ++t) {
      const auto& c = dt.tri_c[t];
      if (!wall[t] || !outside[c[0]] || !outside[c[1]]) continue;
      ++info.deflated;
      CellId deep = kNone;
      if (info.oriented && inside[t] != kNone) {
        deep = inside[t];
        ++info.sides_by_orientation;
      } else if (depth[c[0]] != depth[c[1]]) {
        deep = depth[c[0]] > depth[c[1]] ? c[0] : c[1];
      }
      if (deep == kNone) continue;
      ++info.seeded;
      terms.push_back({deep, cell_other(dt, t, deep), weight(t)});
      if (!info.oriented || inside[t] == kNone) continue;
      // Caps: a surface wall that a walk from the inside side meets from its outside cell closes
      // the pocket between them; cutting it off removes that wall from the surface.
      const auto& v = dt.tri_v[t];
      const std::array<std::array<VertexId, 2>, 3> edges{{{v[0], v[1]}, {v[0], v[2]}, {v[1], v[2]}}};
      for (const auto& e : edges) {
        const EdgeWalkEnd w = walk_to_wall(dt, wall, t, e[0], e[1], deep, false);
        const auto& wc = dt.tri_c[w.wall];
        if (outside[wc[0]] != outside[wc[1]] && outside[w.cell] && !capped[w.wall]) {
          capped[w.wall] = 1;
          terms.push_back({w.cell, kNone, weight(w.wall)});
          ++info.caps;
        }
      }
    }
    if (terms.empty()) {
      result.rounds.push_back(info);
      break;
    }
    lay_out();
    // Solve on a ball of outside cells around the terms whose rim is tied to the sink (far away
    // is as good as infinity), doubling the radius until the cut keeps clear of the rim; with few
    // terms this is a small graph. Large term sets use every outside cell at once.
    std::size_t outside_cells = 0;
    for (CellId c = 0; c < nc; ++c) outside_cells += outside[c];
    std::uint32_t radius = terms.size() * 64 < outside_cells ? 16 : kNone;
    std::vector<std::uint8_t> reached;
    std::vector<TriangleId> passes;
    std::uint32_t nodes = 0;
    for (;;) {
      // Nodes: every outside finite cell in layout order, or the ball's (ascending: the cut does
      // not depend on the numbering, and a ball is small), then one for the infinite cells.
      reset_nodes();
      nodes = 0;
      passes.clear();
      if (radius == kNone) {
        node_everywhere = true;
        for (CellId c : layout)
          if (outside[c]) node[c] = nodes++;
        for (CellId c : infinite_cells) node[c] = nodes;
        for (TriangleId t = 0; t < nt; ++t) {
          const auto& c = dt.tri_c[t];
          if (!wall[t] && node[c[0]] != kNone && node[c[1]] != kNone) passes.push_back(t);
        }
      } else {
        ball_around(dt, wall, outside, terms, radius, hops, ball);
        for (CellId c : ball) node[c] = nodes++;
        for (CellId c : infinite_cells) node[c] = nodes;
        // The passes from the ball cells' facets: each once, from the triangle's first cell, or
        // from the ball cell when the other side is the infinite node.
        for (CellId c : ball)
          for (int i = 0; i < 4; ++i) {
            const TriangleId t = dt.cell_t[c][i];
            const CellId d = dt.cell_n[c][i];
            if (!wall[t] && node[d] != kNone && (dt.tri_c[t][0] == c || node[d] == nodes)) passes.push_back(t);
          }
      }
      const std::uint32_t infinite = nodes;
      MaxFlow graph(nodes + 1);
      graph.set_edges([&](auto add) {
        for (TriangleId t : passes) {
          const auto& c = dt.tri_c[t];
          // Both directions in 32 bits: the largest triangle's 2^31 loses one unit.
          const Capacity w = std::min(weight(t), MaxFlow::kMaxEdgeCapacity / 2);
          add(node[c[0]], node[c[1]], w, w);
        }
      });
      for (const Term& t : terms) {
        graph.add_terminal(node[t.deep], t.capacity, 0);
        if (t.shallow != kNone) graph.add_terminal(node[t.shallow], 0, t.capacity);
      }
      graph.add_terminal(infinite, 0, kInfinite);
      if (radius != kNone)
        for (CellId c : ball)
          if (hops[c] == radius) graph.add_terminal(node[c], 0, kInfinite);
      const double flow = double(graph.solve());
      reached = graph.source_side();
      info.flow = flow / kScale;
      if (radius == kNone) break;
      bool near_rim = false;
      for (CellId c : ball)
        near_rim = near_rim || (reached[node[c]] && hops[c] + 1 >= radius);
      if (!near_rim) break;
      radius = radius >= (1u << 20) ? kNone : radius * 2;
    }
    for (std::uint32_t k = 0; k < nodes; ++k) info.cells_cut_off += reached[k];
    std::size_t added = 0;
    for (TriangleId t : passes) {
      const auto& c = dt.tri_c[t];
      if (reached[node[c[0]]] != reached[node[c[1]]]) {
        wall[t] = 1;
        result.added.push_back(t);
        ++added;
      }
    }
    info.cover = added;
    result.rounds.push_back(info);
    if (added == 0) break;
    outside_current = false;
  }
  if (final_outside) {
    if (!outside_current) outside = flood_outside(dt, wall);
    *final_outside = std::move(outside);
  }
  std::sort(result.added.begin(), result.added.end());
  // Holes covered: groups of cover triangles sharing edges.
  std::vector<std::pair<EdgeId, std::uint32_t>> by_edge;
  for (std::uint32_t k = 0; k < result.added.size(); ++k)
    for (EdgeId e : dt.tri_e[result.added[k]]) by_edge.push_back({e, k});
  std::sort(by_edge.begin(), by_edge.end());
  std::vector<std::uint32_t> group(result.added.size());
  for (std::uint32_t k = 0; k < group.size(); ++k) group[k] = k;
  auto find = [&](std::uint32_t x) {
    while (group[x] != x) x = group[x] = group[group[x]];
    return x;
  };
  for (std::size_t i = 1; i < by_edge.size(); ++i)
    if (by_edge[i].first == by_edge[i - 1].first) group[find(by_edge[i].second)] = find(by_edge[i - 1].second);
  for (std::uint32_t k = 0; k < group.size(); ++k) result.holes += find(k) == k;
  return result;
}

}  // namespace ishape
