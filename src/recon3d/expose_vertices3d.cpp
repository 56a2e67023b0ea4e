#include "ishape/recon3d/expose_vertices3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "ishape/recon3d/extract_surface.h"
#include "ishape/recon3d/geometry3d.h"

namespace ishape {

namespace {
// V - E + F of the surface elements of the given cells (their vertices, edges and facets): only
// these change when the cells change label, so the difference before and after is the change of
// the surface's Euler characteristic.
long euler_part(const LabelState3d& s, const std::vector<CellId>& cells,
                std::vector<std::array<VertexId, 2>>& scratch) {
  const FlatDt3& dt = *s.dt;
  std::vector<VertexId> vs;
  std::vector<EdgeId> es;
  std::vector<TriangleId> ts;
  for (CellId c : cells)
    for (int i = 0; i < 4; ++i) {
      if (dt.cell_v[c][i] != dt.infinite_vertex()) vs.push_back(dt.cell_v[c][i]);
      const TriangleId t = dt.cell_t[c][i];
      if (t == kNone) continue;
      ts.push_back(t);
      for (EdgeId e : dt.tri_e[t]) es.push_back(e);
    }
  auto distinct = [](auto& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  distinct(vs), distinct(es), distinct(ts);
  long chi = 0;
  for (VertexId v : vs) chi += surface_fan_status(s, v, scratch) != FanStatus::none;
  for (EdgeId e : es) {
    bool on = false;
    for (TriangleId t : dt.triangles_around(e)) on = on || s.on_surface(t);
    chi -= on;
  }
  for (TriangleId t : ts) chi += s.on_surface(t);
  return chi;
}

// After `cells` changed label: whether `v` and every vertex of them is one fan, and the Euler
// characteristic of their part is still `euler_before` (the topology is kept).
bool legal_change(const LabelState3d& s, VertexId v, const std::vector<CellId>& cells,
                  long euler_before, std::vector<std::array<VertexId, 2>>& scratch) {
  const FlatDt3& dt = *s.dt;
  bool ok = surface_fan_status(s, v, scratch) == FanStatus::one_fan;
  for (CellId c : cells)
    for (VertexId w : dt.cell_v[c])
      ok = ok && (w == dt.infinite_vertex() || surface_fan_status(s, w, scratch) == FanStatus::one_fan);
  return ok && euler_part(s, cells, scratch) == euler_before;
}

// Gives `cells` the label `to` if that brings `v` onto the surface, leaves every vertex of them
// manifold and keeps the surface's topology (Euler characteristic); otherwise restores them.
bool try_expose(LabelState3d& s, VertexId v, const std::vector<CellId>& cells, std::uint8_t to,
                std::vector<std::array<VertexId, 2>>& scratch) {
  const long before = euler_part(s, cells, scratch);
  for (CellId c : cells) s.outside[c] = to;
  const bool ok = legal_change(s, v, cells, before, scratch);
  if (!ok)
    for (CellId c : cells) s.outside[c] = !to;
  return ok;
}

bool touches(const LabelState3d& s, CellId c, std::uint8_t label) {
  for (CellId d : s.dt->cell_n[c])
    if (s.outside[d] == label) return true;
  return false;
}

// The moves that can bring v, with all cells around it labelled `here`, onto the surface: one
// cell of its star next to the other label, in id order; then two: one of its star and its
// neighbour next to the other label. Infinite cells and `skip` never move. Calls f(cells) until
// it returns true; returns whether one did.
template <class F>
bool for_each_exposing_move(const LabelState3d& s, VertexId v, std::uint8_t here, CellId skip, F&& f) {
  const FlatDt3& dt = *s.dt;
  const std::uint8_t to = !here;
  const auto around = dt.cells_around(v);
  auto movable = [&](CellId c) { return c != skip && !dt.is_infinite(c); };
  for (CellId c : around)
    if (movable(c) && touches(s, c, to) && f(std::vector<CellId>{c})) return true;
  for (CellId c : around) {
    if (!movable(c) || touches(s, c, to)) continue;
    for (CellId d : dt.cell_n[c])
      if (s.outside[d] == here && movable(d) && touches(s, d, to) && f(std::vector<CellId>{d, c}))
        return true;
  }
  return false;
}

// Surface area among the facets of `cells` (only these change when the cells change label).
double area_part(const LabelState3d& s, const std::vector<CellId>& cells) {
  const FlatDt3& dt = *s.dt;
  std::vector<TriangleId> ts;
  for (CellId c : cells)
    for (TriangleId t : dt.cell_t[c])
      if (t != kNone) ts.push_back(t);
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
  double area = 0;
  for (TriangleId t : ts)
    if (s.on_surface(t)) {
      const auto& v = dt.tri_v[t];
      const Point3 &a = dt.points[v[0]], &b = dt.points[v[1]], &c = dt.points[v[2]];
      using geom::operator-;
      area += 0.5 * geom::norm(geom::cross(b - a, c - a));
    }
  return area;
}

// λ² of the longest surface triangle among the facets of `cells`.
double longest_surface_facet(const LabelState3d& s, const std::vector<CellId>& cells) {
  const FlatDt3& dt = *s.dt;
  double longest = 0;
  for (CellId c : cells)
    for (TriangleId t : dt.cell_t[c])
      if (t != kNone && s.on_surface(t)) longest = std::max(longest, dt.tri_len2[t]);
  return longest;
}

// Surface triangles at v.
std::uint32_t surface_triangles_at(const LabelState3d& s, VertexId v) {
  std::uint32_t on = 0;
  for_each_triangle_at(*s.dt, v, [&](TriangleId t) { on += s.on_surface(t); });
  return on;
}

// For v on exactly three surface triangles: the cell whose three facets at v they are, or kNone.
CellId tent_cell(const LabelState3d& s, VertexId v) {
  const FlatDt3& dt = *s.dt;
  for (CellId c : dt.cells_around(v)) {
    if (dt.is_infinite(c)) continue;
    bool all = true;
    for (int i = 0; i < 4; ++i)
      if (dt.cell_v[c][i] != v) all = all && s.on_surface(dt.cell_t[c][i]);
    if (all) return c;
  }
  return kNone;
}

// Whether a finite cell is flat to rounding. Points sampled on one plane (a CAD model's flat side,
// or one triangle of a mesh) lie on it only up to the rounding of their coordinates, and the
// cells among them are as high as that: they bound no volume, and giving them the other label
// moves the surface by no more than the rounding. |det| / L² is the height over the largest facet
// up to a constant; below 1e-12 of the coordinates' magnitude it is a few thousand rounding units
// (fandisk's flat sides: about 1e-17 against 5e-13; its other cells near there 1e-8 and up).
// Only which move is tried first depends on it; whether a move is made stays combinatorial.
bool flat_cell(const FlatDt3& dt, CellId c) {
  using geom::operator-;
  const auto& v = dt.cell_v[c];
  const Point3 &a = dt.points[v[0]], &b = dt.points[v[1]], &p = dt.points[v[2]], &d = dt.points[v[3]];
  const double det = std::abs(geom::dot(geom::cross(b - a, p - a), d - a));
  double longest2 = 0, magnitude = 0;
  for (int i = 0; i < 4; ++i) {
    const Point3& q = dt.points[v[i]];
    magnitude = std::max({magnitude, std::abs(q.x), std::abs(q.y), std::abs(q.z)});
    for (int j = i + 1; j < 4; ++j) longest2 = std::max(longest2, geom::dot(q - dt.points[v[j]], q - dt.points[v[j]]));
  }
  return det < 1e-12 * magnitude * longest2;
}

// The flat layers of a labelling: flat cells of one label joined through their facets. Only
// layers of at most kFlatLayerCells are found: on dense samples of meshes a layer at a point off
// the surface has 1-15 cells, and the few larger ones (hundreds, on the knot) were never a legal
// move.
constexpr std::size_t kFlatLayerCells = 64;
struct FlatLayers {
  const LabelState3d& s;
  std::vector<std::uint8_t> known;  // per cell: 0 not yet asked, 1 flat, 2 not flat
  std::vector<std::uint32_t> stamp;  // per cell: the search that met it last
  std::uint32_t searches = 0;

  explicit FlatLayers(const LabelState3d& state) : s(state), known(state.dt->num_cells(), 0), stamp(known.size(), 0) {}
  // Asked of a few cells around the points off the surface only, so decided when first asked.
  bool flat(CellId c) {
    if (known[c] == 0) known[c] = !s.dt->is_infinite(c) && flat_cell(*s.dt, c) ? 1 : 2;
    return known[c] == 1;
  }
  // The layer of `seed`, ascending, if it has at most kFlatLayerCells cells; otherwise none. Every
  // cell met is stamped with the number of this search.
  std::vector<CellId> of(CellId seed) {
    const std::uint32_t search = next();
    const std::uint8_t label = s.outside[seed];
    auto in_layer = [&](CellId c) { return s.outside[c] == label && flat(c); };
    if (!in_layer(seed)) return {};
    std::vector<CellId> layer{seed};
    stamp[seed] = search;
    for (std::size_t k = 0; k < layer.size() && layer.size() <= kFlatLayerCells; ++k)
      for (CellId d : s.dt->cell_n[layer[k]])
        if (stamp[d] != search && in_layer(d)) stamp[d] = search, layer.push_back(d);
    if (layer.size() > kFlatLayerCells) return {};
    std::sort(layer.begin(), layer.end());
    return layer;
  }
  // The layers at v (of the cells around v, all labelled `here`), as one move, if they touch the
  // other label and have at most kFlatLayerCells cells together.
  std::vector<CellId> at(VertexId v, std::uint8_t here) {
    std::vector<CellId> move;
    const std::uint32_t first = searches + 1;
    for (CellId c : s.dt->cells_around(v)) {
      if (!flat(c) || met_since(c, first)) continue;  // in a layer met already
      const std::vector<CellId> layer = of(c);
      if (layer.empty()) return {};  // too large
      move.insert(move.end(), layer.begin(), layer.end());
      if (move.size() > kFlatLayerCells) return {};
    }
    std::sort(move.begin(), move.end());
    if (std::none_of(move.begin(), move.end(), [&](CellId c) { return touches(s, c, !here); })) return {};
    return move;
  }
  // Whether a search numbered `first` or later met c. (After the numbers wrap around, never:
  // searches are repeated, not skipped.)
  bool met_since(CellId c, std::uint32_t first) const { return stamp[c] >= first && stamp[c] <= searches; }
  std::uint32_t next() {
    if (searches == std::numeric_limits<std::uint32_t>::max()) std::fill(stamp.begin(), stamp.end(), 0), searches = 0;
    return ++searches;
  }
};
}  // namespace

std::size_t expose_buried_vertices(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  const VertexId inf = dt.infinite_vertex();
  std::vector<std::array<VertexId, 2>> scratch;
  std::size_t moved = 0;
  std::vector<VertexId> off = vertices_off_surface(s);  // only these can change here
  // A vertex's attempt reads only the labels of cells at the vertices of its star's cells and of
  // their neighbours. So an attempt that failed fails again until a cell at such a vertex changes
  // label; `stale` marks the vertices a change may affect, and a later pass skips the others
  // (the same result as trying them all again: a failed attempt changes nothing). Dense samples
  // left with many buried points by inflating first need dozens of passes.
  std::vector<std::uint8_t> stale(dt.num_vertices(), 1);
  auto mark = [&](VertexId v) {
    if (v != inf) stale[v] = 1;
  };
  std::optional<FlatLayers> layers;  // only when some point is off the surface
  if (!off.empty()) layers.emplace(s);
  std::vector<CellId> seeds;
  auto changed = [&](const std::vector<CellId>& cells) {
    seeds.clear();
    for (CellId c : cells)
      for (VertexId w : dt.cell_v[c]) {
        if (w == inf) continue;
        for (CellId d : dt.cells_around(w)) {
          for (VertexId u : dt.cell_v[d]) mark(u);
          for (int i = 0; i < 4; ++i) {  // the vertex of each neighbour across from d
            const CellId e = dt.cell_n[d][i];
            for (VertexId u : dt.cell_v[e]) mark(u);
          }
          if (layers->flat(d)) seeds.push_back(d);
        }
      }
    // A flat layer reaches beyond a point's star, and its move reads the cells at its own
    // vertices: a layer with a cell at a vertex of the changed cells may have changed, and so
    // may the points under it.
    const std::uint32_t first = layers->searches + 1;
    for (CellId d : seeds)
      if (!layers->met_since(d, first))
        for (CellId e : layers->of(d))
          for (VertexId u : dt.cell_v[e]) mark(u);
  };
  for (bool again = true; again;) {
    again = false;
    for (VertexId v : off) {
      if (!stale[v]) continue;
      stale[v] = 0;
      if (surface_fan_status(s, v, scratch) != FanStatus::none) continue;
      // All cells around v have one label: buried (inside) or floating (outside). The cells to
      // move take the other label.
      const std::uint8_t here = s.outside[dt.cells_around(v)[0]];
      // First the flat cells at v, which change the surface by no more than the rounding: on a
      // flat side sampled exactly, a point just below the plane lies under them, and the other
      // moves reach across the solid (a needle 0.08-0.23 long on dense fandisk samples).
      if (const std::vector<CellId> layer = layers->at(v, here);
          !layer.empty() && try_expose(s, v, layer, !here, scratch)) {
        moved += layer.size();
        changed(layer);
        again = true;
        continue;
      }
      // Else, for a floating point, the first legal move; for a buried one, the legal move whose
      // surface triangles among its cells' facets are the shortest (the first on ties): under a
      // web of long cells the first legal carve in cell order reached across the solid
      // (decisions-3d-surface.md, "Which move exposes a buried point"). The length first
      // (cheap); the legality only of a move that would be the best so far.
      const bool first_legal = here != 0;
      double best = std::numeric_limits<double>::infinity();
      std::vector<CellId> best_cells;
      for_each_exposing_move(s, v, here, kNone, [&](const std::vector<CellId>& cells) {
        for (CellId c : cells) s.outside[c] = !here;
        const double longest = first_legal ? 0 : longest_surface_facet(s, cells);
        for (CellId c : cells) s.outside[c] = here;
        if (longest < best && try_expose(s, v, cells, !here, scratch)) {
          best = longest, best_cells = cells;
          for (CellId c : cells) s.outside[c] = here;  // tried; made below if it stays the best
        }
        return first_legal && !best_cells.empty();  // else look at every move
      });
      if (best_cells.empty()) continue;
      for (CellId c : best_cells) s.outside[c] = !here;
      moved += best_cells.size();
      changed(best_cells);
      again = true;
    }
  }
  return moved;
}

std::size_t reseat_tent_vertices(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  const VertexId n = dt.num_vertices();
  std::vector<std::array<VertexId, 2>> scratch;
  std::size_t reseated = 0;
  // Only a vertex on exactly three surface triangles can be a tent: counts up front, then kept
  // for the vertices of the cells each re-seat changes.
  std::vector<std::uint32_t> on(n, 0);
  for (TriangleId t : surface_triangles(s))
    for (VertexId v : dt.tri_v[t]) ++on[v];
  // A re-seat can make a tent of a vertex whose turn has passed (10^6 elephant samples: a spike
  // 20 spacings long was left so): such vertices get another turn after the pass, in id order,
  // until none is left. Each re-seat lowers the surface area, so this ends.
  std::vector<std::uint8_t> again(n, 0), moved(n, 0);  // moved: re-seated at least once
  VertexId turn = 0;  // vertices below it have had their turn in the current sweep
  auto reseat = [&](VertexId v) {
    if (on[v] != 3) return;
    const CellId tent = tent_cell(s, v);
    if (tent == kNone) return;
    // With the tent's cell on the other side, every cell around v has one label: expose v by
    // another move, and keep the one that lowers the surface area most (first in move order on
    // ties), if any does. The Euler characteristic and manifold vertices are kept as in exposing.
    const std::uint8_t here = !s.outside[tent];
    double best = 0;
    std::vector<CellId> best_cells;
    std::vector<CellId> cells;
    auto apply = [&](const std::vector<CellId>& move, bool on) {
      s.outside[tent] = on ? here : !here;
      for (CellId c : move) s.outside[c] = on ? !here : here;
    };
    for_each_exposing_move(s, v, here, tent, [&](const std::vector<CellId>& move) {
      cells = move;
      cells.push_back(tent);
      // The area first (cheap); the legality only of a move that would be the best so far.
      const double area_before = area_part(s, cells);
      apply(move, true);
      const double gain = area_before - area_part(s, cells);
      apply(move, false);
      if (gain <= best) return false;
      const long euler_before = euler_part(s, cells, scratch);
      apply(move, true);
      const bool ok = legal_change(s, v, cells, euler_before, scratch);
      apply(move, false);
      if (ok) best = gain, best_cells = move;
      return false;  // look at every move
    });
    if (best_cells.empty()) return;
    s.outside[tent] = here;
    for (CellId c : best_cells) s.outside[c] = !here;
    reseated += !moved[v];
    moved[v] = 1;
    best_cells.push_back(tent);
    for (CellId c : best_cells)
      for (VertexId w : dt.cell_v[c]) {
        if (w == dt.infinite_vertex()) continue;
        on[w] = surface_triangles_at(s, w);
        if (w < turn && on[w] == 3) again[w] = 1;
      }
  };
  for (turn = 0; turn < n; ++turn) reseat(turn);
  for (;;) {  // every vertex has had its turn: a new tent waits for the next round
    std::vector<VertexId> late;
    for (VertexId v = 0; v < n; ++v)
      if (again[v]) late.push_back(v), again[v] = 0;
    if (late.empty()) break;
    for (VertexId v : late) reseat(v);
  }
  return reseated;
}

}  // namespace ishape
