#include "ishape/io/read_points.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <fstream>

#include "ishape/core/errors.h"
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
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return double(s >> 11) * 0x1.0p-53;
  };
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
