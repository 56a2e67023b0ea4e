#include "ishape/io/write_mesh.h"

#include <bit>
#include <cstring>

#include "ishape/core/atomic_file.h"
#include "ishape/core/errors.h"
#include "ishape/core/file_extension.h"
#include "ishape/io/write_polygon.h"

namespace ishape {

namespace {
template <class T>
void put(std::string& out, T v) {  // little endian (the only byte order we build for)
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

void flush_if_large(AtomicFile& f, std::string& buf) {
  if (buf.size() > (1u << 22)) {
    f.write(buf);
    buf.clear();
  }
}

void append_xyz(std::string& out, const Point3& p) {
  out += format_double(p.x);
  out += ' ';
  out += format_double(p.y);
  out += ' ';
  out += format_double(p.z);
}
}  // namespace

void write_mesh(const std::string& path, const PointSet& points, const MeshOutput& m) {
  write_mesh(path, stream_of(points.points), m);
}

void write_mesh(const std::string& path, const PointStream& points, const MeshOutput& m) {
  static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes little endian");
  const std::string ext = lower_extension(path);
  if (ext != ".ply" && ext != ".off" && ext != ".obj")
    throw InputError(path + ": unknown mesh extension '" + ext + "' (expected .ply .off .obj)");
  AtomicFile f(path);
  std::string out;
  // Every vertex in id order, from one pass.
  auto each_vertex = [&](auto&& put_vertex) {
    points.for_each_block([&](VertexId first, std::span<const Point3> block) {
      for (std::size_t k = 0; k < block.size(); ++k) {
        put_vertex(first + VertexId(k), block[k]);
        flush_if_large(f, out);
      }
    });
  };
  if (ext == ".ply") {
    out += "ply\nformat binary_little_endian 1.0\ncomment ishape\nelement vertex " +
           std::to_string(points.count) + "\nproperty double x\nproperty double y\nproperty double z\n";
    const bool vprop = !m.vertex_property.empty(), fprop = !m.face_property.empty();
    if (vprop) out += "property uint " + m.vertex_property + "\n";
    out += "element face " + std::to_string(m.faces.size()) +
           "\nproperty list uchar int vertex_indices\n";
    if (fprop) out += "property uchar " + m.face_property + "\n";
    out += "end_header\n";
    each_vertex([&](VertexId v, const Point3& p) {
      put(out, p.x), put(out, p.y), put(out, p.z);
      if (vprop) put(out, std::uint32_t(m.vertex_values[v]));
    });
    for (std::size_t k = 0; k < m.faces.size(); ++k) {
      put(out, std::uint8_t(3));
      for (VertexId v : m.faces[k]) put(out, std::int32_t(v));
      if (fprop) put(out, m.face_values[k]);
      flush_if_large(f, out);
    }
  } else if (ext == ".off") {
    out += "OFF\n" + std::to_string(points.count) + ' ' + std::to_string(m.faces.size()) + " 0\n";
    each_vertex([&](VertexId, const Point3& p) {
      append_xyz(out, p);
      out += '\n';
    });
    for (const auto& t : m.faces) {
      out += "3 " + std::to_string(t[0]) + ' ' + std::to_string(t[1]) + ' ' + std::to_string(t[2]) + '\n';
      flush_if_large(f, out);
    }
  } else {
    out += "# ishape\n";
    each_vertex([&](VertexId, const Point3& p) {
      out += "v ";
      append_xyz(out, p);
      out += '\n';
    });
    for (const auto& t : m.faces) {
      out += "f " + std::to_string(t[0] + 1) + ' ' + std::to_string(t[1] + 1) + ' ' +
             std::to_string(t[2] + 1) + '\n';
      flush_if_large(f, out);
    }
  }
  f.write(out);
  f.commit();
}

void write_points(const std::string& path, const std::vector<Point3>& points) {
  const std::string ext = lower_extension(path);
  if (ext != ".xyz" && ext != ".ply")
    throw InputError(path + ": unknown point file extension '" + ext + "' (expected .xyz .ply)");
  AtomicFile f(path);
  std::string out;
  if (ext == ".ply") {
    out += "ply\nformat binary_little_endian 1.0\ncomment ishape\nelement vertex " +
           std::to_string(points.size()) +
           "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
    for (const Point3& p : points) {
      put(out, p.x), put(out, p.y), put(out, p.z);
      flush_if_large(f, out);
    }
  } else {
    for (const Point3& p : points) {
      append_xyz(out, p);
      out += '\n';
      flush_if_large(f, out);
    }
  }
  f.write(out);
  f.commit();
}

}  // namespace ishape
