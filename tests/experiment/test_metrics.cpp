#include "rl/experiment/metrics.h"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace fragaria::rl {
namespace {

TEST(EpochMetrics, PaperColumnsByHand) {
  EpochMetrics m;
  const std::vector<double> picks{0.2, 0.4};
  m.on_step(-10.0, true, {});
  m.on_step(-5.0, false, picks);
  m.on_episode_end(false, true, 2);  // a timeout
  m.on_step(100.0, false, std::vector<double>{0.6});
  m.on_episode_end(true, false, 3);  // first success at step 3
  const EpochRow a = m.close_epoch(3);
  EXPECT_EQ(a.epoch, 3);
  EXPECT_EQ(a.success_count, 1);
  EXPECT_EQ(a.reset_count, 2);
  EXPECT_DOUBLE_EQ(a.success_rate, 0.5);
  EXPECT_DOUBLE_EQ(a.reward, 85.0);
  EXPECT_EQ(a.collision, 1);
  EXPECT_EQ(a.timeout, 1);
  EXPECT_EQ(a.first_success, 3);
  EXPECT_NEAR(a.angle_error, 0.4, 1e-12);

  // Second epoch: per-epoch counts restart, cumulative ones carry on.
  m.on_step(-1.0, true, std::vector<double>{1.0});
  m.on_episode_end(true, false, 7);
  const EpochRow b = m.close_epoch(7);
  EXPECT_EQ(b.success_count, 1);
  EXPECT_EQ(b.reset_count, 1);
  EXPECT_DOUBLE_EQ(b.success_rate, 1.0);
  EXPECT_DOUBLE_EQ(b.reward, -1.0);
  EXPECT_EQ(b.collision, 2);
  EXPECT_EQ(b.first_success, 3);  // stays at the first
  EXPECT_NEAR(b.angle_error, 0.55, 1e-12);  // (0.2 + 0.4 + 0.6 + 1.0) / 4
  EXPECT_EQ(format_epoch_row(b), "7,1,1,1,-1,2,1,3,0.55");
}

TEST(EpochMetrics, EmptyEpochHasZeroRate) {
  EpochMetrics m;
  m.on_step(-2.0, false, {});
  const EpochRow r = m.close_epoch(1);
  EXPECT_EQ(r.reset_count, 0);
  EXPECT_EQ(r.success_rate, 0.0);
  EXPECT_EQ(r.angle_error, 0.0);
}

TEST(EpochMetrics, SaveLoadContinuesIdentically) {
  EpochMetrics a;
  a.on_step(-3.0, true, std::vector<double>{0.3});
  a.on_episode_end(true, false, 5);
  std::stringstream s;
  a.save(s);
  EpochMetrics b;
  b.load(s);
  a.on_step(1.0, false, {});
  b.on_step(1.0, false, {});
  EXPECT_EQ(format_epoch_row(a.close_epoch(9)), format_epoch_row(b.close_epoch(9)));
}

}  // namespace
}  // namespace fragaria::rl
