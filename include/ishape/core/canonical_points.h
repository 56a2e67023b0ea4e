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

// What a report says of a set: its dimension and counts (also of a set left on disk).
struct PointCounts {
  int dim = 0;
  std::size_t points = 0, input_count = 0, duplicates_merged = 0;
};
inline PointCounts counts_of(const PointSet& s) { return {s.dim, s.points.size(), s.input_count, s.duplicates_merged}; }

// Sorts `raw` lexicographically and merges exact duplicates (bitwise-equal coordinates after
// -0.0 is folded into +0.0). `dim` is stored as given.
PointSet canonicalize(std::vector<Point3> raw, int dim);

// A point as read with its 0-based input position.
struct InputPoint {
  Point3 p;
  std::uint64_t index;
};
// Folds -0.0 into +0.0 (the one spelling of zero that canonical sets hold).
inline Point3 fold_negative_zero(Point3 p) {
  if (p.x == 0.0) p.x = 0.0;
  if (p.y == 0.0) p.y = 0.0;
  if (p.z == 0.0) p.z = 0.0;
  return p;
}
// Sorts `recs` (points already folded) lexicographically and appends them to `set` with
// duplicates merged, each keeping its first input position; the caller guarantees that every
// point of `recs` follows every point already in `set` (canonicalize's one piece, or the slabs of
// read_points_external in order). Updates points and first_input_index only.
void append_canonical(std::vector<InputPoint>& recs, PointSet& set);

// The 2D coordinates of a canonical set, in id order.
std::vector<Point2> xy_of(const PointSet& set);

}  // namespace ishape
