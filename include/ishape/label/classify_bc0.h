// include/ishape/label/classify_bc0.h
#pragma once
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// The label view of a boundary complex in 3D (ALGORITHMS.md §2, §3.3; thesis §3.3.1, §5.5).
//
// * outside: the cells C_ext reachable from the infinite cells without crossing a BC triangle;
// * a BC triangle is deflated when both its cells are outside;
// * a BC edge is deflated when the outside cells around it fall into more than one arc (arcs are
//   broken by BC triangles);
// * outside_groups(v): the groups the outside cells around v fall into, connected through non-BC
//   triangles containing v; v is deflated when there is more than one;
// * umbrellas(v) (the u-valence): the closed fans of BC triangles around v that bound those groups
//   (a BC triangle with the outside on both sides counts on both): 0 interior, 1 manifold, > 1
//   non-manifold (a pinch, or a sheet seen from both sides);
// * OC (deflated components): deflated triangles, edges and vertices, connected through shared
//   vertices; CC (closed components): the other BC triangles, connected through shared edges.
struct Bc0Classification {
  std::vector<std::uint8_t> outside;            // per cell
  std::vector<std::uint8_t> triangle_deflated;  // per BC triangle, in the order given
  std::vector<std::uint8_t> edge_deflated;      // per edge of the triangulation (0 if not BC)
  std::vector<std::uint32_t> outside_groups;    // per vertex
  std::vector<std::uint32_t> umbrellas;         // per vertex
  std::size_t outside_cells = 0;
  std::size_t deflated_triangles = 0, deflated_edges = 0, deflated_vertices = 0;
  std::size_t deflated_components = 0;  // OC
  std::size_t closed_components = 0;    // CC
};

// With `given_outside` (one byte per cell), that is C_ext instead of the flood: the tiles classify
// their part of the triangulation with the outside cells they learned from the others
// (tiles/tiled_bc0.h). Each entity's class reads only the cells of its own star, so it is exact
// wherever those are.
Bc0Classification classify_bc0(const FlatDt3& dt, std::span<const TriangleId> bc,
                               std::span<const std::uint8_t> given_outside = {});

}  // namespace ishape
