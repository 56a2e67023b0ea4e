// include/ishape/recon3d/hole_cover3d.h
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// Inside sides of the deflated walls (walls with the outside on both sides) by orientation
// propagation (ALGORITHMS.md §3.9, third round): a deflated triangle's partner across each of its
// edges is the wall met by walking around the edge from one of its two cells, the walk whose swept
// angle is closer to π (the flatter continuation). Surface walls know their inside (the cell that
// is not outside); sides spread from them in synchronous breadth-first layers by majority vote of
// the partners, so the result does not depend on any processing order. Ties stay unknown.
// Returns, per triangle, its inside cell (for surface walls: the cell that is not outside), or
// kNone.
std::vector<CellId> orient_deflated_walls(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                                          std::span<const std::uint8_t> outside);

// One round of the minimum-cut hull-hole cover.
struct HoleCoverRound {
  bool oriented = false;           // sides from orientation (rounds ≥ 1) or from flood depth only
  std::size_t deflated = 0;        // walls with the outside on both sides
  std::size_t seeded = 0;          // of them, with a deep (inside) side chosen
  std::size_t sides_by_orientation = 0;
  std::size_t caps = 0;            // surface walls rewarded for being closed off
  std::size_t cells_cut_off = 0;   // outside cells moved behind the cover
  std::size_t cover = 0;           // triangles added as walls
  double flow = 0;                 // the cut's weight, relative to the largest triangle's λ²
};

struct HoleCover3d {
  std::vector<TriangleId> added;  // sorted
  std::vector<HoleCoverRound> rounds;
  std::size_t holes = 0;          // covers: edge-connected groups of the added triangles
};

// The parameter-free minimum-cut cover of hull-holes (ALGORITHMS.md §3.9). Walls K start as
// `wall` (BC0); per round: flood from infinity; a graph over the outside cells whose edges are the
// non-wall triangles between them (capacity λ²), with source terms on the deep (inside) side and
// sink terms on the shallow side of every deflated wall (round 0: flood depth; later rounds:
// orientation, depth where unknown, plus cap terms), and the infinite cells tied to the sink. The
// cut nearest the source (unique, hence deterministic) is the cover; its triangles become walls.
// Repeats until a round adds nothing or `max_rounds` ran. Updates `wall`. `final_outside`, when
// given, receives flood_outside under the final walls: usually the last round's own flood, which
// then need not be run again.
HoleCover3d cover_holes_min_cut(const FlatDt3& dt, std::vector<std::uint8_t>& wall,
                                int max_rounds = 6, std::vector<std::uint8_t>* final_outside = nullptr);

}  // namespace ishape

namespace ishape {

// The thesis' own hull-hole detection and cover (§5.5.3–§5.6, ALGORITHMS.md §3.5), in label form as
// the prototype read it: per round, flood from infinity; OC = deflated walls, CC = face-connected
// non-outside cells; SE = edges shared by a deflated wall and a surface triangle; OC boundaries
// (OCB) = vertex-connected components of SE's 2-core. An OCB is a potential hole when it touches
// more than one CC, or one CC of genus > 0 whose hull it does not separate (Algorithm 11: a
// strip of hull triangles grown from one side of the OCB reaches its other side); it is a hole
// by the heuristic of §5.6.2 (a vertex on the surface or a deflated
// wall, joined to the OCB by a triangle's edge and in no other OCB). Its cover (Lemma 11) is the
// disk grown smallest key first from the OCB inside H(V), V the vertices of the associated CCs,
// from triangles with the outside on both sides; no disk: a twisted hole, reported. Rounds repeat
// until nothing is added (at most `max_rounds`). Kept as the reference the minimum cut is measured
// against (docs/decisions-3d-surface.md); updates `wall`.
struct ThesisHoleCover {
  std::vector<TriangleId> added;  // sorted
  std::size_t rounds = 0;
  std::size_t boundaries = 0;     // OCBs seen, summed over rounds
  std::size_t potential = 0, holes = 0, covered = 0, twisted = 0;
  std::size_t closed_by_strip_test = 0;  // one CC of genus > 0, but the OCB separates its hull
};
// Algorithm 11's test, on a triangle set H (`in_hull`, a CC's hull): whether a strip of H's
// triangles grown from one side of the loop's first edge, never crossing the loop, reaches the
// other side of that edge — the loop does not separate H, as a loop around a handle does not.
// (The thesis' front of toggled edges is this flood.) True also when the first edge does not
// have exactly two triangles of H: there are no sides to tell apart.
bool strip_crosses_loop(const FlatDt3& dt, std::span<const EdgeId> loop,
                        const std::function<bool(TriangleId)>& in_hull);

ThesisHoleCover cover_holes_thesis(const FlatDt3& dt, std::vector<std::uint8_t>& wall,
                                   int max_rounds = 6);

}  // namespace ishape
