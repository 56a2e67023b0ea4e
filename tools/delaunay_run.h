// The 3D Delaunay triangulation a command works on, in core (one tile) or from the tiles
// (--tile-size), where BC0 comes from the tiles too (tiles/tiled_bc0.h).
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "cli_common.h"
#include "ishape/core/bc0_kind.h"
#include "ishape/core/point_stream.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/label/classify_bc0.h"

namespace ishape::cli {

struct DelaunayRun {
  FlatDt3 dt;
  std::optional<std::vector<TriangleId>> bc0;  // set for tiled runs: sorted ids of dt
  std::size_t spanning = 0;                    // |S| of the tiled run
  nlohmann::json tiling;                       // the report's "tiling" object (tiled runs)
  // Tiled runs without stitching (stitch = false): dt stays empty; BC0 as sorted vertex triples,
  // its classification from the tiles, and the triangulation's counts.
  std::vector<std::array<VertexId, 3>> bc0_triples;
  std::optional<Bc0Classification> classes;
  std::size_t cells = 0, triangles = 0, edges = 0;
};

// Stages "delaunay" (in core) or "tiles" and "stitch" (tiled). A tiled run with --bc0 greedy and
// more than one tile is a usage error: the greedy BC0 is the one-tile reference.
// With `stitch` false (ishape bc0), a tiled run classifies BC0 tile by tile instead of stitching
// the triangulation, so the whole triangulation is never in memory; with `classify` (ishape
// check) a stitched tiled run classifies tile by tile too. Tiled runs that classify set
// bc0_triples and classes.
//
// The points come as passes over them (core/point_stream.h): a tiled run without stitching never
// holds them; a one-tile or stitched run loads them when they are not in memory.
DelaunayRun delaunay_run(const PointStream& points, const CommonOptions& common, Bc0Kind kind,
                         const std::string& input, StageTimer& timer, bool stitch = true,
                         bool classify = false);
inline DelaunayRun delaunay_run(const PointSet& points, const CommonOptions& common, Bc0Kind kind,
                                const std::string& input, StageTimer& timer, bool stitch = true,
                                bool classify = false) {
  return delaunay_run(stream_of(points.points), common, kind, input, timer, stitch, classify);
}

}  // namespace ishape::cli
