// include/ishape/recon2d/extract_polygon.h
#pragma once
#include <vector>

#include "ishape/recon2d/label_state2d.h"

namespace ishape {

// The boundary between inside and outside as one counter-clockwise cycle of vertex ids, starting
// at its smallest id. Throws std::logic_error when the boundary is not a single simple cycle (a
// broken invariant, never a property of the input).
std::vector<VertexId> boundary_cycle(const LabelState2d& state);

}  // namespace ishape
