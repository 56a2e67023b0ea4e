// Morton codes by hand: the bits of the three axes interleave x, y, z from the lowest bit up, over
// the points' box, and points outside it (or NaN) clamp to its faces.
#include "ishape/core/morton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ishape {
namespace {

TEST(Morton, AxesInterleaveFromTheLowestBit) {
  const std::vector<Point3> box{{0, 0, 0}, {2097151, 2097151, 2097151}};  // one unit a step
  const MortonFrame f = morton_frame(box);
  EXPECT_EQ(morton_code({0, 0, 0}, f), 0u);
  EXPECT_EQ(morton_code({1, 0, 0}, f), 1u);
  EXPECT_EQ(morton_code({0, 1, 0}, f), 2u);
  EXPECT_EQ(morton_code({0, 0, 1}, f), 4u);
  EXPECT_EQ(morton_code({2, 0, 0}, f), 8u);
  EXPECT_EQ(morton_code({3, 3, 3}, f), 63u);
  EXPECT_EQ(morton_code({5, 6, 7}, f), 0b111110101u);  // x 101, y 110, z 111: (z y x) per bit, bit 2 first
  EXPECT_EQ(morton_code({2097151, 2097151, 2097151}, f), (std::uint64_t(1) << 63) - 1);
}

TEST(Morton, OutsideTheBoxAndNaNClampToItsFaces) {
  const std::vector<Point3> box{{-1, -1, -1}, {1, 1, 1}};
  const MortonFrame f = morton_frame(box);
  EXPECT_EQ(morton_code({-5, -1, -1}, f), 0u);
  EXPECT_EQ(morton_code({std::nan(""), -1, -1}, f), 0u);
  EXPECT_EQ(morton_code({9, 9, 9}, f), morton_code({1, 1, 1}, f));
  // A flat set: its flat axis contributes nothing.
  const MortonFrame g = morton_frame(std::vector<Point3>{{0, 0, 3}, {1, 1, 3}});
  EXPECT_EQ(morton_code({0.5, 0.5, 3}, g) & 0x4924924924924924ULL, 0u);
}

// Points in one cube of a 64-grid over the box share the code's top 18 bits (6 per axis), and
// the next cube along x, when only x's lowest bit differs, is the next prefix.
TEST(Morton, PointsInOneCubeShareTheTopBits) {
  const MortonFrame f = morton_frame(std::vector<Point3>{{0, 0, 0}, {1, 1, 1}});
  const Point3 c{18.5 / 64, 38.5 / 64, 28.5 / 64};  // a cube's centre
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const Point3 q{c.x + dx / 256.0, c.y + dy / 256.0, c.z + dz / 256.0};
        EXPECT_EQ(morton_code(q, f) >> 45, morton_code(c, f) >> 45) << dx << " " << dy << " " << dz;
      }
  EXPECT_EQ(morton_code({19.5 / 64, c.y, c.z}, f) >> 45, (morton_code(c, f) >> 45) + 1);  // x 18 -> 19: its bit 0 set
}

}  // namespace
}  // namespace ishape
