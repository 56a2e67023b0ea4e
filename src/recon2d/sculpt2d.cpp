// Sculpturing to an interpolating boundary (thesis §4.4, Algorithm 6).
#include "ishape/recon2d/sculpt2d.h"

#include "candidate_queue.h"

namespace ishape {

bool sculpt_candidate(const LabelState2d& s, TriangleId t, double& delta) {
  const FlatDt2& dt = s.dt();
  if (!s.inside(t)) return false;
  int on_hull = -1;
  for (int i = 0; i < 3; ++i) {
    if (s.hull_sides(dt.tri_e[t][i]) == 0) continue;
    if (on_hull >= 0) return false;  // two boundary edges: removal would pinch
    on_hull = i;
  }
  if (on_hull < 0 || s.umbrellas(dt.tri_v[t][on_hull]) != 0) return false;
  delta = -edge_length(dt, dt.tri_e[t][on_hull]);
  for (int i = 0; i < 3; ++i)
    if (i != on_hull) delta += edge_length(dt, dt.tri_e[t][i]);
  return true;
}

std::size_t sculpt_2d(LabelState2d& s) {
  const FlatDt2& dt = s.dt();
  detail::CandidateQueue queue(dt);
  double delta = 0;
  // Candidates have an interior vertex opposite their boundary edge: start from the stars of the
  // interior vertices, not all triangles.
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (s.umbrellas(v) == 0)
      for (TriangleId t : dt.triangles_around(v))
        if (sculpt_candidate(s, t, delta)) queue.update(t, true, delta);
  std::size_t removed = 0;
  TriangleId t;
  while (queue.pop(t)) {
    if (!sculpt_candidate(s, t, delta)) continue;
    s.set_inside(t, false);
    ++removed;
    for (VertexId v : dt.tri_v[t])
      for (TriangleId u : dt.triangles_around(v)) {
        const bool c = sculpt_candidate(s, u, delta);
        queue.update(u, c, delta);
      }
  }
  return removed;
}

}  // namespace ishape
