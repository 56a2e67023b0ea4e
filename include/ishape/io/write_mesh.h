// include/ishape/io/write_mesh.h
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ishape/core/canonical_points.h"
#include "ishape/core/point_stream.h"

namespace ishape {

// A triangle set to write, with optional per-face and per-vertex properties that a viewer can
// colour by (PLY only).
struct MeshOutput {
  std::vector<std::array<VertexId, 3>> faces;
  std::string face_property;                 // e.g. "deflated"; empty: none
  std::vector<std::uint8_t> face_values;
  std::string vertex_property;               // e.g. "umbrellas"; empty: none
  std::vector<std::uint32_t> vertex_values;  // per point
};

// Writes every point as a vertex (in id order) and the faces, chosen by extension: .ply (binary
// little endian, double coordinates, with the properties), .off, .obj. Temporary file, then
// rename; shortest round-trip coordinates in the text formats. Throws OutputError, or
// InputError for an unknown extension.
void write_mesh(const std::string& path, const PointSet& points, const MeshOutput& mesh);
// The same, the vertices from a pass over them (a set left on disk, io/read_points.h).
void write_mesh(const std::string& path, const PointStream& points, const MeshOutput& mesh);

// Writes points only: .xyz (ASCII "x y z"), .ply (binary little endian doubles).
void write_points(const std::string& path, const std::vector<Point3>& points);

}  // namespace ishape
