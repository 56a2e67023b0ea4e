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
