#include "ishape/io/read_points.h"

#include "ishape/core/errors.h"
#include "ishape/io/read_mesh.h"

namespace ishape {

PointSet read_points(const std::string& path) {
  MeshData raw = read_mesh_file(path, false);
  int dim = 2;
  if (raw.has_z) {
    const double z0 = raw.vertices.front().z;
    for (const Point3& p : raw.vertices)
      if (p.z != z0) {
        dim = 3;
        break;
      }
  }
  PointSet set = canonicalize(std::move(raw.vertices), dim);
  if (set.points.size() < 3)
    throw InputError("only " + std::to_string(set.points.size()) +
                     " distinct point(s); at least 3 are needed");
  return set;
}

}  // namespace ishape
