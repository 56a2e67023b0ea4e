// tests/support/polygon_check.h — an independent check that a vertex cycle is one simple closed
// polygon. It uses only the points and the cycle (none of the reconstruction's bookkeeping) and
// CGAL's exact predicates for every intersection test.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "ishape/core/types.h"

namespace ishape::test {

// Empty when `cycle` is a simple polygon: at least 3 vertices, each at most once (so every vertex
// of it has degree 2 and it is one cycle), no two edges intersecting except adjacent edges at
// their shared endpoint. Otherwise a description of the first defect found.
std::string simple_polygon_defect(std::span<const Point2> points, std::span<const VertexId> cycle);

// The same cycle up to rotation and direction.
bool same_cycle(std::span<const VertexId> a, std::span<const VertexId> b);

}  // namespace ishape::test

namespace ishape::test {

// Whether point q lies strictly inside the simple polygon `cycle` (CGAL's exact predicate).
bool strictly_inside(std::span<const Point2> points, std::span<const VertexId> cycle,
                     const Point2& q);

}  // namespace ishape::test
