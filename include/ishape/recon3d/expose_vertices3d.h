// include/ishape/recon3d/expose_vertices3d.h
#pragma once
#include <cstddef>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

// Brings sample points on no surface triangle back onto the surface. Such a point has cells of one
// label around it: buried (inside) or floating (outside). First the flat cells at it (flat to
// rounding, as on a plane sampled exactly) with the flat cells of their label joined to them, if
// they touch the other label; else one cell of its star next to the other label, or such a cell
// behind one of the star, single cells first, in cell order: for a floating point the first of
// these that is legal, for a buried one the legal one whose surface triangles among its cells'
// facets are the shortest (the first on ties). A move is legal when it makes the point and every
// vertex of the changed cells manifold and keeps the Euler characteristic (infinite cells never
// change).
// Vertices in id order, cells in id order, passes repeat while one exposes a point. Returns the
// cells moved.
std::size_t expose_buried_vertices(LabelState3d& s);

// A tent: a vertex whose only surface triangles are the three faces at it of one cell — a point
// of the other sheet of a thin fold, reached across the gap (sculpturing cannot remove the cell:
// the point would leave the surface). The cell changes side and the point is exposed by another
// move as above, the one that lowers the surface area most; nothing changes when none does.
// Vertices in id order; one that a later re-seat makes a tent gets another turn after the pass
// (in id order, until none is left). Returns the vertices re-seated.
std::size_t reseat_tent_vertices(LabelState3d& s);

}  // namespace ishape
