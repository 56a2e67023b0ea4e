// Inflating the manifold hull to a manifold boundary (thesis §4.3, Algorithm 5).
#include "ishape/recon2d/inflate2d.h"

#include "candidate_queue.h"

namespace ishape {

namespace {
bool is_candidate(const LabelState2d& s, TriangleId t) {
  const FlatDt2& dt = s.dt();
  if (s.inside(t) || dt.is_infinite(t)) return false;
  for (VertexId v : dt.tri_v[t])
    if (s.umbrellas(v) > 1) return true;
  return false;
}
}  // namespace

double inflate_delta(const LabelState2d& s, TriangleId t) {
  double delta = 0;
  for (EdgeId e : s.dt().tri_e[t]) {
    const double len = edge_length(s.dt(), e);
    delta += s.hull_sides(e) > 0 ? -len : len;
  }
  return delta;
}

std::size_t inflate_2d(LabelState2d& s) {
  const FlatDt2& dt = s.dt();
  detail::CandidateQueue queue(dt);
  // Candidates touch a non-manifold vertex: start from those vertices' stars, not all triangles.
  for (VertexId v = 0; v < dt.num_vertices(); ++v)
    if (s.umbrellas(v) > 1)
      for (TriangleId t : dt.triangles_around(v))
        if (is_candidate(s, t)) queue.update(t, true, inflate_delta(s, t));
  std::size_t added = 0;
  TriangleId t;
  while (queue.pop(t)) {
    if (!is_candidate(s, t)) continue;  // defensive: entries are refreshed on every change
    s.set_inside(t, true);
    ++added;
    for (VertexId v : dt.tri_v[t])
      for (TriangleId u : dt.triangles_around(v))
        queue.update(u, is_candidate(s, u), is_candidate(s, u) ? inflate_delta(s, u) : 0.0);
  }
  return added;
}

}  // namespace ishape
