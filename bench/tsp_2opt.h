// bench/tsp_2opt.h — the strongest simple baseline we compare the 2D method with: a
// nearest-neighbour tour improved by 2-opt until no move shortens it. Quadratic and more; for
// sets of up to a few thousand points.
#pragma once
#include <span>
#include <vector>

#include "ishape/core/types.h"

namespace ishape::baseline {

// A closed tour through all points as a vertex order starting at 0.
std::vector<VertexId> tsp_2opt(std::span<const Point2> points);

}  // namespace ishape::baseline
