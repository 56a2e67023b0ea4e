// include/ishape/tiles/tile_delaunay.h
#pragma once
#include <functional>
#include <span>
#include <vector>

#include "ishape/delaunay/flat_dt3.h"
#include "ishape/tiles/point_index.h"

namespace ishape {

// The Delaunay triangulation of one tile's owned points and a halo around them, certified
// (DESIGN.md §4): every cell the tile needs is a cell of the global triangulation. Needed are the
// cells incident to an owned point and the cells around every edge of every triangle the tile
// owns (a triangle is owned by the tile of its smallest vertex), so the tile knows the exact star
// of each of those edges (ALGORITHMS.md §3.2).
//
// A finite cell is certified when no point outside the tile's point set may lie in its
// circumsphere, an infinite cell (a hull facet) when none may lie beyond the facet's plane; both
// tests are conservative (margins cover the floating-point error of the circumcentre and the
// plane), so a point on the sphere or the plane is fetched too, and CGAL's symbolic perturbation
// then decides the same way as in the global triangulation. While a needed cell is not
// certified, one violating point per such cell is fetched (the deepest one in its sphere, by
// CGAL's exact in-sphere test in a filtered nearest search of the k-d tree over all points, the
// halo box left out; for a hull facet, the point the global triangulation joins to it, by branch
// and bound), unless a point fetched this round already violates it, and the fetched points are
// inserted into the tile's triangulation, which lives across the rounds (GrowingDt3). A
// certified cell is final and is not tested again; after the first round only what changed is
// looked at. Degenerate parts that give up a point a round get more points a cell after 16
// rounds and a doubling halo box after 48. See docs/tiles.md.
struct TileDelaunay {
  std::vector<VertexId> global;     // local vertex -> global id, ascending (so local order = global order)
  std::vector<std::uint8_t> owned;  // per local vertex
  FlatDt3 dt;                       // local ids; dt.points are the points of `global`
  int rounds = 0;                   // insertion rounds until every needed cell was certified
  double initial_halo = 0;          // the halo width the first round used
};

// The rounds after which the certification fetches more at once, for parts that give up a point
// at a time (degenerate ones): from `patient` on each open cell fetches up to 16 violators, from
// `impatient` on twice as many each round, from `last` on the halo box also doubles each round.
// The defaults are the product's; tests lower them to reach each fallback on small inputs.
struct HaloRounds {
  int patient = 16, impatient = 48, last = 96;
};

// `owned` ascending global ids inside `tile`; `buckets` index all `points`. `initial_halo` < 0:
// estimated from the spacing of the owned points (k nearest neighbours, nanoflann).
// `before_round`, if given, is told before each round how many points the tile will hold after
// it (the tiled run claims their memory there, and may wait: tiles/flight_budget.h).
// The tile holds only the points it needs: its owned points, given with their ids, and the
// halo's, which come with the index's answers; `point_count` is the size of the whole input.
TileDelaunay certified_tile_delaunay(std::size_t point_count, const PointIndex& buckets, const Box3& tile,
                                     std::span<const VertexId> owned, std::span<const Point3> owned_points,
                                     double initial_halo = -1, const HaloRounds& fallback = {},
                                     const std::function<void(std::size_t held)>& before_round = {});
// The same, the owned points taken from all `points` (which `buckets` index).
TileDelaunay certified_tile_delaunay(std::span<const Point3> points, const PointIndex& buckets,
                                     const Box3& tile, std::span<const VertexId> owned,
                                     double initial_halo = -1, const HaloRounds& fallback = {},
                                     const std::function<void(std::size_t held)>& before_round = {});

// Owned-point spacing estimate (the owned points given): twice the 90th percentile of the distance to the 8th nearest
// owned neighbour over a sample of at most 256 owned points. With fewer than 9 owned points (a
// tile that catches a few points at its corner), twice the largest distance to the 8th nearest
// of all points (`index`): the tile's diagonal, as before, made the halo box of a 5-point tile
// of a 2·10^7-point sample hold 984 651 points (1.3 GB).
double estimate_halo(const PointIndex& index, std::span<const Point3> owned);

}  // namespace ishape
