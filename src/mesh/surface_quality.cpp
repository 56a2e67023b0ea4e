#include "ishape/mesh/surface_quality.h"

namespace ishape {

SurfaceQuality surface_quality(const MeshData& mesh, std::span<const Point3> points,
                               const MeshData* truth, std::size_t samples) {
  SurfaceQuality q;
  q.topology = mesh_topology(mesh);
  q.self_intersecting_pairs = self_intersecting_pairs(mesh);
  q.uninterpolated = uninterpolated_points(mesh, points).size();
  if (truth) q.truth = compare_with_ground_truth(mesh, *truth, samples);
  return q;
}

}  // namespace ishape
