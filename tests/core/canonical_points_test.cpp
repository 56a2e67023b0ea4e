#include "ishape/core/canonical_points.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ishape {

TEST(CanonicalPoints, SortsLexicographicallyAndMergesExactDuplicates) {
  const PointSet s = canonicalize({{1, 0, 0}, {0, 2, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}}, 2);
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.points[0], (Point3{0, 1, 0}));
  EXPECT_EQ(s.points[1], (Point3{0, 2, 0}));
  EXPECT_EQ(s.points[2], (Point3{1, 0, 0}));
  EXPECT_EQ(s.duplicates_merged, 2u);
  EXPECT_EQ(s.input_count, 5u);
  // The first copy's input position is kept.
  EXPECT_EQ(s.first_input_index, (std::vector<std::uint64_t>{2, 1, 0}));
}

TEST(CanonicalPoints, NegativeZeroIsTheSamePointAsZero) {
  const PointSet s = canonicalize({{-0.0, 1, 0}, {0.0, 1, 0}, {2, 2, 0}}, 2);
  EXPECT_EQ(s.points.size(), 2u);
  EXPECT_FALSE(std::signbit(s.points[0].x));
}

TEST(CanonicalPoints, NearlyEqualPointsStayDistinct) {
  const PointSet s = canonicalize({{1, 1, 0}, {std::nextafter(1.0, 2.0), 1, 0}}, 2);
  EXPECT_EQ(s.points.size(), 2u);
}

}  // namespace ishape

#include "ishape/core/canonical_hash.h"

namespace ishape {
TEST(SimplexSetHash, LabelsCountAndOrderDoesNot) {
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  SimplexSetHash x, y, z, w;
  x.add_labelled(std::array<Point3, 3>{a, b, c}, 0), x.add_labelled(std::array<Point3, 3>{a, b, d}, 1);
  y.add_labelled(std::array<Point3, 3>{d, a, b}, 1), y.add_labelled(std::array<Point3, 3>{c, b, a}, 0);
  z.add_labelled(std::array<Point3, 3>{a, b, c}, 1), z.add_labelled(std::array<Point3, 3>{a, b, d}, 0);
  w.add(std::array<Point3, 3>{a, b, c}), w.add(std::array<Point3, 3>{a, b, d});
  EXPECT_EQ(x.value(), y.value());  // the same labelled set in another order
  EXPECT_NE(x.value(), z.value());  // the labels swapped
  EXPECT_NE(x.value(), w.value());  // labelled or not
}
}  // namespace ishape
