// include/ishape/recon2d/label_state2d.h
#pragma once
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt2.h"

namespace ishape {

// The label engine in 2D (ALGORITHMS.md §2): every Delaunay triangle, infinite ones included, is
// inside or outside; the current boundary H is the set of edges between the two. Walls (the BC
// edges) stop the initial flood from infinity. A wall with the outside on both sides (a dangling
// BC path) is still part of the thesis' manifold hull H(BC) and counts twice at its vertices, so
// umbrellas(v) = (boundary edges at v + 2 * outside walls at v) / 2:
//   0 = interior, 1 = manifold, > 1 = non-manifold (pinched or on a dangling path).
class LabelState2d {
 public:
  // Algorithm 4: floods from the infinite triangles across edges that are not walls; what is not
  // reached is inside. `walls` are edge ids.
  LabelState2d(const FlatDt2& dt, std::span<const EdgeId> walls);

  const FlatDt2& dt() const { return dt_; }
  bool inside(TriangleId t) const { return inside_[t]; }
  bool is_wall(EdgeId e) const { return wall_[e]; }

  // How many sides of e lie on H: 1 for a boundary edge, 2 for a wall with the outside on both
  // sides, 0 otherwise.
  int hull_sides(EdgeId e) const {
    const bool a = inside_[dt_.edge_t[e][0]];
    const bool b = inside_[dt_.edge_t[e][1]];
    if (a != b) return 1;
    return (!a && wall_[e]) ? 2 : 0;
  }
  int umbrellas(VertexId v) const { return hull_count_[v] / 2; }

  // Relabels one finite triangle and updates the umbrella counts of its vertices.
  void set_inside(TriangleId t, bool inside);

  // Outside triangles that the outside can no longer reach from infinity (pockets sealed by
  // inflating) become inside. Returns how many changed.
  std::size_t fill_enclosed_outside();

  std::size_t count_inside() const;

 private:
  void add_edge_counts(TriangleId t, int sign);

  const FlatDt2& dt_;
  std::vector<std::uint8_t> inside_;
  std::vector<std::uint8_t> wall_;
  std::vector<std::int32_t> hull_count_;
};

// Δ-length helpers shared by inflating and sculpturing (one function per quantity: contract 2).
inline double edge_length(const FlatDt2& dt, EdgeId e) { return std::sqrt(dt.edge_len2[e]); }

}  // namespace ishape
