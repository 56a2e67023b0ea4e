// Readers for point and mesh files. Everything is streamed through one block reader (4 MiB
// blocks): binary PLY records are decoded straight from the block, with no per-point allocation.
#include "ishape/io/read_mesh.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>

#include "ishape/core/errors.h"
#include "ishape/core/file_extension.h"

namespace ishape {

namespace {

// A file read in large blocks, as lines (text) or as raw bytes (binary PLY bodies).
class BlockReader {
 public:
  explicit BlockReader(const std::string& path) : file_(std::fopen(path.c_str(), "rb"), &std::fclose) {
    if (!file_) throw InputError(std::string("cannot open: ") + std::strerror(errno));
    // Blocks of 4 MiB, or the whole file when smaller (a small file then costs no big buffer).
    if (std::fseek(file_.get(), 0, SEEK_END) == 0) {
      const long size = std::ftell(file_.get());
      if (size >= 0) block_ = std::min<std::size_t>(kBlock, std::size_t(size) + 1);
      std::rewind(file_.get());
    }
    buf_.resize(block_);
  }

  // The next line without its end-of-line characters; false at the end of the file.
  bool next_line(std::string_view& line) {
    for (;;) {
      const char* begin = buf_.data() + pos_;
      const void* nl = std::memchr(begin, '\n', end_ - pos_);
      if (nl) {
        std::size_t len = static_cast<const char*>(nl) - begin;
        line = std::string_view(begin, len);
        pos_ += len + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        ++line_no_;
        return true;
      }
      if (eof_) {
        if (pos_ == end_) return false;
        line = std::string_view(begin, end_ - pos_);
        pos_ = end_;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        ++line_no_;
        return true;
      }
      fill();
    }
  }

  // Pointer to the next n bytes, or nullptr if the file ends first.
  const unsigned char* take(std::size_t n) {
    while (end_ - pos_ < n) {
      if (eof_) return nullptr;
      fill();
    }
    const unsigned char* p = reinterpret_cast<const unsigned char*>(buf_.data() + pos_);
    pos_ += n;
    return p;
  }

  std::size_t line_no() const { return line_no_; }
 private:
  static constexpr std::size_t kBlock = std::size_t(4) << 20;
  void fill() {  // keep the unread tail, then read more behind it
    const std::size_t rest = end_ - pos_;
    if (rest + block_ > buf_.size()) buf_.resize(rest + block_);
    std::memmove(buf_.data(), buf_.data() + pos_, rest);
    pos_ = 0;
    end_ = rest;
    const std::size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, file_.get());
    if (got == 0) {
      if (std::ferror(file_.get())) throw InputError(std::string("read error: ") + std::strerror(errno));
      eof_ = true;
    }
    end_ += got;
  }

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::size_t block_ = kBlock;
  std::string buf_;
  std::size_t pos_ = 0, end_ = 0, line_no_ = 0;
  bool eof_ = false;
};

std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

// Parses one number at the front of `s`; on success advances `s` past it.
bool parse_double(std::string_view& s, double& out, std::size_t line) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range) throw InputError(at_line(line) + "coordinate out of range");
  if (ec != std::errc()) return false;
  if (ptr != last && !is_separator(*ptr) && *ptr != '#') return false;  // "1.5abc"
  if (!std::isfinite(out)) throw InputError(at_line(line) + "coordinate is NaN or infinite");
  s.remove_prefix(ptr - s.data());
  return true;
}

// The numbers of a text line up to a '#'; throws on a token that is not a number.
void parse_numbers(std::string_view line, std::vector<double>& out, std::size_t line_no) {
  out.clear();
  for (;;) {
    while (!line.empty() && is_separator(line.front())) line.remove_prefix(1);
    if (line.empty() || line.front() == '#') return;
    double v;
    if (!parse_double(line, v, line_no)) {
      std::size_t end = 0;
      while (end < line.size() && !is_separator(line[end])) ++end;
      throw InputError(at_line(line_no) + "not a number: '" +
                       std::string(line.substr(0, std::min<std::size_t>(end, 40))) + "'");
    }
    out.push_back(v);
  }
}

// Where a reader puts the vertices: into a vector (read_mesh_file) or, block by block, into a
// sink (stream_point_file), so a streamed file never has all its points in memory.
class VertexOut {
 public:
  VertexOut(std::vector<Point3>* all, const PointBlockSink* sink) : all_(all), sink_(sink) {
    if (sink_) buf_.reserve(kBlock);
  }
  void reserve(std::uint64_t n) {
    if (all_) all_->reserve(std::size_t(n));
  }
  void add(const Point3& p) {
    ++count_;
    if (all_) {
      all_->push_back(p);
      return;
    }
    buf_.push_back(p);
    if (buf_.size() == kBlock) flush();
  }
  std::uint64_t count() const { return count_; }
  void flush() {
    if (sink_ && !buf_.empty()) (*sink_)(std::span<const Point3>(buf_));
    buf_.clear();
  }

 private:
  static constexpr std::size_t kBlock = 1 << 16;
  std::vector<Point3>* all_;
  const PointBlockSink* sink_;
  std::vector<Point3> buf_;
  std::uint64_t count_ = 0;
};

// Adds a polygon's fan triangulation, checking its indices.
void add_polygon(MeshData& m, const VertexOut& out, const std::vector<std::int64_t>& corners, std::size_t line) {
  if (corners.size() < 3) throw InputError(at_line(line) + "face with fewer than 3 corners");
  for (std::int64_t c : corners)
    if (c < 0 || std::uint64_t(c) >= out.count())
      throw InputError(at_line(line) + "face index " + std::to_string(c) + " out of range");
  if (corners.size() > 3) ++m.polygons_split;
  for (std::size_t k = 1; k + 1 < corners.size(); ++k)
    m.triangles.push_back({VertexId(corners[0]), VertexId(corners[k]), VertexId(corners[k + 1])});
}

// ---- text columns -----------------------------------------------------------------------------

void read_table(BlockReader& in, MeshData& m, VertexOut& out) {
  std::vector<double> nums;
  std::size_t columns = 0;
  bool seen_data = false;
  std::string_view line;
  while (in.next_line(line)) {
    parse_numbers(line, nums, in.line_no());
    if (nums.empty()) continue;
    if (!seen_data) {
      seen_data = true;
      // A lone integer count before the points (.pts files) is a header, not a point.
      if (nums.size() == 1 && nums[0] >= 0 && nums[0] == std::floor(nums[0])) continue;
    }
    if (columns == 0) {
      if (nums.size() < 2)
        throw InputError(at_line(in.line_no()) + "expected 2 or 3 coordinates, found " +
                         std::to_string(nums.size()));
      columns = nums.size();
      m.has_z = columns >= 3;
    } else if (nums.size() != columns) {
      throw InputError(at_line(in.line_no()) + "expected " + std::to_string(columns) +
                       " columns as on the first point line, found " + std::to_string(nums.size()));
    }
    out.add({nums[0], nums[1], m.has_z ? nums[2] : 0.0});
  }
}

// ---- PLY --------------------------------------------------------------------------------------

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type_of(std::string_view name, PlyType& t) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, ty] : names)
    if (n == name) return t = ty, true;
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

std::vector<std::string_view> words_of(std::string_view line) {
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
}

void read_ply(BlockReader& in, MeshData& m, VertexOut& out, bool want_faces) {
  std::string_view line;
  if (!in.next_line(line) || line != "ply") throw InputError("not a PLY file (no 'ply' magic)");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (in.next_line(line)) {
    auto w = words_of(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    const std::string where = "PLY header line " + std::to_string(in.line_no());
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

  std::vector<double> nums;
  std::vector<std::int64_t> corners;
  bool vertices_done = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face" && want_faces;
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const auto& p = e.props[k];
      if (!p.is_list && p.name == "x") ix = int(k);
      if (!p.is_list && p.name == "y") iy = int(k);
      if (!p.is_list && p.name == "z") iz = int(k);
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) iface = int(k);
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0) throw InputError("PLY vertex element has no x or y property");
      m.has_z = iz >= 0;
      out.reserve(e.count);
    }
    if (is_face && iface < 0) throw InputError("PLY face element has no vertex_indices list");
    if (is_face) m.triangles.reserve(e.count);
    auto cut = [&](std::uint64_t r) {
      return InputError((ascii ? "PLY data ends early: " : "truncated binary PLY: ") + e.name + " " +
                        std::to_string(r) + " of " + std::to_string(e.count) + " is cut off");
    };
    // Fixed-size records (no lists) are decoded straight from the block by offset.
    bool fixed = !ascii;
    std::size_t record = 0;
    std::vector<std::size_t> offset(e.props.size());
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      if (e.props[k].is_list) fixed = false;
      offset[k] = record;
      record += ply_size(e.props[k].type);
    }
    for (std::uint64_t r = 0; r < e.count; ++r) {
      double xyz[3] = {0, 0, 0};
      corners.clear();
      if (ascii) {
        std::string_view l;
        do {
          if (!in.next_line(l)) throw cut(r);
          parse_numbers(l, nums, in.line_no());
        } while (nums.empty());
        std::size_t at = 0;
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          if (at >= nums.size()) throw InputError(at_line(in.line_no()) + "too few values");
          if (e.props[k].is_list) {
            const std::size_t n = std::size_t(nums[at]);
            if (at + 1 + n > nums.size()) throw InputError(at_line(in.line_no()) + "too few values");
            if (int(k) == iface)
              for (std::size_t q = 0; q < n; ++q) corners.push_back(std::int64_t(nums[at + 1 + q]));
            at += 1 + n;
            continue;
          }
          if (int(k) == ix) xyz[0] = nums[at];
          if (int(k) == iy) xyz[1] = nums[at];
          if (int(k) == iz) xyz[2] = nums[at];
          ++at;
        }
      } else if (fixed) {
        const unsigned char* p = in.take(record);
        if (!p) throw cut(r);
        if (ix >= 0) xyz[0] = ply_decode(p + offset[ix], e.props[ix].type, big);
        if (iy >= 0) xyz[1] = ply_decode(p + offset[iy], e.props[iy].type, big);
        if (iz >= 0) xyz[2] = ply_decode(p + offset[iz], e.props[iz].type, big);
      } else {
        for (std::size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& p = e.props[k];
          if (p.is_list) {
            const unsigned char* c = in.take(ply_size(p.count_type));
            if (!c) throw cut(r);
            const double n = ply_decode(c, p.count_type, big);
            if (n < 0) throw InputError("binary PLY: negative list length");
            for (std::size_t q = 0; q < std::size_t(n); ++q) {
              const unsigned char* x = in.take(ply_size(p.type));
              if (!x) throw cut(r);
              if (int(k) == iface) corners.push_back(std::int64_t(ply_decode(x, p.type, big)));
            }
            continue;
          }
          const unsigned char* x = in.take(ply_size(p.type));
          if (!x) throw cut(r);
          const double v = ply_decode(x, p.type, big);
          if (int(k) == ix) xyz[0] = v;
          if (int(k) == iy) xyz[1] = v;
          if (int(k) == iz) xyz[2] = v;
        }
      }
      if (is_vertex) {
        for (double v : xyz)
          if (!std::isfinite(v))
            throw InputError("vertex " + std::to_string(r) + ": coordinate is NaN or infinite");
        out.add({xyz[0], xyz[1], xyz[2]});
      } else if (is_face) {
        add_polygon(m, out, corners, in.line_no());
      }
    }
    if (is_vertex) vertices_done = true;
    if (vertices_done && !want_faces) break;  // nothing after the vertices is needed
  }
}

// ---- OFF --------------------------------------------------------------------------------------

void read_off(BlockReader& in, MeshData& m, VertexOut& out, bool want_faces) {
  std::vector<double> nums;
  std::string_view first;
  do {
    if (!in.next_line(first)) throw InputError("empty OFF file");
    while (!first.empty() && is_separator(first.front())) first.remove_prefix(1);
  } while (first.empty() || first.front() == '#');
  std::size_t k = 0;
  while (k < first.size() && std::isalpha(static_cast<unsigned char>(first[k]))) ++k;
  const std::string_view keyword = first.substr(0, k);
  if (keyword != "OFF" && keyword != "COFF" && keyword != "NOFF" && keyword != "CNOFF")
    throw InputError("not an OFF file (no OFF header)");
  parse_numbers(first.substr(k), nums, in.line_no());
  std::string_view l;
  while (nums.empty()) {
    if (!in.next_line(l)) throw InputError("OFF file has no vertex count");
    parse_numbers(l, nums, in.line_no());
  }
  if (nums[0] < 0 || nums[0] != std::floor(nums[0]) || (nums.size() > 1 && nums[1] < 0))
    throw InputError(at_line(in.line_no()) + "bad vertex or face count");
  const std::uint64_t count = std::uint64_t(nums[0]);
  const std::uint64_t faces = nums.size() > 1 ? std::uint64_t(nums[1]) : 0;
  m.has_z = true;
  out.reserve(count);
  while (out.count() < count) {
    if (!in.next_line(l))
      throw InputError("OFF file ends after " + std::to_string(out.count()) + " of " +
                       std::to_string(count) + " vertices");
    parse_numbers(l, nums, in.line_no());
    if (nums.empty()) continue;
    if (nums.size() < 3) throw InputError(at_line(in.line_no()) + "vertex needs 3 coordinates");
    out.add({nums[0], nums[1], nums[2]});
  }
  if (!want_faces) return;
  std::vector<std::int64_t> corners;
  for (std::uint64_t f = 0; f < faces;) {
    if (!in.next_line(l))
      throw InputError("OFF file ends after " + std::to_string(f) + " of " + std::to_string(faces) +
                       " faces");
    parse_numbers(l, nums, in.line_no());
    if (nums.empty()) continue;
    const std::size_t n = std::size_t(nums[0]);
    if (nums.size() < 1 + n) throw InputError(at_line(in.line_no()) + "face lists too few indices");
    corners.assign(nums.begin() + 1, nums.begin() + 1 + std::ptrdiff_t(n));
    add_polygon(m, out, corners, in.line_no());
    ++f;
  }
}

// ---- OBJ --------------------------------------------------------------------------------------

void read_obj(BlockReader& in, MeshData& m, VertexOut& out, bool want_faces) {
  std::vector<double> nums;
  std::vector<std::int64_t> corners;
  std::string_view l;
  m.has_z = true;
  while (in.next_line(l)) {
    while (!l.empty() && is_separator(l.front())) l.remove_prefix(1);
    if (l.size() > 2 && l[0] == 'v' && (l[1] == ' ' || l[1] == '\t')) {
      parse_numbers(l.substr(2), nums, in.line_no());
      if (nums.size() < 3) throw InputError(at_line(in.line_no()) + "vertex needs 3 coordinates");
      out.add({nums[0], nums[1], nums[2]});
    } else if (want_faces && l.size() > 2 && l[0] == 'f' && (l[1] == ' ' || l[1] == '\t')) {
      corners.clear();
      for (auto w : words_of(l.substr(2))) {
        std::int64_t idx = 0;
        auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), idx);  // "i/t/n": take i
        if (ec != std::errc() || idx == 0)
          throw InputError(at_line(in.line_no()) + "bad face index '" + std::string(w) + "'");
        corners.push_back(idx > 0 ? idx - 1 : std::int64_t(out.count()) + idx);
      }
      add_polygon(m, out, corners, in.line_no());
    }
  }
}

// LAS 1.0–1.4 (ASPRS), uncompressed, point data formats 0–10: the public header for the record
// layout, scale and offset; every record starts with X, Y, Z as 32-bit integers.
void read_las(BlockReader& in, MeshData& m, VertexOut& out) {
  auto u16 = [](const unsigned char* p) { return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8; };
  auto u32 = [](const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
  };
  auto f64 = [](const unsigned char* p) {
    std::uint64_t bits = 0;
    for (int i = 7; i >= 0; --i) bits = bits << 8 | p[i];
    return std::bit_cast<double>(bits);
  };
  constexpr std::size_t kBase = 227;  // header fields every version has
  const unsigned char* h = in.take(kBase);
  if (!h) throw InputError("not a LAS file: shorter than a LAS header");
  if (std::memcmp(h, "LASF", 4) != 0) throw InputError("not a LAS file: no 'LASF' signature");
  const int major = h[24], minor = h[25];
  if (major != 1 || minor > 4)
    throw InputError("LAS version " + std::to_string(major) + "." + std::to_string(minor) +
                     " is not supported (1.0 to 1.4)");
  const std::uint32_t header_size = u16(h + 94), data_offset = u32(h + 96);
  const int format_byte = h[104];
  const std::uint32_t record_length = u16(h + 105);
  std::uint64_t count = u32(h + 107);
  double scale[3], offset[3];
  for (int i = 0; i < 3; ++i) scale[i] = f64(h + 131 + 8 * i), offset[i] = f64(h + 155 + 8 * i);
  if (format_byte & 0xc0)
    throw InputError("compressed LAS (LAZ, point format byte " + std::to_string(format_byte) +
                     ") is not supported: decompress it first (e.g. laszip)");
  const int format = format_byte;
  static constexpr std::uint32_t kMinRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  if (format > 10) throw InputError("LAS point data format " + std::to_string(format) + " is not supported (0 to 10)");
  if (record_length < kMinRecord[format])
    throw InputError("LAS point record length " + std::to_string(record_length) +
                     " is shorter than format " + std::to_string(format) + " needs (" +
                     std::to_string(kMinRecord[format]) + ")");
  if (header_size < kBase || data_offset < header_size)
    throw InputError("LAS header size " + std::to_string(header_size) + " or point data offset " +
                     std::to_string(data_offset) + " is invalid");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(scale[i]) || scale[i] == 0 || !std::isfinite(offset[i]))
      throw InputError("LAS scale or offset is zero, NaN or infinite");
  std::size_t consumed = kBase;
  if (minor >= 4 && header_size >= 255) {  // 1.4: the 64-bit count (the legacy one may be 0)
    const unsigned char* ext = in.take(255 - kBase);
    if (!ext) throw InputError("LAS header truncated");
    consumed = 255;
    std::uint64_t wide = 0;
    for (int i = 7; i >= 0; --i) wide = wide << 8 | ext[247 - kBase + i];
    if (count == 0 || wide > count) count = wide;
  }
  if (!in.take(data_offset - consumed)) throw InputError("LAS file ends before its point data");
  m.has_z = true;
  out.reserve(std::min<std::uint64_t>(count, 1u << 26));
  for (std::uint64_t k = 0; k < count; ++k) {
    const unsigned char* p = in.take(record_length);
    if (!p)
      throw InputError("truncated: " + std::to_string(k) + " of " + std::to_string(count) +
                       " LAS point records");
    const auto coord = [&](int i) {
      return double(std::int32_t(u32(p + 4 * i))) * scale[i] + offset[i];
    };
    out.add({coord(0), coord(1), coord(2)});
  }
}

// Reads by extension into `m` (has_z, triangles) and `out` (the vertices); returns the reader's
// last line number (0: the file was empty).
std::size_t read_by_extension(const std::string& path, bool want_faces, MeshData& m, VertexOut& out) {
  const std::string ext = lower_extension(path);
  const bool table = ext == ".xy" || ext == ".xyz" || ext == ".pts" || ext == ".txt";
  const bool points_only = table || ext == ".las";
  if (!(points_only && !want_faces) && ext != ".ply" && ext != ".off" && ext != ".obj")
    throw InputError("unknown " + std::string(want_faces ? "mesh" : "point") + " file extension '" +
                     ext + (want_faces ? "' (expected .ply .off .obj)"
                                       : "' (expected .xy .xyz .pts .txt .las .ply .off .obj)"));
  BlockReader reader(path);
  if (table) read_table(reader, m, out);
  else if (ext == ".las") read_las(reader, m, out);
  else if (ext == ".ply") read_ply(reader, m, out, want_faces);
  else if (ext == ".off") read_off(reader, m, out, want_faces);
  else read_obj(reader, m, out, want_faces);
  out.flush();
  if (out.count() == 0) throw InputError(reader.line_no() == 0 ? "file is empty" : "no points in file");
  return reader.line_no();
}
}  // namespace

MeshData read_mesh_file(const std::string& path, bool want_faces) {
  MeshData m;
  VertexOut out(&m.vertices, nullptr);
  read_by_extension(path, want_faces, m, out);
  return m;
}

PointStreamInfo stream_point_file(const std::string& path, const PointBlockSink& sink) {
  MeshData m;
  VertexOut out(nullptr, &sink);
  read_by_extension(path, false, m, out);
  return {out.count(), m.has_z};
}

}  // namespace ishape
