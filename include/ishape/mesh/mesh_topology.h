// include/ishape/mesh/mesh_topology.h
#pragma once
#include <cstddef>
#include <optional>

#include "ishape/io/read_mesh.h"

namespace ishape {

// Topology of any triangle mesh, from its face list alone (no bookkeeping shared with the
// reconstruction, so it can judge it).
struct MeshTopology {
  std::size_t vertices_used = 0;       // vertices referenced by a face
  std::size_t faces = 0;
  std::size_t degenerate_faces = 0;    // a repeated corner
  std::size_t duplicate_faces = 0;     // the same corner set as an earlier face
  std::size_t edges = 0;
  std::size_t boundary_edges = 0;      // one face
  std::size_t non_manifold_edges = 0;  // more than two faces
  std::size_t non_manifold_vertices = 0;  // faces around it form more than one fan
  std::size_t components = 0;          // connected through shared edges
  long long euler_characteristic = 0;  // V - E + F
  bool closed = false;                 // no boundary edge
  bool manifold = false;               // edge- and vertex-manifold
  bool consistently_oriented = false;  // every two-face edge used in opposite directions
  std::optional<long long> genus;      // Σ genus of the components, when closed, manifold, oriented
};

MeshTopology mesh_topology(const MeshData& mesh);

}  // namespace ishape
