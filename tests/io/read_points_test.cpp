#include "ishape/io/read_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <cstring>
#include <array>
#include <fstream>
#include <tuple>
#include <vector>

#include "ishape/core/errors.h"
#include "ishape/synth/curves2d.h"
#include "test_paths.h"

namespace ishape {

namespace {
std::string write_file(const std::string& name, const std::string& content) {
  static const std::string dir = test::temp_dir("read_points");
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    read_points(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

template <class T>
void put(std::string& s, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}
}  // namespace

TEST(ReadPoints, AsciiWithCommentsTabsAndCommas) {
  const auto s = read_points(write_file("a.xy", "# header\n1 2\n3\t4 # tail comment\n\n5,6\n-1e3 +2.5\n"));
  EXPECT_EQ(s.dim, 2);
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.points[0], (Point3{-1000, 2.5, 0}));
  EXPECT_EQ(s.points[3], (Point3{5, 6, 0}));
}

TEST(ReadPoints, ThreeColumnsWithEqualZIsTwoD) {
  const auto s = read_points(write_file("flat.xyz", "0 0 7\n1 0 7\n0 1 7\n"));
  EXPECT_EQ(s.dim, 2);
  EXPECT_EQ(s.points[0].z, 7);
}

TEST(ReadPoints, ThreeColumnsWithVaryingZIsThreeD) {
  const auto s = read_points(write_file("cube.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"));
  EXPECT_EQ(s.dim, 3);
}

TEST(ReadPoints, PtsCountHeaderIsSkipped) {
  const auto s = read_points(write_file("c.pts", "3\n0 0\n1 0\n0 1\n"));
  EXPECT_EQ(s.points.size(), 3u);
}

TEST(ReadPoints, CountsMergedDuplicates) {
  const auto s = read_points(write_file("d.xy", "0 0\n1 0\n0 0\n0 1\n1 0\n"));
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.duplicates_merged, 2u);
}

TEST(ReadPoints, ShortestRoundTripDigitsReadBackExactly) {
  const double x = 0.1 + 0.2;  // 0.30000000000000004
  const auto s = read_points(write_file("r.xy", "0.30000000000000004 1\n0 0\n1 1\n"));
  EXPECT_EQ(s.points[1].x, x);
}

TEST(ReadPoints, AsciiPly) {
  const auto s = read_points(write_file(
      "a.ply",
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0 255\n1 0 0 0\n0 1 0 9\n3 0 1 2\n"));
  EXPECT_EQ(s.dim, 2);
  EXPECT_EQ(s.points.size(), 3u);
}

TEST(ReadPoints, BinaryPlyBothEndiansFloatAndDouble) {
  for (bool big : {false, true}) {
    std::string body;
    const double pts[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5}};
    for (const auto& p : pts) {
      put<double>(body, p[0], big);
      put<float>(body, float(p[1]), big);
      put<std::uint8_t>(body, 7, big);  // an ignored property between coordinates
      put<double>(body, p[2], big);
    }
    const std::string header = std::string("ply\nformat ") +
                               (big ? "binary_big_endian" : "binary_little_endian") +
                               " 1.0\nelement vertex 4\nproperty double x\nproperty float y\n"
                               "property uchar flags\nproperty double z\nend_header\n";
    const auto s = read_points(write_file(big ? "be.ply" : "le.ply", header + body));
    EXPECT_EQ(s.dim, 3);
    ASSERT_EQ(s.points.size(), 4u);
    EXPECT_EQ(s.points[0], (Point3{0, 0, 0}));
    EXPECT_EQ(s.points[1], (Point3{0, 0, 1.5}));
  }
}

TEST(ReadPoints, OffVertices) {
  const auto s = read_points(write_file("m.off", "OFF\n# c\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"));
  EXPECT_EQ(s.dim, 3);
  EXPECT_EQ(s.points.size(), 4u);
}

TEST(ReadPoints, BadInputsGiveClearErrors) {
  EXPECT_NE(error_of("/nonexistent/x.xy").find("cannot open"), std::string::npos);
  EXPECT_NE(error_of(write_file("e.xy", "")).find("empty"), std::string::npos);
  EXPECT_NE(error_of(write_file("n.xy", "0 0\n1 nan\n2 2\n")).find("line 2"), std::string::npos);
  EXPECT_NE(error_of(write_file("i.xy", "0 0\n1 1\n2 inf\n")).find("NaN or infinite"),
            std::string::npos);
  EXPECT_NE(error_of(write_file("w.xy", "0 0\n1 abc\n")).find("not a number"), std::string::npos);
  EXPECT_NE(error_of(write_file("two.xy", "0 0\n1 1\n1 1\n")).find("at least 3"),
            std::string::npos);
  EXPECT_NE(error_of(write_file("cols.xy", "0 0\n1 1 1\n")).find("columns"), std::string::npos);
  EXPECT_NE(error_of(write_file("p.csv", "0 0\n")).find("extension"), std::string::npos);
  std::string body;
  put<float>(body, 1.f, false);
  EXPECT_NE(error_of(write_file("t.ply",
                                "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                "property float x\nproperty float y\nend_header\n" + body))
                .find("truncated"),
            std::string::npos);
}

}  // namespace ishape

#include "ishape/io/write_mesh.h"

namespace ishape {

TEST(ReadPoints, LargeFilesStreamAcrossBlockBoundaries) {
  // 250 000 points: 6 MB of binary PLY (24-byte records straddle the 4 MiB blocks) and about as
  // much text; both must read back exactly.
  std::vector<Point3> pts;
  std::uint64_t s = 99;
  auto u = [&] { return synth::uniform01(s); };
  for (int i = 0; i < 250000; ++i) pts.push_back({u(), u(), u() * 1e-3});
  const std::string dir = test::temp_dir("large_files");
  for (const char* name : {"/big.ply", "/big.xyz"}) {
    SCOPED_TRACE(name);
    write_points(dir + name, pts);
    const PointSet set = read_points(dir + name);
    const PointSet expected = canonicalize(pts, 3);
    ASSERT_EQ(set.points.size(), expected.points.size());
    EXPECT_TRUE(set.points == expected.points);
  }
}

}  // namespace ishape

namespace ishape {

namespace {
// A LAS file: public header (227 bytes, or 375 for 1.4), `vlr_bytes` of variable-length records,
// then the point records (X, Y, Z as scaled integers, the rest zero).
std::string las_file(int minor, int format, std::uint16_t record_length,
                     const std::vector<std::array<std::int32_t, 3>>& xyz, std::uint32_t legacy_count,
                     std::uint64_t wide_count, std::size_t vlr_bytes = 0) {
  const std::uint16_t header = minor >= 4 ? 375 : 227;
  std::string h(header, '\0');
  std::memcpy(h.data(), "LASF", 4);
  h[24] = 1, h[25] = char(minor);
  auto at = [&](std::size_t pos, auto v) { std::memcpy(h.data() + pos, &v, sizeof v); };  // little endian here
  at(94, header);
  at(96, std::uint32_t(header + vlr_bytes));
  h[104] = char(format);
  at(105, record_length);
  at(107, legacy_count);
  at(131, 0.01), at(139, 0.01), at(147, 0.001);
  at(155, 1000.0), at(163, -5.0), at(171, 0.5);
  if (minor >= 4) at(247, wide_count);
  std::string out = h + std::string(vlr_bytes, 'v');
  for (const auto& p : xyz) {
    std::string r(record_length, '\0');
    std::memcpy(r.data(), p.data(), 12);
    out += r;
  }
  return out;
}
}  // namespace

TEST(ReadPoints, LasScaleAndOffsetApplied) {
  static_assert(std::endian::native == std::endian::little);
  const std::vector<std::array<std::int32_t, 3>> xyz{{100, 200, 3000}, {-50, 0, 1}, {7, -8, 9}, {0, 0, 0}};
  for (const auto& [minor, format, length] : {std::tuple{2, 1, 28}, std::tuple{3, 3, 40}, std::tuple{0, 0, 20}}) {
    const PointSet p = read_points(write_file("a.las", las_file(minor, format, std::uint16_t(length), xyz, 4, 0, 16)));
    ASSERT_EQ(p.points.size(), 4u) << minor;
    EXPECT_EQ(p.dim, 3);
    // Sorted: x = 999.5, 1000, 1000.07, 1001
    EXPECT_DOUBLE_EQ(p.points[0].x, -50 * 0.01 + 1000);
    EXPECT_DOUBLE_EQ(p.points[3].x, 100 * 0.01 + 1000);
    EXPECT_DOUBLE_EQ(p.points[3].y, 200 * 0.01 - 5);
    EXPECT_DOUBLE_EQ(p.points[3].z, 3000 * 0.001 + 0.5);
  }
  // 1.4, format 6, legacy count 0: the 64-bit count is used.
  const PointSet q = read_points(write_file("b.las", las_file(4, 6, 30, xyz, 0, 4)));
  EXPECT_EQ(q.points.size(), 4u);
}

TEST(ReadPoints, LasErrors) {
  const std::vector<std::array<std::int32_t, 3>> xyz{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {1, 1, 1}};
  EXPECT_NE(error_of(write_file("t.las", las_file(2, 1, 28, xyz, 5, 0))).find("truncated: 4 of 5"), std::string::npos);
  std::string laz = las_file(2, 1, 28, xyz, 4, 0);
  laz[104] = char(0x80 | 1);
  EXPECT_NE(error_of(write_file("z.las", laz)).find("LAZ"), std::string::npos);
  std::string bad = las_file(2, 1, 28, xyz, 4, 0);
  bad[0] = 'X';
  EXPECT_NE(error_of(write_file("s.las", bad)).find("LASF"), std::string::npos);
  EXPECT_NE(error_of(write_file("f.las", las_file(2, 11, 28, xyz, 4, 0))).find("format 11"), std::string::npos);
  EXPECT_NE(error_of(write_file("r.las", las_file(2, 1, 20, xyz, 4, 0))).find("record length"), std::string::npos);
  EXPECT_NE(error_of(write_file("h.las", std::string("LASF", 4))).find("shorter"), std::string::npos);
}

}  // namespace ishape

namespace ishape {

namespace {
void expect_same_set(const PointSet& a, const PointSet& b) {
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.input_count, b.input_count);
  EXPECT_EQ(a.duplicates_merged, b.duplicates_merged);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_TRUE(a.points == b.points);
  EXPECT_TRUE(a.first_input_index == b.first_input_index);
}

std::size_t entries_in(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += !e.path().empty();
  return n;
}

// Small slabs and a buffer of a few records, so every path of the two passes runs on a small file.
ExternalReadOptions tiny_slabs(const std::string& dir) {
  ExternalReadOptions o;
  o.dir = dir;
  o.slab_points = 37;
  o.buffer_bytes = 700;  // 10 records
  return o;
}
}  // namespace

TEST(ReadPointsExternal, EqualsTheInMemoryReadOnEveryFormat) {
  // Duplicates (some far apart in the file), -0.0 against +0.0, negative coordinates, and x
  // values repeated across many points (slab bounds fall on them).
  std::vector<Point3> pts;
  std::uint64_t s = 7;
  auto u = [&] { return synth::uniform01(s); };
  for (int i = 0; i < 3000; ++i) pts.push_back({std::floor(u() * 40) - 20, u() - 0.5, u()});
  for (int i = 0; i < 300; ++i) pts.push_back(pts[std::size_t(u() * 3000)]);
  pts.push_back({-0.0, 0.0, -0.0});
  pts.push_back({0.0, -0.0, 0.0});
  const std::string dir = test::temp_dir("external_read");
  const std::string slabs = dir + "/work";
  for (const char* name : {"/p.ply", "/p.xyz"}) {
    SCOPED_TRACE(name);
    write_points(dir + name, pts);
    ExternalReadStats stats;
    const PointSet ext = read_points_external(dir + name, tiny_slabs(slabs), &stats);
    expect_same_set(ext, read_points(dir + name));
    EXPECT_EQ(ext.duplicates_merged, 301u);  // 300 copies and the two spellings of the origin
    EXPECT_GT(stats.slabs, 20u);             // 40 distinct x values
    EXPECT_EQ(entries_in(slabs), 0u);        // the slab directory is gone
    // Left on disk: the same points, loaded or passed over, and nothing in the directory (the
    // scratch file is unlinked as soon as it is made).
    const PointFile file = read_points_to_file(dir + name, tiny_slabs(slabs));
    EXPECT_EQ(entries_in(slabs), 0u);
    EXPECT_EQ(file.dim, ext.dim);
    EXPECT_EQ(file.count, ext.points.size());
    EXPECT_EQ(file.input_count, ext.input_count);
    EXPECT_EQ(file.duplicates_merged, ext.duplicates_merged);
    EXPECT_EQ(file.load(), ext.points);
    std::vector<Point3> passed;
    const PointStream stream = file.stream();
    stream.for_each_block([&](VertexId first, std::span<const Point3> block) {
      EXPECT_EQ(first, passed.size());
      passed.insert(passed.end(), block.begin(), block.end());
    });
    EXPECT_EQ(passed, ext.points);
    EXPECT_TRUE(stream.resident.empty());
  }
  // Sorted by x in the file: each buffer fills one slab at a time.
  std::vector<Point3> sorted = pts;
  std::sort(sorted.begin(), sorted.end(), [](const Point3& a, const Point3& b) { return a.x < b.x; });
  write_points(dir + "/sorted.ply", sorted);
  expect_same_set(read_points_external(dir + "/sorted.ply", tiny_slabs(slabs)), read_points(dir + "/sorted.ply"));
}

TEST(ReadPointsExternal, OneXValueIsOneSlabAndTwoDStaysTwoD) {
  const std::string plane = write_file("plane.xyz", "1 0 0\n1 1 0\n1 0 1\n1 1 1\n1 2 2\n1 0 0\n");
  ExternalReadStats stats;
  const std::string slabs = test::temp_dir("external_plane");
  ExternalReadOptions o = tiny_slabs(slabs);
  o.slab_points = 2;
  expect_same_set(read_points_external(plane, o, &stats), read_points(plane));
  EXPECT_EQ(stats.slabs, 1u);
  EXPECT_EQ(stats.largest_slab, 6u);
  const std::string flat = write_file("flat2.xyz", "0 0 7\n1 0 7\n0 1 7\n2 2 7\n");
  EXPECT_EQ(read_points_external(flat, o).dim, 2);
  const std::string xy = write_file("b.xy", "0 0\n3 1\n1 2\n2 2\n");
  expect_same_set(read_points_external(xy, o), read_points(xy));
  // LAS, streamed through the same passes.
  const std::vector<std::array<std::int32_t, 3>> xyz{{100, 200, 3000}, {-50, 0, 1}, {7, -8, 9}, {0, 0, 0}};
  const std::string las = write_file("c.las", las_file(2, 1, 28, xyz, 4, 0));
  expect_same_set(read_points_external(las, o), read_points(las));
}

TEST(ReadPointsExternal, BadInputsGiveTheSameErrorsAndLeaveNothing) {
  const std::string slabs = test::temp_dir("external_errors");
  for (const auto& [name, content] :
       {std::pair{"e.xyz", ""}, std::pair{"bad.xyz", "0 0 0\n1 x 2\n"}, std::pair{"two.xyz", "0 0 0\n1 1 1\n0 0 0\n"},
        std::pair{"nan.xyz", "0 0 0\n1 nan 2\n"}}) {
    SCOPED_TRACE(name);
    const std::string path = write_file(name, content);
    std::string ext_error;
    try {
      read_points_external(path, tiny_slabs(slabs));
    } catch (const InputError& e) {
      ext_error = e.what();
    }
    EXPECT_FALSE(ext_error.empty());
    EXPECT_EQ(ext_error, error_of(path));
    EXPECT_EQ(entries_in(slabs), 0u);
    std::string file_error;
    try {
      read_points_to_file(path, tiny_slabs(slabs));
    } catch (const InputError& e) {
      file_error = e.what();
    }
    EXPECT_EQ(file_error, ext_error);
    EXPECT_EQ(entries_in(slabs), 0u);
  }
  ExternalReadOptions o = tiny_slabs("/proc/no-such-dir");
  EXPECT_THROW(read_points_external(write_file("ok.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"), o), OutputError);
}

}  // namespace ishape
