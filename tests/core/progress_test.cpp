// The progress line: counts, rate and ETA. A resumed run's rate counts only the units this process did.
#include <gtest/gtest.h>

#include "core/progress.h"

namespace rynn {
namespace {

TEST(Progress, LineShowsCountRateAndEta) {
  EXPECT_EQ(Progress::line("train tiny", 50, 200, 0, 25.0, false, "loss 2.31"),
            "train tiny 50/200 (25%) 2.00/s elapsed 25s ETA 1m15s  loss 2.31");
  EXPECT_EQ(Progress::line("demos", 200, 200, 0, 3725.0, true, ""), "demos 200/200 (100%) 0.05/s elapsed 1h02m ETA 0s");
}

// A run resumed at step 1000 that did 10 steps in 10 s runs at 1/s, with 3990 steps (1h06m) to go; counting
// from 0 would show 101/s and an ETA of 40 s.
TEST(Progress, ResumedRunCountsRateFromWhereItStarted) {
  EXPECT_EQ(Progress::line("train goal", 1010, 5000, 1000, 10.0, false, ""),
            "train goal 1010/5000 (20%) 1.00/s elapsed 10s ETA 1h06m");
  EXPECT_EQ(Progress::line("train goal", 1000, 5000, 1000, 0.0, false, ""),
            "train goal 1000/5000 (20%) 0.00/s elapsed 0s ETA ?");
}

}  // namespace
}  // namespace rynn
