// include/ishape/delaunay/growing_dt3.h
#pragma once
#include <array>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "ishape/core/types.h"
#include "ishape/delaunay/flat_dt3.h"

namespace ishape {

// A 3D Delaunay triangulation that grows by insertion, for the tiles' halo rounds: each round
// inserts the points it fetched instead of triangulating the tile again (CGAL underneath, behind a
// pimpl so the tiles compile without CGAL). Vertices carry their global ids; some are "needed"
// (a tile's owned points). A cell may be marked final; the mark lives as long as the cell, and
// an insertion only ever destroys cells whose sphere holds the new point, so a final cell (no
// point still to come lies in or on its sphere) is never destroyed.
class GrowingDt3 {
 public:
  // A needed cell that is not final yet: one around a needed vertex, or around the far edge of a
  // triangle whose smallest vertex is needed (so the star of that edge is known).
  struct OpenCell {
    std::array<VertexId, 4> key;  // its vertices' global ids ascending; kNone (the infinite vertex) last
    bool infinite;
    // Finite: its four points, positively oriented, by ascending id (the last two swapped when
    // that order is negative). Infinite: p[0..2] its hull facet, the smallest id first, ordered
    // counter-clockwise seen from outside the hull (the normal (p1-p0)x(p2-p0) points out).
    std::array<Point3, 4> p;
    void* handle;  // valid until the next insert
  };

  GrowingDt3();
  ~GrowingDt3();
  GrowingDt3(const GrowingDt3&) = delete;
  GrowingDt3& operator=(const GrowingDt3&) = delete;

  // Inserts points[i] with global id ids[i] (distinct, not yet inserted), the first `needed` of
  // them needed: the caller holds the coordinates of what it inserts, not the whole input. One
  // call with the needed points and the first halo is one spatially sorted batch (two batches
  // cost a tile's first round about a quarter more in CGAL).
  void insert(std::span<const Point3> points, std::span<const VertexId> ids, std::size_t needed);
  int dimension() const;  // -1 when empty, 3 once four points span space

  // The open needed cells, each once, ordered by key. Requires dimension 3. The first call scans
  // every cell; later ones look only at what changed: the cells listed last time and the stars
  // of the vertices inserted since (no needed vertex may be inserted after the first call). A
  // cell that `settles` (when given) holds final is marked so at once and not listed: a test of
  // the cell alone, such as its sphere inside the halo box, then costs no 128 bytes a cell listed
  // and sorted (most of a large tile's first round).
  using Settles = std::function<bool(const OpenCell&)>;
  std::vector<OpenCell> open_cells(const Settles& settles = {});
  // The same set by walking every needed star again: the reference open_cells() is tested against.
  std::vector<OpenCell> open_cells_by_walking();
  void mark_final(const OpenCell& cell);

  // The triangulation as flat arrays: vertex i is the point of sorted_ids[i] (which holds exactly
  // the inserted ids, ascending), so `points` are those points in that order. Consumes the
  // triangulation: this object is empty afterwards.
  FlatDt3 flatten(std::span<const VertexId> sorted_ids, std::vector<Point3> points);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ishape
