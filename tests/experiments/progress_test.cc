// experiments/progress.h: the progress bar text.
#include "graspq/experiments/progress.h"

#include <gtest/gtest.h>

namespace graspq::experiments {
namespace {

TEST(Progress, BarRateAndEta) {
  EXPECT_EQ(FormatProgress(25, 100, 5.0, 10), "[##        ] 25/100  5.0/s  ETA 15s  5.0 s");
  EXPECT_EQ(FormatProgress(0, 100, 0.0, 4), "[    ] 0/100  0.0/s  ETA ?  0.0 s");
  EXPECT_EQ(FormatProgress(100, 100, 2.0, 4), "[####] 100/100  50.0/s  ETA 0s  2.0 s");
  EXPECT_EQ(FormatProgress(7, 0, 1.0), "7  7.0/s  1.0 s");  // unknown total
  EXPECT_EQ(FormatDuration(187), "3m07s");
  EXPECT_EQ(FormatDuration(7500), "2h05m");
}

}  // namespace
}  // namespace graspq::experiments
