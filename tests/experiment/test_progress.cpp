#include "rl/experiment/progress.h"

#include <gtest/gtest.h>

namespace fragaria::rl {
namespace {

TEST(Progress, Durations) {
  EXPECT_EQ(format_duration(0), "0:00");
  EXPECT_EQ(format_duration(59.6), "1:00");
  EXPECT_EQ(format_duration(3723), "1:02:03");
  EXPECT_EQ(format_duration(-1), "--");
}

TEST(Progress, EtaFromRate) {
  ProgressState p;
  p.step = 1000;
  p.total_steps = 5000;
  p.steps_per_s = 100;
  EXPECT_DOUBLE_EQ(eta_seconds(p), 40.0);
  p.steps_per_s = 0;
  EXPECT_LT(eta_seconds(p), 0);
}

TEST(Progress, LineFitsWidthAndShowsFields) {
  ProgressState p{1980, 3960, 1, 2, 250.0, 240.0, 0.25, -1234.5};
  const std::string line = progress_line(p, 120);
  EXPECT_LE(line.size(), 120u);
  EXPECT_NE(line.find("1980/3960"), std::string::npos) << line;
  EXPECT_NE(line.find("epoch 1/2"), std::string::npos);
  EXPECT_NE(line.find("ETA 0:08"), std::string::npos);  // 1980 steps at 250/s
  EXPECT_NE(line.find("PS 0.25"), std::string::npos);
  EXPECT_LE(progress_line(p, 40).size(), 40u);
  EXPECT_NE(epoch_line(p).find("epoch 1/2  step 1980  PS 0.250"), std::string::npos) << epoch_line(p);
}

}  // namespace
}  // namespace fragaria::rl
