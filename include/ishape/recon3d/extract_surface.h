// include/ishape/recon3d/extract_surface.h
#pragma once
#include <array>
#include <vector>

#include "ishape/recon3d/label_state3d.h"

namespace ishape {

// The surface triangles, each oriented with its normal away from its inside cell. Orientation is
// combinatorial: finite cells are positively oriented (CGAL's convention, kept by symbolic
// perturbation even for flat cells), so the faces of one labelling are always consistently
// oriented, and outward wherever the inside cell has volume. Each face starts at its smallest
// vertex; faces are sorted, so the list is a function of the point set alone.
std::vector<std::array<VertexId, 3>> extract_surface(const LabelState3d& s);

// Vertices without any surface triangle, ascending.
std::vector<VertexId> vertices_off_surface(const LabelState3d& s);

}  // namespace ishape
