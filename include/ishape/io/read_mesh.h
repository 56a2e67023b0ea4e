// include/ishape/io/read_mesh.h
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ishape/core/types.h"

namespace ishape {

// What a point or mesh file holds, as read: vertices in file order (duplicates kept) and, when
// asked for, its faces split into triangles (polygons as fans).
struct MeshData {
  std::vector<Point3> vertices;
  bool has_z = false;                           // false for two-column text files
  std::vector<std::array<VertexId, 3>> triangles;
  std::size_t polygons_split = 0;               // faces with more than 3 corners, fanned
};

// Reads a file by extension: .xy .xyz .pts .txt (text columns), .las (LAS 1.0–1.4 points),
// .ply (ascii / binary little or big endian, streamed in large blocks), .off, .obj. With `want_faces`, faces are read too (and
// required to index existing vertices). Throws InputError without the file name.
MeshData read_mesh_file(const std::string& path, bool want_faces);

// Reads a point file as read_mesh_file(path, false) does, but hands the vertices to `sink` in
// blocks of at most 65 536, in file order, duplicates kept, holding one block at a time (the
// first pass of a read that must not hold the whole cloud, io/read_points.h).
using PointBlockSink = std::function<void(std::span<const Point3>)>;
struct PointStreamInfo {
  std::uint64_t count = 0;  // vertices delivered
  bool has_z = false;
};
PointStreamInfo stream_point_file(const std::string& path, const PointBlockSink& sink);

}  // namespace ishape
