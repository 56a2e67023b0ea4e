// include/ishape/recon3d/star_repair3d.h
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

struct StarRepair3d {
  std::size_t non_manifold_before = 0;
  std::size_t group_flips = 0;
  std::size_t cells_to_outside = 0, cells_to_inside = 0;
  std::size_t vertices_deferred = 0;  // in a cycle, their deep carve put off until the rest is done
  std::size_t vertices_given_up = 0;  // still non-manifold after kMaxVisits visits
  std::vector<VertexId> given_up;     // those vertices (of the last pass)
  std::vector<CellId> changed;        // cells whose label changed, in order (may repeat)
  StarRepair3d& operator+=(const StarRepair3d& o);
};

// Star repair (ALGORITHMS.md §3.9, settled in docs/decisions-3d-surface.md): the cells around a
// surface vertex fall into groups of equal label, connected through triangles at the vertex; the
// vertex is manifold exactly when there are two. While a vertex has more, one group changes label:
// never a group with an infinite cell; with `keep_points`, never one whose change leaves a vertex
// without surface, unless it is an outside group of the smallest cells at the vertex (its longest
// facet no longer than any other group's: a pocket, filled rather than the open space beside it);
// then outside groups before inside ones (filling keeps thin parts connected, carving cuts them),
// then, among outside groups, any but open space (a longest facet over 16 times the smallest
// outside group's), then the fewest cells, then the smallest cell id. A vertex visited more than
// 4 times is in a cycle: groups that undo an earlier flip of the run then come after all others,
// whatever the criteria above, and up to its 8th visit open space comes after those. Unless
// undoing is cheaper there: when the group it would change without the cycle rule undoes a flip,
// and every vertex that change leaves non-manifold has a choice of its own (with the cycle rule,
// not that group) whose longest facet is more than 1.2 times shorter than the vertex's choice's
// (3 times, if the choice is a fill), the vertex undoes the flip. And when its choice is then a
// carve deep into the solid (a longest facet over 16 times its distance to its nearest
// neighbour), it waits until no other vertex needs a visit, and the cycle rule decides alone at
// that visit. Vertices are visited smallest id first and revisited when a cell of theirs changes,
// so the result depends on the labels alone.
//
// `seeds`: visit only these vertices (and those of the cells that change), instead of all.
StarRepair3d repair_stars_3d(LabelState3d& s, bool keep_points,
                             std::span<const VertexId> seeds = {}, bool all_vertices = true);

// The repair used between stages: first keeping every point on the surface, then, for what is
// left, without that guard. With `seeds`, local to them (and the vertices of changed cells).
StarRepair3d repair_stars_3d(LabelState3d& s);
StarRepair3d repair_stars_3d_around(LabelState3d& s, std::span<const VertexId> seeds);

}  // namespace ishape
