#include "ishape/recon3d/reconstruct3d.h"

#include <utility>

#include "ishape/bc/greedy_bc0.h"
#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"
#include "ishape/recon3d/expose_vertices3d.h"
#include "ishape/recon3d/extract_surface.h"

namespace ishape {

namespace {
constexpr const char* kNames[] = {"bc0",        "conforming",  "holes",      "segmentation",
                                  "inflating",  "sculpturing", "connecting", "fairing"};
constexpr int kStages = 8;
}  // namespace

const char* stage_3d_name(Stage3d stage) { return kNames[int(stage)]; }

std::optional<Stage3d> stage_3d_from_name(const std::string& name) {
  for (int i = 0; i < kStages; ++i)
    if (name == kNames[i]) return Stage3d(i);
  return std::nullopt;
}

Reconstruction3d reconstruct_3d(const FlatDt3& dt, const Reconstruct3dOptions& o,
                                StageTimer& timer) {
  Reconstruction3d r;
  timer.start("bc0");
  if (o.given_bc0) {
    r.bc0 = *o.given_bc0;
  } else {
    const auto spanning = spanning_triangles(dt, all_triangles(dt));
    r.bc0 = o.bc0 == Bc0Kind::greedy ? greedy_bc0(dt, spanning) : local_bc0(dt, spanning);
  }
  std::vector<std::uint8_t> wall(dt.num_triangles(), 0);
  for (TriangleId t : r.bc0) wall[t] = 1;
  LabelState3d s{&dt, {}};
  auto finish = [&] {
    timer.start("extract");
    // The output must never have a non-manifold vertex: should a last stage have left one (none
    // does on any input measured), repair once more.
    r.non_manifold_vertices = non_manifold_vertices(s).size();
    const bool repair = r.non_manifold_vertices > 0 && o.stop_after >= Stage3d::sculpturing;
    if (repair) {
      r.final_repair = repair_stars_3d(s);
      r.non_manifold_vertices = non_manifold_vertices(s).size();
    }
    r.faces = extract_surface(s);
    r.off_surface = vertices_off_surface(s);
    for (VertexId v : r.off_surface) {
      bool inside = true;
      for (CellId c : dt.cells_around(v)) inside = inside && !s.outside[c];
      r.dominantly_interior += inside;
    }
    // Fairing, when it was the last stage, measured these very labels already.
    const bool faired_last = o.stop_after == Stage3d::fairing && o.fairing != Fairing::off && !repair;
    r.mean_curvature = faired_last ? r.fairing.mean_curvature_after : surface_mean_curvature(s);
    timer.stop();
    return r;
  };
  auto stop_here = [&](Stage3d stage) { return o.stop_after == stage; };
  if (stop_here(Stage3d::bc0)) {
    s.outside = flood_outside(dt, wall);
    return finish();
  }
  // The column of the thesis' Table 6.2 is always there; the stage runs when asked for.
  timer.start("conforming");
  if (o.conforming == Conforming::on ||
      (o.conforming == Conforming::with_thesis_cover && o.holes == HoleCover::thesis)) {
    r.conforming = conform_3d(dt, wall);
    r.conformed = true;
  }
  if (stop_here(Stage3d::conforming)) {
    s.outside = flood_outside(dt, wall);
    return finish();
  }
  timer.start("holes");
  if (o.holes == HoleCover::min_cut) r.cover = cover_holes_min_cut(dt, wall, 6, &s.outside);
  if (o.holes == HoleCover::thesis) r.thesis_cover = cover_holes_thesis(dt, wall);
  timer.start("segmentation");
  if (o.holes != HoleCover::min_cut) s.outside = flood_outside(dt, wall);  // the cut's last flood
  if (stop_here(Stage3d::holes) || stop_here(Stage3d::segmentation)) return finish();
  // The stages after the flood, in one of two orders: star repair first, then the thesis'
  // inflating for whatever it left (the default), or inflating first (decisions-3d-surface.md).
  // Returns false when the pipeline stops before the end.
  auto later_stages = [&](Reconstruction3d& out, LabelState3d& st, bool inflate_first) {
    timer.start("inflating");
    if (inflate_first) {
      out.inflation = inflate_3d(st);
      out.repair = repair_stars_3d(st);
    } else {
      out.repair = repair_stars_3d(st);
      out.inflation = inflate_3d(st, &out.repair.given_up);
    }
    out.inflating_first = inflate_first;
    if (stop_here(Stage3d::inflating)) return false;
    timer.start("sculpturing");
    out.sculpture = sculpt_3d(st, wall);
    out.repair_after_sculpturing = repair_stars_3d(st);  // membranes without a legal choice
    if (stop_here(Stage3d::sculpturing)) return false;
    timer.start("connecting");
    if (o.connect) {
      out.inside_pieces = connect_pieces_3d(st, 0);
      out.cavities = connect_pieces_3d(st, 1);
    }
    // Points on no surface triangle, and tents: whether or not the pieces were joined.
    auto& pieces = out.inside_pieces;
    auto& cavities = out.cavities;
    const bool left = o.connect && (cavities.pieces_after > 0 || pieces.pieces_after > 1);
    std::vector<std::uint8_t> unexposed;  // the labels before exposing, when joining left some
    if (left) unexposed = st.outside;
    out.exposed = expose_buried_vertices(st);
    // What joining left is a closed shell inside the solid (a cavity) or a small closed piece,
    // each a component of its own. Removing it (filling the cavity, dropping the piece) buries
    // its points, and exposing may bring them onto the main surface; kept when that leaves no
    // more points off the surface. Returns the cells moved when kept, else 0.
    auto without = [&](std::size_t (*remove)(LabelState3d&)) -> std::size_t {
      LabelState3d alt{st.dt, unexposed};
      const std::size_t moved = remove(alt);
      if (moved == 0) return 0;
      std::vector<std::uint8_t> removed = alt.outside;
      const std::size_t exposed = expose_buried_vertices(alt);
      if (vertices_off_surface(alt).size() > vertices_off_surface(st).size()) return 0;
      unexposed = std::move(removed);
      st = std::move(alt);
      out.exposed = exposed;
      return moved;
    };
    if (left && cavities.pieces_after > 0 && (cavities.filled_cells = without(fill_cavities)) > 0)
      cavities.filled = std::exchange(cavities.pieces_after, 0);
    if (left && pieces.pieces_after > 1 && (pieces.dropped_cells = without(keep_largest_inside_piece)) > 0)
      pieces.dropped = std::exchange(pieces.pieces_after, 0) - 1;
    out.reseated = reseat_tent_vertices(st);
    if (stop_here(Stage3d::connecting) || o.fairing == Fairing::off) return true;
    timer.start("fairing");
    out.fairing = fair_3d(st, o.fairing == Fairing::strong ? 0.5 : 0.0);
    return true;
  };
  const std::vector<std::uint8_t> segmented = s.outside;
  const Reconstruction3d before_later = r;
  if (!later_stages(r, s, false)) return finish();
  // Points left off the surface: try the other order, and keep the one that leaves fewer (the
  // default on ties). On thin parts (a sparse knot's tube) the repair carves what inflating
  // fills; on most inputs the default leaves none and this never runs.
  timer.start("extract");
  const std::size_t left = vertices_off_surface(s).size();
  if (left > 0) {
    timer.note(std::to_string(left) + " point(s) off the surface; the later stages again, inflating first");
    Reconstruction3d other = before_later;
    LabelState3d t{&dt, segmented};
    later_stages(other, t, true);
    timer.start("extract");
    if (vertices_off_surface(t).size() < left) r = std::move(other), s = std::move(t);
  }
  return finish();
}

}  // namespace ishape
