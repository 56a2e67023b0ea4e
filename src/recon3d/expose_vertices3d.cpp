#include "ishape/recon3d/expose_vertices3d.h"

#include "ishape/recon3d/extract_surface.h"

#include <algorithm>

namespace ishape {

namespace {
// Gives `cells` the label `to` if that brings `v` onto the surface and leaves every vertex of
// them manifold; otherwise restores them.
bool try_expose(LabelState3d& s, VertexId v, const std::vector<CellId>& cells, std::uint8_t to,
                std::vector<std::array<VertexId, 2>>& scratch) {
  const FlatDt3& dt = *s.dt;
  for (CellId c : cells) s.outside[c] = to;
  bool ok = surface_fan_status(s, v, scratch) == FanStatus::one_fan;
  for (CellId c : cells)
    for (VertexId w : dt.cell_v[c])
      ok = ok && (w == dt.infinite_vertex() || surface_fan_status(s, w, scratch) == FanStatus::one_fan);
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
