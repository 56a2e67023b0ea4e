#include "ishape/io/write_polygon.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "ishape/core/atomic_file.h"

namespace ishape {

std::string format_double(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip
  (void)ec;
  return std::string(buf, end);
}

namespace {
void append_vertices(std::string& out, const PointSet& points) {
  for (const Point3& p : points.points) {
    out += "v ";
    out += format_double(p.x);
    out += ' ';
    out += format_double(p.y);
    out += ' ';
    out += format_double(p.z);
    out += '\n';
  }
}

void flush_if_large(AtomicFile& f, std::string& buf) {
  if (buf.size() > (1u << 20)) {
    f.write(buf);
    buf.clear();
  }
}
}  // namespace

void write_polygon_obj(const std::string& path, const PointSet& points,
                       const std::vector<VertexId>& polygon) {
  AtomicFile f(path);
  std::string out = "# ishape: intrinsic shape, one closed polygon through " +
                    std::to_string(polygon.size()) + " of " +
                    std::to_string(points.points.size()) + " points\n";
  append_vertices(out, points);
  out += "l";
  for (VertexId v : polygon) {
    out += ' ';
    out += std::to_string(v + 1);
    flush_if_large(f, out);
  }
  if (!polygon.empty()) out += ' ' + std::to_string(polygon.front() + 1);
  out += '\n';
  f.write(out);
  f.commit();
}

void write_polygon_xy(const std::string& path, const PointSet& points,
                      const std::vector<VertexId>& polygon) {
  AtomicFile f(path);
  std::string out;
  for (VertexId v : polygon) {
    out += format_double(points.points[v].x);
    out += ' ';
    out += format_double(points.points[v].y);
    out += '\n';
    flush_if_large(f, out);
  }
  f.write(out);
  f.commit();
}

void write_edges_obj(const std::string& path, const PointSet& points,
                     const std::vector<std::array<VertexId, 2>>& edges) {
  AtomicFile f(path);
  std::string out = "# ishape: " + std::to_string(edges.size()) + " edges\n";
  append_vertices(out, points);
  for (const auto& [a, b] : edges) {
    out += "l " + std::to_string(a + 1) + ' ' + std::to_string(b + 1) + '\n';
    flush_if_large(f, out);
  }
  f.write(out);
  f.commit();
}

void write_svg(const std::string& path, const PointSet& points, const SvgLayers& layers) {
  const auto& P = points.points;
  double x0 = P[0].x, x1 = P[0].x, y0 = P[0].y, y1 = P[0].y;
  for (const Point3& p : P) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const double extent = std::max({x1 - x0, y1 - y0, 1e-300});
  const double size = 800, margin = 20;
  const double scale = (size - 2 * margin) / extent;
  const double width = (x1 - x0) * scale + 2 * margin, height = (y1 - y0) * scale + 2 * margin;
  // Dot size from the spacing of a curve sample (about 3 extents / n), clamped for legibility.
  const double radius = std::clamp(0.4 * 3 * (size - 2 * margin) / double(P.size()), 0.5, 3.5);
  auto px = [&](VertexId v) { return format_double(std::round(((P[v].x - x0) * scale + margin) * 100) / 100); };
  auto py = [&](VertexId v) { return format_double(std::round(((y1 - P[v].y) * scale + margin) * 100) / 100); };

  AtomicFile f(path);
  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + format_double(std::ceil(width)) +
         "\" height=\"" + format_double(std::ceil(height)) + "\" viewBox=\"0 0 " +
         format_double(std::ceil(width)) + ' ' + format_double(std::ceil(height)) + "\">\n";
  if (!layers.title.empty()) out += "<title>" + layers.title + "</title>\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!layers.polygon.empty()) {
    out += "<polygon fill=\"#dbe8f6\" stroke=\"#1f4e8c\" stroke-width=\"1.5\" stroke-linejoin=\"round\" points=\"";
    for (VertexId v : layers.polygon) {
      out += px(v) + ',' + py(v) + ' ';
      flush_if_large(f, out);
    }
    out += "\"/>\n";
  }
  if (!layers.edges.empty()) {
    out += "<g stroke=\"#e07b00\" stroke-width=\"0.8\" stroke-opacity=\"0.8\">\n";
    for (const auto& [a, b] : layers.edges) {
      out += "<line x1=\"" + px(a) + "\" y1=\"" + py(a) + "\" x2=\"" + px(b) + "\" y2=\"" + py(b) + "\"/>\n";
      flush_if_large(f, out);
    }
    out += "</g>\n";
  }
  const std::string r = format_double(std::round(radius * 100) / 100);
  out += "<g fill=\"#222\">\n";
  for (VertexId v = 0; v < P.size(); ++v) {
    out += "<circle cx=\"" + px(v) + "\" cy=\"" + py(v) + "\" r=\"" + r + "\"/>\n";
    flush_if_large(f, out);
  }
  out += "</g>\n";
  if (!layers.highlighted.empty()) {
    out += "<g fill=\"#d00\">\n";
    const std::string R = format_double(std::round(radius * 200) / 100);
    for (VertexId v : layers.highlighted)
      out += "<circle cx=\"" + px(v) + "\" cy=\"" + py(v) + "\" r=\"" + R + "\"/>\n";
    out += "</g>\n";
  }
  out += "</svg>\n";
  f.write(out);
  f.commit();
}

}  // namespace ishape
