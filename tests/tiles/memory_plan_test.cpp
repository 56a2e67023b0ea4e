#include "ishape/tiles/memory_plan.h"

#include <gtest/gtest.h>

namespace ishape {
namespace {

constexpr std::uint64_t kGiB = std::uint64_t(1) << 30;

TEST(TileMemoryPlan, AOneTileRunThatFitsIsNotTiled) {
  // 2.6 kB a point: 10^5 points take 260 MB.
  EXPECT_TRUE(plan_tile_memory(100000, 300u << 20, 2).one_tile);
  EXPECT_FALSE(plan_tile_memory(100000, 200u << 20, 2).one_tile);
}

TEST(TileMemoryPlan, SmallInputsGiveTheTilesInFlightThreeQuartersOfWhatTheArraysLeave) {
  // 2·10^6 points under 2 GiB: the arrays 240 MB; the tiles in flight 3/4 of the rest, the kept
  // triangulations the last quarter; per thread at 6 kB an owned point.
  const TileMemoryPlan p = plan_tile_memory(2000000, 2 * kGiB, 2);
  const double rest = double(2 * kGiB) - 240e6;
  EXPECT_DOUBLE_EQ(p.global_bytes, 240e6);
  EXPECT_NEAR(double(p.flight_bytes), 0.75 * rest, 1.0);
  EXPECT_NEAR(double(p.keep_bytes), 0.25 * rest, 2.0);
  EXPECT_NEAR(double(p.max_tile_points), 0.75 * rest / (2 * 6000.0), 1.0);
  EXPECT_FALSE(p.may_exceed);
  // One thread: twice the tile.
  EXPECT_NEAR(double(plan_tile_memory(2000000, 2 * kGiB, 1).max_tile_points), 0.75 * rest / 6000.0, 1.0);
}

TEST(TileMemoryPlan, LargeInputsKeepAQuarterForTheTilesAndKeepNoTriangulation) {
  // 2·10^7 points: the arrays (2.4 GB) leave nothing of 2 GiB; the tiles still get a quarter,
  // no triangulation stays in memory, and the run says that the limit may be exceeded.
  const TileMemoryPlan p = plan_tile_memory(20000000, 2 * kGiB, 2);
  EXPECT_EQ(p.flight_bytes, 2 * kGiB / 4);
  EXPECT_EQ(p.keep_bytes, 0u);
  EXPECT_NEAR(double(p.max_tile_points), double(2 * kGiB / 4) / (2 * 6000.0), 1.0);
  EXPECT_TRUE(p.may_exceed);
  EXPECT_EQ(p.index_cache_bytes, 2 * kGiB / 8);  // the pages of the points' index
}

TEST(TileMemoryPlan, PointsOnDiskLeaveTheTilesWhatTheirArraysDoNotTake) {
  // 2·10^7 points on disk: 64 bytes a point (1.28 GB) leave room under 2 GiB; the tiles get three
  // quarters of it (more than the quarter), the kept triangulations the rest, no warning.
  const TileMemoryPlan p = plan_tile_memory(20000000, 2 * kGiB, 2, true);
  const double rest = double(2 * kGiB) - 1.28e9;
  EXPECT_DOUBLE_EQ(p.global_bytes, 1.28e9);
  EXPECT_NEAR(double(p.flight_bytes), 0.75 * rest, 1.0);
  EXPECT_GT(p.flight_bytes, 2 * kGiB / 4);
  EXPECT_NEAR(double(p.keep_bytes), 0.25 * rest, 2.0);
  EXPECT_FALSE(p.may_exceed);
}

TEST(TileMemoryPlan, TilesNeverOwnFewerThan16000Points) {
  EXPECT_EQ(plan_tile_memory(1000000, 64u << 20, 2).max_tile_points, 16000u);
}

}  // namespace
}  // namespace ishape
