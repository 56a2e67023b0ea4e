// Helpers for the 3D tests: canonical points from raw ones, shared meshes' vertex sets, hashes.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "ishape/core/canonical_hash.h"
#include "ishape/core/canonical_points.h"
#include "ishape/delaunay/flat_dt3.h"
#include "ishape/io/read_points.h"
#include "test_paths.h"

namespace ishape::test {

inline std::vector<std::string> shared_3d_meshes() {
  std::vector<std::string> files;
  const std::string dir = shared_data_dir();
  if (dir.empty() || !std::filesystem::is_directory(dir + "/3d")) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/3d"))
    if (e.path().extension() == ".off") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

inline std::uint64_t triangle_set_hash(const FlatDt3& dt, const std::vector<TriangleId>& tris) {
  SimplexSetHash h;
  for (TriangleId t : tris) {
    const auto& v = dt.tri_v[t];
    h.add(std::array<Point3, 3>{dt.points[v[0]], dt.points[v[1]], dt.points[v[2]]});
  }
  return h.value();
}

}  // namespace ishape::test
