// include/ishape/io/read_points.h
#pragma once
#include <string>

#include "ishape/core/canonical_points.h"

namespace ishape {

// Reads a point file and returns it in canonical form (duplicates merged, lexicographic order).
//
// Formats, chosen by extension:
//   .xy .xyz .pts .txt  ASCII, one point per line, 2 or more columns separated by spaces, tabs or
//                       commas ("x y" or "x y z", further columns ignored); '#' starts a comment;
//                       a lone count on the first line is skipped
//   .ply                ascii, binary_little_endian or binary_big_endian; element "vertex" with
//                       properties x, y, [z] of any scalar type; other properties/elements skipped
//   .las                LAS 1.0–1.4, point data formats 0–10, uncompressed (LAZ is refused with
//                       a message); scale and offset applied; streamed in blocks
//   .off .obj           the vertices only
// The set is 2D when the file has two columns or all z are equal.
//
// Throws InputError (message without the file name) for: a missing or unreadable file, an unknown
// extension, an empty file, a malformed line or header, NaN/Inf/out-of-range coordinates (with the
// line number), a truncated binary PLY or LAS, fewer than 3 distinct points.
PointSet read_points(const std::string& path);

}  // namespace ishape
