// include/ishape/io/write_polygon.h
#pragma once
#include <array>
#include <string>
#include <vector>

#include "ishape/core/canonical_points.h"

namespace ishape {

// Writers for 2D results. Every writer writes to a temporary file and renames it into place, and
// writes coordinates in shortest round-trip form, so each output vertex reads back to exactly the
// input point. Throws OutputError.

// Shortest decimal text that reads back to exactly `v`.
std::string format_double(double v);

// OBJ: every point as a vertex ("v x y z", in id order) and the polygon as one closed "l" line.
void write_polygon_obj(const std::string& path, const PointSet& points,
                       const std::vector<VertexId>& polygon);

// Plain text: the polygon's points in boundary order, one "x y" per line.
void write_polygon_xy(const std::string& path, const PointSet& points,
                      const std::vector<VertexId>& polygon);

// OBJ: every point as a vertex and one "l a b" line per edge.
void write_edges_obj(const std::string& path, const PointSet& points,
                     const std::vector<std::array<VertexId, 2>>& edges);

// An SVG drawing: the edges (light, e.g. BC0), the polygon (filled, dark outline), the points, and
// the highlighted points (e.g. dominantly interior) in red. Any layer may be empty.
struct SvgLayers {
  std::vector<std::array<VertexId, 2>> edges;
  std::vector<VertexId> polygon;
  std::vector<VertexId> highlighted;
  std::string title;
};
void write_svg(const std::string& path, const PointSet& points, const SvgLayers& layers);

}  // namespace ishape
