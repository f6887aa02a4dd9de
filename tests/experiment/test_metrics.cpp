#include "rl/experiment/metrics.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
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

// authors-world.md: success_rate = successful episodes / episodes reset in the epoch. The
// run's first reset is not counted, and the reset after an episode that ends on an epoch's
// last step falls in the next epoch, so a rate can exceed 1.
TEST(EpochMetrics, CountingResetsAsTheAuthorsLogsDid) {
  EpochMetrics m(/*count_resets=*/true);
  // Epoch 1 (steps 1..10): episodes end at steps 4 and 10, both successful.
  for (int s = 1; s <= 10; ++s) {
    m.on_step(1.0, 0, {});
    if (s == 4 || s == 10) m.on_episode_end(true, false, s);
  }
  const EpochRow a = m.close_epoch(10);
  EXPECT_EQ(a.success_count, 2);
  EXPECT_EQ(a.reset_count, 1);  // the reset after step 4; the one after step 10 is epoch 2's
  EXPECT_DOUBLE_EQ(a.success_rate, 2.0);
  // Epoch 2 (11..20): an episode ends at 15 (failed); the one running at 20 goes on.
  for (int s = 11; s <= 20; ++s) {
    m.on_step(1.0, 0, {});
    if (s == 15) m.on_episode_end(false, true, s);
  }
  const EpochRow b = m.close_epoch(20);
  EXPECT_EQ(b.success_count, 0);
  EXPECT_EQ(b.reset_count, 2);  // after step 10 and after step 15
  EXPECT_DOUBLE_EQ(b.success_rate, 0.0);
  EXPECT_EQ(b.timeout, 1);
  // Epoch 3 (21..30): the episode begun at 15 ends at 25, a success.
  for (int s = 21; s <= 30; ++s) {
    m.on_step(1.0, 0, {});
    if (s == 25) m.on_episode_end(true, false, s);
  }
  const EpochRow c = m.close_epoch(30);
  EXPECT_EQ(c.reset_count, 1);
  EXPECT_DOUBLE_EQ(c.success_rate, 1.0);
  // The paper's counting of the same run: episodes ended in the epoch, never above 1.
  EpochMetrics paper;
  for (int s = 1; s <= 10; ++s) {
    paper.on_step(1.0, 0, {});
    if (s == 4 || s == 10) paper.on_episode_end(true, false, s);
  }
  EXPECT_EQ(paper.close_epoch(10).reset_count, 2);
}

// The collision column adds what each step reports (one per penalised kind in the
// authors' world).
TEST(EpochMetrics, CollisionCounterAddsEachStepsCount) {
  EpochMetrics m;
  m.on_step(0.0, 3, {});
  m.on_step(0.0, 0, {});
  m.on_step(0.0, 2, {});
  EXPECT_EQ(m.close_epoch(3).collision, 5);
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

// What the trainer writes, read by the one reader of epochs.csv: its cumulative columns
// never fall and its first success keeps its step, within its epoch, whichever way resets
// are counted and across a save and load.
TEST(EpochMetrics, TheTrainersRowsPassTheReadersChecks) {
  for (const bool count_resets : {false, true}) {
    SCOPED_TRACE(count_resets ? "counting resets" : "counting episodes");
    EpochMetrics m(count_resets);
    std::string text = std::string(kEpochsHeader) + "\n";
    std::int64_t step = 0;
    for (int epoch = 1; epoch <= 12; ++epoch) {
      for (int s = 0; s < 50; ++s) {
        ++step;
        m.on_step(-1.0, (step % 7 == 0) ? 2 : 0, std::vector<double>{0.1});
        if (step % 9 == 0) m.on_episode_end(step > 230 && step % 2 == 0, step % 4 == 1, step);
      }
      text += format_epoch_row(m.close_epoch(step)) + "\n";
      if (epoch == 6) {
        std::stringstream saved;
        m.save(saved);
        EpochMetrics resumed(count_resets);
        resumed.load(saved);
        m = resumed;
      }
    }
    const auto file = std::filesystem::temp_directory_path() /
                      ("fragaria-metrics-" + std::to_string(::getpid()) + ".csv");
    std::ofstream(file, std::ios::binary) << text;
    const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
    std::filesystem::remove(file);
    ASSERT_EQ(log.rows.size(), 12u);
    EXPECT_EQ(log.steps_per_epoch, 50);
    EXPECT_EQ(log.rows[3].first_success, 0);
    EXPECT_EQ(log.rows[4].first_success, 234);  // the first even end after step 230
    EXPECT_GT(log.rows.back().timeout, log.rows.front().timeout);
    EXPECT_GT(log.rows.back().collision, log.rows.front().collision);
  }
}

}  // namespace
}  // namespace fragaria::rl
