// include/ishape/recon3d/edge_walk.h
#pragma once
#include <span>

#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// Turning around edge xy inside cell q, which was entered through its facet x y a: the other facet
// of q that contains xy is the one opposite a, with apex b (possibly the infinite vertex).
struct RingStep {
  int facet;     // index in q of the facet to leave through (= the index of a)
  VertexId apex; // b
};
inline RingStep next_around_edge(const FlatDt3& dt, CellId q, VertexId x, VertexId y, VertexId a) {
  RingStep s{-1, kNone};
  for (int k = 0; k < 4; ++k) {
    const VertexId v = dt.cell_v[q][k];
    if (v == a) s.facet = k;
    else if (v != x && v != y) s.apex = v;
  }
  return s;
}

// Where a walk around an edge stops: the first wall triangle met, the cell before it, and the
// angle swept from the start (the cells outside the convex hull together span 2π minus the
// finite cells' angles around the edge).
struct EdgeWalkEnd {
  TriangleId wall;
  CellId cell;
  double angle;
};

// Walks around edge xy of triangle t, starting in t's cell q and moving away from t, across
// triangles that are not walls. Every edge of a wall triangle has a second wall triangle or
// reaches t again, so the walk ends.
EdgeWalkEnd walk_to_wall(const FlatDt3& dt, std::span<const std::uint8_t> wall, TriangleId t,
                         VertexId x, VertexId y, CellId q, bool with_angle);

}  // namespace ishape
