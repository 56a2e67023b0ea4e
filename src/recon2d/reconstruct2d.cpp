#include "ishape/recon2d/reconstruct2d.h"

#include <cmath>

#include "ishape/recon2d/bc0_2d.h"
#include "ishape/recon2d/extract_polygon.h"
#include "ishape/recon2d/inflate2d.h"
#include "ishape/recon2d/label_state2d.h"
#include "ishape/recon2d/sculpt2d.h"

namespace ishape {

std::vector<EdgeId> bc0_2d(const FlatDt2& dt, Bc0Kind kind) {
  return kind == Bc0Kind::greedy ? bc0_greedy_2d(dt) : bc0_local_2d(dt);
}

Reconstruction2d reconstruct_2d(const FlatDt2& dt, Bc0Kind kind, StageTimer& timer) {
  Reconstruction2d r;
  timer.start("bc0");
  r.bc0 = bc0_2d(dt, kind);

  timer.start("hull");
  LabelState2d state(dt, r.bc0);
  r.hull_inside_triangles = state.count_inside();
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (state.umbrellas(v) > 1) ++r.non_manifold_before_inflating;

  timer.start("inflating");
  r.inflated = inflate_2d(state);
  r.pockets_filled = state.fill_enclosed_outside();

  timer.start("sculpturing");
  r.sculpted = sculpt_2d(state);
  r.polygon = boundary_cycle(state);
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (state.umbrellas(v) == 0) r.dominantly_interior.push_back(v);
  for (std::size_t i = 0; i < r.polygon.size(); ++i) {
    const Point2& a = dt.points[r.polygon[i]];
    const Point2& b = dt.points[r.polygon[(i + 1) % r.polygon.size()]];
    r.perimeter += std::sqrt(squared_length(a, b));
  }
  timer.stop();
  return r;
}

}  // namespace ishape
