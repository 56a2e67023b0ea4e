#include <algorithm>
#include <queue>
#include <set>

#include "ishape/recon3d/connect_components3d.h"
#include "ishape/recon3d/hole_cover3d.h"
#include "ishape/recon3d/label_state3d.h"

namespace ishape {

namespace {
// The disk grown from the loop, smallest key first, from `allowed` triangles; empty if it does
// not close.
std::vector<TriangleId> grow_disk(const FlatDt3& dt, const std::vector<EdgeId>& loop,
                                  const std::vector<std::uint8_t>& allowed) {
  std::set<EdgeId> open(loop.begin(), loop.end());
  auto later = [&](TriangleId a, TriangleId b) { return dt.triangle_less(b, a); };
  std::priority_queue<TriangleId, std::vector<TriangleId>, decltype(later)> heap(later);
  std::set<TriangleId> taken;
  auto push_edge = [&](EdgeId e) {
    for (TriangleId t : dt.triangles_around(e))
      if (allowed[t] && !taken.count(t)) heap.push(t);
  };
  for (EdgeId e : loop) push_edge(e);
  std::vector<TriangleId> disk;
  const std::size_t cap = 3 * loop.size() + 6 + 4 * loop.size() * loop.size();
  while (!open.empty() && !heap.empty()) {
    const TriangleId t = heap.top();
    heap.pop();
    if (taken.count(t)) continue;
    const auto& te = dt.tri_e[t];
    if (!open.count(te[0]) && !open.count(te[1]) && !open.count(te[2])) continue;
    taken.insert(t);
    disk.push_back(t);
    for (EdgeId e : te) {
      if (open.erase(e) == 0) {
        open.insert(e);
        push_edge(e);
      }
    }
    if (disk.size() > cap) return {};
  }
  if (!open.empty()) return {};
  return disk;
}
}  // namespace

bool strip_crosses_loop(const FlatDt3& dt, std::span<const EdgeId> loop,
                        const std::function<bool(TriangleId)>& in_hull) {
  std::vector<TriangleId> sides;
  for (TriangleId t : dt.triangles_around(loop.front()))
    if (in_hull(t)) sides.push_back(t);
  if (sides.size() != 2) return true;
  const std::set<EdgeId> boundary(loop.begin(), loop.end());
  std::set<TriangleId> seen{sides[0]};
  std::vector<TriangleId> stack{sides[0]};
  while (!stack.empty()) {
    const TriangleId t = stack.back();
    stack.pop_back();
    for (EdgeId e : dt.tri_e[t]) {
      if (boundary.count(e)) continue;
      for (TriangleId u : dt.triangles_around(e))
        if (in_hull(u) && seen.insert(u).second) {
          if (u == sides[1]) return true;
          stack.push_back(u);
        }
    }
  }
  return false;
}

ThesisHoleCover cover_holes_thesis(const FlatDt3& dt, std::vector<std::uint8_t>& wall, int max_rounds) {
  ThesisHoleCover r;
  const TriangleId nt = dt.num_triangles();
  const EdgeId ne = dt.num_edges();
  const VertexId nv = dt.num_vertices();
  for (int round = 0; round < max_rounds; ++round) {
    ++r.rounds;
    const std::vector<std::uint8_t> outside = flood_outside(dt, wall);
    auto deflated = [&](TriangleId t) {
      return wall[t] && outside[dt.tri_c[t][0]] && outside[dt.tri_c[t][1]];
    };
    auto surface = [&](TriangleId t) { return outside[dt.tri_c[t][0]] != outside[dt.tri_c[t][1]]; };
    std::uint32_t ncc = 0;
    const std::vector<std::uint32_t> cc = label_regions(dt, outside, 0, ncc);
    auto cc_of = [&](TriangleId t) {
      const auto& c = dt.tri_c[t];
      return cc[outside[c[0]] ? c[1] : c[0]];
    };
    // Genus of each CC's hull from its surface triangles (V - E + F).
    std::vector<long long> faces(ncc, 0), edges(ncc, 0), verts(ncc, 0);
    {
      std::vector<std::pair<std::uint32_t, EdgeId>> ce;
      std::vector<std::pair<std::uint32_t, VertexId>> cv;
      for (TriangleId t = 0; t < nt; ++t) {
        if (!surface(t)) continue;
        const std::uint32_t k = cc_of(t);
        ++faces[k];
        for (EdgeId e : dt.tri_e[t]) ce.push_back({k, e});
        for (VertexId v : dt.tri_v[t]) cv.push_back({k, v});
      }
      std::sort(ce.begin(), ce.end());
      std::sort(cv.begin(), cv.end());
      for (std::size_t i = 0; i < ce.size(); ++i) edges[ce[i].first] += i == 0 || ce[i] != ce[i - 1];
      for (std::size_t i = 0; i < cv.size(); ++i) verts[cv[i].first] += i == 0 || cv[i] != cv[i - 1];
    }
    auto genus = [&](std::uint32_t k) { return (2 - (verts[k] - edges[k] + faces[k])) / 2; };
    // SE: edges of a deflated wall and of a surface triangle; then its 2-core.
    std::vector<std::uint8_t> on_defl(ne, 0), on_surf(ne, 0), se(ne, 0);
    for (TriangleId t = 0; t < nt; ++t) {
      if (deflated(t)) for (EdgeId e : dt.tri_e[t]) on_defl[e] = 1;
      if (surface(t)) for (EdgeId e : dt.tri_e[t]) on_surf[e] = 1;
    }
    std::vector<std::uint32_t> degree(nv, 0);
    for (EdgeId e = 0; e < ne; ++e)
      if (on_defl[e] && on_surf[e]) se[e] = 1, ++degree[dt.edge_v[e][0]], ++degree[dt.edge_v[e][1]];
    for (bool changed = true; changed;) {
      changed = false;
      for (EdgeId e = 0; e < ne; ++e)
        if (se[e] && (degree[dt.edge_v[e][0]] < 2 || degree[dt.edge_v[e][1]] < 2))
          se[e] = 0, --degree[dt.edge_v[e][0]], --degree[dt.edge_v[e][1]], changed = true;
    }
    // OCBs: vertex-connected components of the core edges.
    std::vector<std::uint32_t> parent(nv);
    for (VertexId v = 0; v < nv; ++v) parent[v] = v;
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (EdgeId e = 0; e < ne; ++e)
      if (se[e]) parent[find(dt.edge_v[e][0])] = find(dt.edge_v[e][1]);
    std::vector<std::vector<EdgeId>> ocbs;
    std::vector<std::uint32_t> ocb_of_root(nv, kNone), ocb_of_vertex(nv, kNone);
    for (EdgeId e = 0; e < ne; ++e) {
      if (!se[e]) continue;
      const std::uint32_t root = find(dt.edge_v[e][0]);
      if (ocb_of_root[root] == kNone) ocb_of_root[root] = std::uint32_t(ocbs.size()), ocbs.emplace_back();
      ocbs[ocb_of_root[root]].push_back(e);
      for (VertexId v : dt.edge_v[e]) ocb_of_vertex[v] = ocb_of_root[root];
    }
    r.boundaries += ocbs.size();
    std::vector<TriangleId> add;
    for (std::uint32_t b = 0; b < ocbs.size(); ++b) {
      std::set<std::uint32_t> ccs;
      for (EdgeId e : ocbs[b])
        for (TriangleId t : dt.triangles_around(e))
          if (surface(t)) ccs.insert(cc_of(t));
      if (ccs.size() == 1 && genus(*ccs.begin()) == 0) continue;
      // Algorithm 11 for one CC of genus > 0: does the OCB separate the CC's hull?
      if (ccs.size() == 1 &&
          !strip_crosses_loop(dt, ocbs[b], [&, k = *ccs.begin()](TriangleId t) { return surface(t) && cc_of(t) == k; })) {
        ++r.closed_by_strip_test;
        continue;
      }
      ++r.potential;
      // §5.6.2: a vertex on H(BC) next to the OCB and in no other OCB.
      bool hole = false;
      for (EdgeId e : ocbs[b])
        for (VertexId v2 : dt.edge_v[e])
          for_each_triangle_at(dt, v2, [&](TriangleId t) {
            if (hole || !(surface(t) || deflated(t))) return;
            for (VertexId v1 : dt.tri_v[t])
              if (ocb_of_vertex[v1] != b && ocb_of_vertex[v1] == kNone) hole = true;
          });
      if (!hole) continue;
      ++r.holes;
      // Lemma 11: H(V), V = vertices of the associated CCs' cells, pruned to edges with >= 2.
      std::vector<std::uint8_t> in_v(nv, 0), allowed(nt, 0);
      for (CellId c = 0; c < dt.num_cells(); ++c)
        if (cc[c] != kNone && ccs.count(cc[c]))
          for (VertexId v : dt.cell_v[c]) in_v[v] = 1;
      for (TriangleId t = 0; t < nt; ++t) {
        const auto& v = dt.tri_v[t];
        allowed[t] = in_v[v[0]] && in_v[v[1]] && in_v[v[2]];
      }
      std::vector<std::uint32_t> count(ne, 0);
      for (bool changed = true; changed;) {
        changed = false;
        std::fill(count.begin(), count.end(), 0);
        for (TriangleId t = 0; t < nt; ++t)
          if (allowed[t]) for (EdgeId e : dt.tri_e[t]) ++count[e];
        for (TriangleId t = 0; t < nt; ++t)
          if (allowed[t] && (count[dt.tri_e[t][0]] < 2 || count[dt.tri_e[t][1]] < 2 || count[dt.tri_e[t][2]] < 2))
            allowed[t] = 0, changed = true;
      }
      // The disk itself: triangles of H(V) that are not walls, with the outside on both sides.
      for (TriangleId t = 0; t < nt; ++t)
        allowed[t] = allowed[t] && !wall[t] && outside[dt.tri_c[t][0]] && outside[dt.tri_c[t][1]];
      const std::vector<TriangleId> disk = grow_disk(dt, ocbs[b], allowed);
      if (disk.empty()) {
        ++r.twisted;
        continue;
      }
      ++r.covered;
      add.insert(add.end(), disk.begin(), disk.end());
    }
    std::size_t fresh = 0;
    for (TriangleId t : add)
      if (!wall[t]) wall[t] = 1, r.added.push_back(t), ++fresh;
    if (fresh == 0) break;
  }
  std::sort(r.added.begin(), r.added.end());
  return r;
}

}  // namespace ishape
