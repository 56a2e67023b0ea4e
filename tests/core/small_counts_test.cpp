#include "ishape/core/small_counts.h"

#include <gtest/gtest.h>

#include <thread>

namespace ishape {
namespace {

TEST(SmallCounts, WideValuesSurviveInElementOrderWhateverOrderTheyWereSetIn) {
  const std::vector<std::uint32_t> want = {0, 1, 2, 254, 255, 7, 100000, 256, 1, 0};
  SmallCounts counts(want.size());
  std::thread a([&] {
    for (int i = 9; i >= 1; i -= 2) counts.set(std::uint32_t(i), want[i]);  // odd elements, descending
  });
  std::thread b([&] {
    for (std::uint32_t i = 0; i < 10; i += 2) counts.set(i, want[i]);
  });
  a.join(), b.join();
  for (std::uint32_t i = 0; i < want.size(); ++i) EXPECT_EQ(counts.above_one(i), want[i] > 1) << i;
  EXPECT_EQ(counts.widen(), want);
}

}  // namespace
}  // namespace ishape
