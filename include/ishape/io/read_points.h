// include/ishape/io/read_points.h
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ishape/core/canonical_points.h"
#include "ishape/core/point_stream.h"
#include "ishape/core/scratch_file.h"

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

// The same point set, read without ever holding the raw input: the first pass streams the file
// (io/read_mesh.h) for the count, the dimension and a systematic sample of x; the second streams
// it again into slab files in a new directory under `dir`, each slab an x range of about
// `slab_points` points (from the sample's quantiles); each slab is then sorted on its own and
// appended. Slabs are x ranges and the order is x first, so the slabs in order are the canonical
// order: no merge. Peak memory is the result (32 bytes a point) plus one slab and the buffers,
// instead of about twice the result. The slab directory is removed at the end, also on failure.
//
// Throws what read_points throws; also InputError when the file changed between the passes, and
// OutputError naming a slab file that cannot be written or read back (full disk).
struct ExternalReadOptions {
  std::string dir;                                // where the slab directory goes; empty: $TMPDIR or /tmp
  std::uint64_t slab_points = std::uint64_t(1) << 23;  // target points per slab (sorted in memory)
  std::uint64_t buffer_bytes = std::uint64_t(64) << 20;  // records buffered before they are appended
  // Called after each block of each pass: pass 1 or 2, points read in that pass.
  std::function<void(int pass, std::uint64_t points)> progress;
};
struct ExternalReadStats {
  std::size_t slabs = 0;        // non-empty slab files
  std::uint64_t largest_slab = 0;  // points (duplicates included)
};
PointSet read_points_external(const std::string& path, const ExternalReadOptions& options,
                              ExternalReadStats* stats = nullptr);

// The same set left on disk, for runs that must not hold it (a tiled bc0 under --memory-limit):
// its points in id order, 24 bytes each, in a scratch file in options.dir (or $TMPDIR, /tmp)
// that is unlinked at once and goes with the last copy of this (core/scratch_file.h). The input
// positions are not kept. Throws what read_points_external throws.
struct PointFile {
  int dim = 0;
  std::size_t count = 0, input_count = 0, duplicates_merged = 0;
  std::shared_ptr<const ScratchFile> file;
  PointCounts counts() const { return {dim, count, input_count, duplicates_merged}; }
  PointStream stream() const;        // blocks of 65 536 points read from the file
  std::vector<Point3> load() const;  // all of them, into memory
};
PointFile read_points_to_file(const std::string& path, const ExternalReadOptions& options,
                              ExternalReadStats* stats = nullptr);

}  // namespace ishape
