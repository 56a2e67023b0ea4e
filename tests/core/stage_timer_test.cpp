// StageTimer: one entry per stage run, in order; restarting the running stage continues it.
#include <gtest/gtest.h>

#include "ishape/core/stage_timer.h"

namespace ishape {

TEST(StageTimer, RestartingTheRunningStageKeepsOneEntry) {
  StageTimer timer;
  timer.start("a");
  timer.start("b");
  timer.start("b");  // e.g. the extract stage entered again on the way out
  timer.note("a note is no stage");
  timer.start("a");  // a stage that really runs again gets a second entry
  timer.stop();
  timer.stop();  // nothing running: no entry
  const auto& s = timer.seconds();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].first, "a");
  EXPECT_EQ(s[1].first, "b");
  EXPECT_EQ(s[2].first, "a");
  for (const auto& [name, seconds] : s) EXPECT_GE(seconds, 0.0);
}

}  // namespace ishape
