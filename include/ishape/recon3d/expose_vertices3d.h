// include/ishape/recon3d/expose_vertices3d.h
#pragma once
#include <cstddef>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

// Brings buried sample points back onto the surface where one cell suffices: an inside cell that
// contains a vertex with no surface triangle and has exactly one facet on the surface, the facet
// opposite that vertex, moves outside. By Boissonnat's rule (a tetrahedron with one boundary
// facet whose opposite vertex is not on the boundary) the surface stays a closed manifold. Cells
// are taken in id order, passes repeat while one exposes a vertex. Returns the cells moved.
std::size_t expose_buried_vertices(LabelState3d& s);

}  // namespace ishape
