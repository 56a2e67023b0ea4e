// include/ishape/mesh/mesh_geometry.h
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "ishape/io/read_mesh.h"

namespace ishape {

// Pairs of faces that intersect other than in their shared vertices or edge, decided with CGAL's
// exact predicates (faces sharing an edge: coplanar and folded onto each other; sharing a vertex:
// an edge of one crosses the other; sharing nothing: any contact). Degenerate faces are skipped.
std::size_t self_intersecting_pairs(const MeshData& mesh);

// The points that are not at the position of any mesh vertex (exact coordinate match).
std::vector<std::size_t> uninterpolated_points(const MeshData& mesh, std::span<const Point3> points);

// Comparison with a ground-truth mesh: the symmetric Hausdorff distance, approximated on the
// vertices and `samples_per_mesh` area-uniform points of each mesh (deterministic), relative to
// the ground truth's bounding-box diagonal; and the share of ground-truth triangles present in
// the mesh (and of mesh triangles present in the ground truth), matched by vertex coordinates.
struct GroundTruthComparison {
  double hausdorff_relative = 0;
  // Its two sides: from the mesh to the ground truth and back, with the sample farthest away.
  double to_truth_relative = 0, from_truth_relative = 0;
  Point3 to_truth_at{0, 0, 0}, from_truth_at{0, 0, 0};
  double recall = 0;     // ground-truth triangles found / ground-truth triangles
  double precision = 0;  // mesh triangles in the ground truth / mesh triangles
};
GroundTruthComparison compare_with_ground_truth(const MeshData& mesh, const MeshData& truth,
                                                std::size_t samples_per_mesh = 100000);

}  // namespace ishape
