#include "ishape/io/read_points.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <vector>

#include "ishape/core/errors.h"
#include "ishape/core/file_extension.h"

namespace ishape {

namespace {

std::string read_whole_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
  const bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) throw InputError(std::string("read error: ") + std::strerror(errno));
  return data;
}

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

// Parses one number at the front of `s`; on success advances `s` past it.
bool parse_double(std::string_view& s, double& out, std::size_t line) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range)
    throw InputError("line " + std::to_string(line) + ": coordinate out of range");
  if (ec != std::errc()) return false;
  if (ptr != last && !is_separator(*ptr) && *ptr != '#')
    return false;  // "1.5abc" is not a number
  if (!std::isfinite(out))
    throw InputError("line " + std::to_string(line) + ": coordinate is NaN or infinite");
  s.remove_prefix(ptr - s.data());
  return true;
}

// Splits a text line into numbers; stops at '#'. Returns false on a token that is not a number.
bool parse_numbers(std::string_view line, std::vector<double>& out, std::size_t line_no,
                   std::string& bad_token) {
  out.clear();
  for (;;) {
    while (!line.empty() && is_separator(line.front())) line.remove_prefix(1);
    if (line.empty() || line.front() == '#') return true;
    double v;
    if (!parse_double(line, v, line_no)) {
      std::size_t end = 0;
      while (end < line.size() && !is_separator(line[end])) ++end;
      bad_token = std::string(line.substr(0, std::min<std::size_t>(end, 40)));
      return false;
    }
    out.push_back(v);
  }
}

struct RawPoints {
  std::vector<Point3> points;
  bool has_z = false;
};

RawPoints read_ascii_table(const std::string& data) {
  RawPoints raw;
  std::vector<double> nums;
  std::string bad;
  std::size_t columns = 0;
  std::size_t line_no = 0;
  bool seen_data = false;
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    std::string_view line(data.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!parse_numbers(line, nums, line_no, bad))
      throw InputError("line " + std::to_string(line_no) + ": not a number: '" + bad + "'");
    if (nums.empty()) continue;
    if (!seen_data) {
      seen_data = true;
      // A lone integer count before the points (.pts files) is a header, not a point.
      if (nums.size() == 1 && nums[0] >= 0 && nums[0] == std::floor(nums[0])) continue;
    }
    if (columns == 0) {
      if (nums.size() < 2)
        throw InputError("line " + std::to_string(line_no) + ": expected 2 or 3 coordinates, found " +
                         std::to_string(nums.size()));
      columns = nums.size();
      raw.has_z = columns >= 3;
    } else if (nums.size() != columns) {
      throw InputError("line " + std::to_string(line_no) + ": expected " + std::to_string(columns) +
                       " columns as on the first point line, found " + std::to_string(nums.size()));
    }
    raw.points.push_back({nums[0], nums[1], raw.has_z ? nums[2] : 0.0});
  }
  return raw;
}

// ---- PLY ---------------------------------------------------------------------------------------

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type_of(std::string_view name, PlyType& t) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::i8},     {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},    {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16},  {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},   {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},   {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, ty] : names)
    if (n == name) {
      t = ty;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

double ply_decode(const unsigned char* p, PlyType t, bool big_endian) {
  unsigned char b[8];
  const std::size_t n = ply_size(t);
  std::memcpy(b, p, n);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
  switch (t) {
    case PlyType::i8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::u8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::i16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::u16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::i32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::u32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
    case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
  }
  return 0;
}

RawPoints read_ply(const std::string& data) {
  // Header: lines up to "end_header".
  std::size_t pos = 0;
  std::size_t line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= data.size()) return false;
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    line = std::string_view(data.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    return true;
  };
  auto words = [](std::string_view line) {
    std::vector<std::string_view> w;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) w.push_back(line.substr(i, j - i));
      i = j;
    }
    return w;
  };

  std::string_view line;
  if (!next_line(line) || line != "ply") throw InputError("not a PLY file (no 'ply' magic)");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (next_line(line)) {
    auto w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    const std::string where = "PLY header line " + std::to_string(line_no);
    if (w[0] == "format") {
      if (w.size() < 2) throw InputError(where + ": malformed format line");
      format = std::string(w[1]);
    } else if (w[0] == "element") {
      if (w.size() != 3) throw InputError(where + ": malformed element line");
      PlyElement e;
      e.name = std::string(w[1]);
      auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size())
        throw InputError(where + ": bad element count");
      elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (elements.empty()) throw InputError(where + ": property before any element");
      PlyProperty prop;
      if (w.size() == 5 && w[1] == "list") {
        prop.is_list = true;
        if (!ply_type_of(w[2], prop.count_type) || !ply_type_of(w[3], prop.type))
          throw InputError(where + ": unknown property type");
        prop.name = std::string(w[4]);
      } else if (w.size() == 3) {
        if (!ply_type_of(w[1], prop.type)) throw InputError(where + ": unknown property type");
        prop.name = std::string(w[2]);
      } else {
        throw InputError(where + ": malformed property line");
      }
      elements.back().props.push_back(std::move(prop));
    } else {
      throw InputError(where + ": unknown keyword '" + std::string(w[0]) + "'");
    }
  }
  if (!ended) throw InputError("PLY header has no end_header");
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!ascii && !big && format != "binary_little_endian")
    throw InputError("unknown PLY format '" + format + "'");

  RawPoints raw;
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(data.data());
  std::vector<double> nums;
  std::string bad;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    int ix = -1, iy = -1, iz = -1;
    if (is_vertex) {
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        if (e.props[k].is_list) continue;
        if (e.props[k].name == "x") ix = int(k);
        if (e.props[k].name == "y") iy = int(k);
        if (e.props[k].name == "z") iz = int(k);
      }
      if (ix < 0 || iy < 0) throw InputError("PLY vertex element has no x or y property");
      raw.has_z = iz >= 0;
      raw.points.reserve(e.count);
    }
    for (std::uint64_t r = 0; r < e.count; ++r) {
      double xyz[3] = {0, 0, 0};
      if (ascii) {
        std::string_view l;
        do {
          if (!next_line(l))
            throw InputError("PLY data ends early: " + e.name + " " + std::to_string(r) + " of " +
                             std::to_string(e.count) + " missing");
          if (!parse_numbers(l, nums, line_no, bad))
            throw InputError("line " + std::to_string(line_no) + ": not a number: '" + bad + "'");
        } while (nums.empty());
        std::size_t at = 0;
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          if (at >= nums.size())
            throw InputError("line " + std::to_string(line_no) + ": too few values");
          if (e.props[k].is_list) {
            at += 1 + std::size_t(nums[at]);
            continue;
          }
          if (int(k) == ix) xyz[0] = nums[at];
          if (int(k) == iy) xyz[1] = nums[at];
          if (int(k) == iz) xyz[2] = nums[at];
          ++at;
        }
      } else {
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& p = e.props[k];
          auto need = [&](std::size_t n) {
            if (pos + n > data.size())
              throw InputError("truncated binary PLY: " + e.name + " " + std::to_string(r) +
                               " of " + std::to_string(e.count) + " is cut off");
          };
          if (p.is_list) {
            need(ply_size(p.count_type));
            const double n = ply_decode(bytes + pos, p.count_type, big);
            pos += ply_size(p.count_type);
            if (n < 0) throw InputError("binary PLY: negative list length");
            need(std::size_t(n) * ply_size(p.type));
            pos += std::size_t(n) * ply_size(p.type);
            continue;
          }
          need(ply_size(p.type));
          const double v = ply_decode(bytes + pos, p.type, big);
          pos += ply_size(p.type);
          if (int(k) == ix) xyz[0] = v;
          if (int(k) == iy) xyz[1] = v;
          if (int(k) == iz) xyz[2] = v;
        }
      }
      if (is_vertex) {
        for (double v : xyz)
          if (!std::isfinite(v))
            throw InputError("vertex " + std::to_string(r) + ": coordinate is NaN or infinite");
        raw.points.push_back({xyz[0], xyz[1], xyz[2]});
      }
    }
    if (is_vertex) break;  // nothing after the vertices is needed
  }
  return raw;
}

// ---- OFF ---------------------------------------------------------------------------------------

RawPoints read_off(const std::string& data) {
  std::size_t pos = 0;
  std::size_t line_no = 0;
  std::vector<double> nums;
  std::string bad;
  // Header keyword, possibly followed by the counts on the same line.
  std::string_view first;
  auto next_line = [&](std::string_view& line) {
    if (pos >= data.size()) return false;
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    line = std::string_view(data.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    return true;
  };
  do {
    if (!next_line(first)) throw InputError("empty OFF file");
    while (!first.empty() && is_separator(first.front())) first.remove_prefix(1);
  } while (first.empty() || first.front() == '#');
  std::size_t k = 0;
  while (k < first.size() && std::isalpha(static_cast<unsigned char>(first[k]))) ++k;
  const std::string_view keyword = first.substr(0, k);
  if (keyword != "OFF" && keyword != "COFF" && keyword != "NOFF" && keyword != "CNOFF")
    throw InputError("not an OFF file (no OFF header)");
  const bool extra_normals = keyword.find('N') != std::string_view::npos;
  std::string_view rest = first.substr(k);
  if (!parse_numbers(rest, nums, line_no, bad))
    throw InputError("line " + std::to_string(line_no) + ": not a number: '" + bad + "'");
  while (nums.empty()) {
    std::string_view l;
    if (!next_line(l)) throw InputError("OFF file has no vertex count");
    if (!parse_numbers(l, nums, line_no, bad))
      throw InputError("line " + std::to_string(line_no) + ": not a number: '" + bad + "'");
  }
  if (nums[0] < 0 || nums[0] != std::floor(nums[0]))
    throw InputError("line " + std::to_string(line_no) + ": bad vertex count");
  const std::uint64_t count = std::uint64_t(nums[0]);
  RawPoints raw;
  raw.has_z = true;
  raw.points.reserve(count);
  while (raw.points.size() < count) {
    std::string_view l;
    if (!next_line(l))
      throw InputError("OFF file ends after " + std::to_string(raw.points.size()) + " of " +
                       std::to_string(count) + " vertices");
    if (!parse_numbers(l, nums, line_no, bad))
      throw InputError("line " + std::to_string(line_no) + ": not a number: '" + bad + "'");
    if (nums.empty()) continue;
    if (nums.size() < 3 || (extra_normals && nums.size() < 6))
      throw InputError("line " + std::to_string(line_no) + ": vertex needs 3 coordinates");
    raw.points.push_back({nums[0], nums[1], nums[2]});
  }
  return raw;
}

}  // namespace

PointSet read_points(const std::string& path) {
  const std::string ext = lower_extension(path);
  const bool table = ext == ".xy" || ext == ".xyz" || ext == ".pts" || ext == ".txt";
  if (!table && ext != ".ply" && ext != ".off")
    throw InputError("unknown point file extension '" + ext +
                     "' (expected .xy .xyz .pts .txt .ply .off)");
  const std::string data = read_whole_file(path);
  if (data.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError("file is empty");
  RawPoints raw = table ? read_ascii_table(data) : ext == ".ply" ? read_ply(data) : read_off(data);
  if (raw.points.empty()) throw InputError("no points in file");
  int dim = 2;
  if (raw.has_z) {
    const double z0 = raw.points.front().z;
    for (const Point3& p : raw.points)
      if (p.z != z0) {
        dim = 3;
        break;
      }
  }
  PointSet set = canonicalize(std::move(raw.points), dim);
  if (set.points.size() < 3)
    throw InputError("only " + std::to_string(set.points.size()) +
                     " distinct point(s); at least 3 are needed");
  return set;
}

}  // namespace ishape
