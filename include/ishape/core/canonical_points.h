// include/ishape/core/canonical_points.h
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ishape/core/types.h"

namespace ishape {

// A point set in canonical form (DESIGN.md contract 1): exact duplicates merged, points sorted
// lexicographically by (x, y, z). A point's id is its rank in that order, so every tie broken by
// ids is broken by the lexicographic point order, whatever the input order was.
struct PointSet {
  int dim = 0;                                // 2 or 3
  std::vector<Point3> points;                 // z == 0 when dim == 2
  std::vector<std::uint64_t> first_input_index;  // 0-based input position of each point's first copy
  std::size_t input_count = 0;                // points read, duplicates included
  std::size_t duplicates_merged = 0;          // input_count - points.size()
};

// Sorts `raw` lexicographically and merges exact duplicates (bitwise-equal coordinates after
// -0.0 is folded into +0.0). `dim` is stored as given.
PointSet canonicalize(std::vector<Point3> raw, int dim);

// The 2D coordinates of a canonical set, in id order.
std::vector<Point2> xy_of(const PointSet& set);

}  // namespace ishape
