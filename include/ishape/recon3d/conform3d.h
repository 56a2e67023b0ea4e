// include/ishape/recon3d/conform3d.h
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// Conforming (thesis §5.5.2, §5.7, Algorithm 12; ALGORITHMS.md §3.4) in label form. A wall set W
// (the BC) and its outside (cells reachable from infinity without crossing W) give, per edge and
// vertex of the hull (walls with an outside side):
// * deflated edge: the outside cells around it fall into more than one arc between walls;
// * pinched edge: the arcs of its non-outside cells belong to two or more closed components
//   (face-connected non-outside cells), so it lies in more than two components — the deflated
//   part and two CCs — against property 2;
// * deflated vertex: its outside cells fall into more than one group joined through non-wall
//   triangles at it;
// * isolated vertex: a deflated vertex on no deflated edge (property 1);
// * no-umbrella vertex: a vertex of the deflated part whose deflated triangles (link edges) and
//   deflated edges (link vertices) cannot lie in one umbrella: a link vertex of degree > 2, or a
//   cycle of link edges beside other link edges or vertices (property 3).
enum ConformityBits : std::uint8_t {
  kEdgeDeflated = 1,
  kEdgePinched = 2,
  kVertexDeflated = 1,
  kVertexIsolated = 2,
  kVertexNoUmbrella = 4,
};

struct ConformityFlags {
  std::vector<std::uint8_t> edge;    // per edge: kEdgeDeflated | kEdgePinched
  std::vector<std::uint8_t> vertex;  // per vertex: kVertexDeflated | kVertexIsolated | kVertexNoUmbrella
};

// Every edge and vertex, in parallel (each on its own, so the result is schedule-free).
ConformityFlags conformity_flags(const FlatDt3& dt, std::span<const std::uint8_t> wall,
                                 std::span<const std::uint8_t> outside);

struct Conforming3d {
  std::size_t isolated_vertices = 0;   // found at the start, property 1
  std::size_t pinched_edges = 0;       // property 2
  std::size_t no_umbrella_vertices = 0;  // property 3
  std::size_t repaired = 0;            // entities made conforming (those found and those that
                                       // became non-conforming on the way)
  std::size_t left = 0;                // still non-conforming at the end (0 by construction)
  std::size_t passes = 0;              // rounds of the outer loop
  std::size_t hull_cells = 0;          // cells filled by the hull of a 1-neighbourhood
  std::size_t addable_cells = 0;       // by the addable tetrahedra, smallest Σλ first
  std::size_t star_cells = 0;          // by filling a whole star (the last resort)
  std::size_t found() const { return isolated_vertices + pinched_edges + no_umbrella_vertices; }
};

// Algorithm 12: while some entity is non-conforming, fill (outside -> walled) first the outside
// cells at it spanned by its 1-neighbourhood on the hull, repeated while that changes the set of
// non-conforming entities; then, for each one left, the outside cells on its hull triangles in
// order of the summed λ of their triangles not yet walls, until it conforms; an entity still
// non-conforming after that has its whole star filled. Entities are visited in id order (vertices,
// then edges), so the result is deterministic. Filling a cell makes its four triangles walls.
// Updates `wall`; afterwards conformity_flags reports no isolated, pinched or no-umbrella entity.
Conforming3d conform_3d(const FlatDt3& dt, std::vector<std::uint8_t>& wall);

}  // namespace ishape
