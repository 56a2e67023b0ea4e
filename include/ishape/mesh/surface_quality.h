// include/ishape/mesh/surface_quality.h
#pragma once
#include <cstddef>
#include <optional>
#include <span>

#include "ishape/mesh/mesh_geometry.h"
#include "ishape/mesh/mesh_topology.h"

namespace ishape {

// Everything the quality bars (ALGORITHMS.md §5) judge about one surface, measured by the mesh
// checkers alone (nothing shared with the reconstruction).
struct SurfaceQuality {
  MeshTopology topology;
  std::size_t self_intersecting_pairs = 0;
  std::size_t uninterpolated = 0;             // input points on no face
  std::optional<GroundTruthComparison> truth; // with a ground-truth mesh
  bool closed_manifold() const {
    return topology.closed && topology.manifold && topology.consistently_oriented &&
           self_intersecting_pairs == 0 && topology.degenerate_faces == 0 &&
           topology.duplicate_faces == 0;
  }
};

SurfaceQuality surface_quality(const MeshData& mesh, std::span<const Point3> points,
                               const MeshData* truth, std::size_t samples = 100000);

}  // namespace ishape
