// tests/support/dt3_check.h — independent checks of 3D results against a fresh CGAL triangulation
// (never the flat structure under test).
#pragma once
#include <array>
#include <span>
#include <vector>

#include "ishape/core/types.h"

namespace ishape::test {

// For each triangle (vertex ids into `points`), whether it is a facet of CGAL's Delaunay
// triangulation of `points`.
std::vector<bool> are_delaunay_facets(std::span<const Point3> points,
                                      std::span<const std::array<VertexId, 3>> triangles);

}  // namespace ishape::test
