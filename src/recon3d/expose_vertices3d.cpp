#include "ishape/recon3d/expose_vertices3d.h"

#include "ishape/recon3d/extract_surface.h"

#include <algorithm>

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

// Gives `cells` the label `to` if that brings `v` onto the surface, leaves every vertex of them
// manifold and keeps the surface's topology (Euler characteristic); otherwise restores them.
bool try_expose(LabelState3d& s, VertexId v, const std::vector<CellId>& cells, std::uint8_t to,
                std::vector<std::array<VertexId, 2>>& scratch) {
  const FlatDt3& dt = *s.dt;
  const long before = euler_part(s, cells, scratch);
  for (CellId c : cells) s.outside[c] = to;
  bool ok = surface_fan_status(s, v, scratch) == FanStatus::one_fan;
  for (CellId c : cells)
    for (VertexId w : dt.cell_v[c])
      ok = ok && (w == dt.infinite_vertex() || surface_fan_status(s, w, scratch) == FanStatus::one_fan);
  ok = ok && euler_part(s, cells, scratch) == before;
  if (!ok)
    for (CellId c : cells) s.outside[c] = !to;
  return ok;
}

bool touches(const LabelState3d& s, CellId c, std::uint8_t label) {
  for (CellId d : s.dt->cell_n[c])
    if (s.outside[d] == label) return true;
  return false;
}
}  // namespace

std::size_t expose_buried_vertices(LabelState3d& s) {
  const FlatDt3& dt = *s.dt;
  std::vector<std::array<VertexId, 2>> scratch;
  std::size_t moved = 0;
  std::vector<VertexId> off = vertices_off_surface(s);  // only these can change here
  for (bool again = true; again;) {
    again = false;
    for (VertexId v : off) {
      if (surface_fan_status(s, v, scratch) != FanStatus::none) continue;
      // All cells around v have one label: buried (inside) or floating (outside). The cells to
      // move take the other label.
      const auto around = dt.cells_around(v);
      const std::uint8_t here = s.outside[around[0]], to = !here;
      bool done = false;
      // One cell of v's star next to the other label, in id order; then two: one of v's star
      // and its neighbour next to the other label. Infinite cells never move.
      for (CellId c : around)
        if (!done && !dt.is_infinite(c) && touches(s, c, to) && try_expose(s, v, {c}, to, scratch))
          done = true, moved += 1;
      for (CellId c : around) {
        if (done || dt.is_infinite(c) || touches(s, c, to)) continue;
        for (CellId d : dt.cell_n[c])
          if (!done && s.outside[d] == here && !dt.is_infinite(d) && touches(s, d, to) &&
              try_expose(s, v, {d, c}, to, scratch))
            done = true, moved += 2;
      }
      again = again || done;
    }
  }
  return moved;
}

}  // namespace ishape
