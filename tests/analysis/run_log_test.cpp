// Run logs and the per-run metrics of Table 1 (paper-setup.md), on the
// fixture run directories and on hand-made logs.
#include "rl/analysis/run_log.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fragaria::rl {
namespace {

const std::string kRuns = std::string(FRAGARIA_SOURCE_DIR) + "/tests/data/runs/";

RunLog hand_log(std::size_t epochs) {
  RunLog log;
  for (std::size_t e = 1; e <= epochs; ++e) {
    const double x = static_cast<double>(e);
    log.epoch_steps.push_back(1980 * x);
    log.success_count.push_back(e % 3);
    log.reset_count.push_back(4);
    log.success_rate.push_back(0.05 * x);  // last 10 of 12: 0.15 .. 0.60, mean 0.375
    log.reward.push_back(100 * x);         // last 10 of 12: 300 .. 1200, mean 750
    log.collision.push_back(2 * x);
    log.timeout.push_back(3 * x);  // final 36
    log.first_success.push_back(e >= 4 ? 5000 : 0);
    log.angle_error.push_back(0.5 / x);  // final 0.5 / 12
  }
  return log;
}

TEST(RunMetrics, ByHandOnTwelveEpochs) {
  const auto m = run_metrics(hand_log(12));
  EXPECT_DOUBLE_EQ(m.average_reward, 750.0);
  EXPECT_DOUBLE_EQ(m.picking_success, 0.375);
  EXPECT_DOUBLE_EQ(m.angle_error_rad, 0.5 / 12);
  EXPECT_DOUBLE_EQ(m.first_success_steps, 5000.0);
  EXPECT_DOUBLE_EQ(m.timeouts, 36.0);
  EXPECT_DOUBLE_EQ(m.value(Metric::AR), 750.0);
  EXPECT_DOUBLE_EQ(m.value(Metric::TO), 36.0);
}

TEST(RunMetrics, LastEpochsArePooledInRunOrder) {
  const auto log = hand_log(12);
  const auto ar = last_epochs(log, Metric::AR);
  ASSERT_EQ(ar.size(), 10u);
  EXPECT_DOUBLE_EQ(ar.front(), 300.0);
  EXPECT_DOUBLE_EQ(ar.back(), 1200.0);
  const auto pooled = pooled_last_epochs({log, hand_log(10)}, Metric::TO);
  ASSERT_EQ(pooled.size(), 20u);
  EXPECT_DOUBLE_EQ(pooled[0], 9.0);   // epoch 3 of the first run
  EXPECT_DOUBLE_EQ(pooled[10], 3.0);  // epoch 1 of the second
}

TEST(RunMetrics, TooFewEpochsIsBadInput) {
  EXPECT_THROW(run_metrics(hand_log(9)), std::invalid_argument);
  EXPECT_NO_THROW(run_metrics(hand_log(10)));
}

TEST(ReadRun, OursAndTheAuthorsFormat) {
  const auto ours = read_run(kRuns + "tqc-1");
  EXPECT_EQ(ours.file.filename(), "epochs.csv");
  ASSERT_EQ(ours.epochs(), 12u);
  EXPECT_DOUBLE_EQ(ours.epoch_steps.back(), 12 * 1980.0);
  const auto authors = read_run(kRuns + "drfw-1");
  EXPECT_EQ(authors.file.filename(), "epoch_stats.csv");
  ASSERT_EQ(authors.epochs(), 12u);
  // First and last rows of drfw-1/epoch_stats.csv: collsion and outtime read as collision, timeout.
  EXPECT_DOUBLE_EQ(authors.collision.front(), 23.0);
  EXPECT_DOUBLE_EQ(authors.timeout.back(), 19.0);
  EXPECT_DOUBLE_EQ(authors.reward.back(), 24082.05);
  const auto m = run_metrics(authors);
  EXPECT_DOUBLE_EQ(m.timeouts, 19.0);
  EXPECT_DOUBLE_EQ(m.first_success_steps, 1961.0);
  EXPECT_DOUBLE_EQ(m.angle_error_rad, 0.169455);
  // A CSV file may be named directly.
  EXPECT_EQ(read_run(kRuns + "drfw-1/epoch_stats.csv").epochs(), 12u);
}

std::string message_of(const std::string& dir) {
  try {
    read_run(kRuns + dir);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(ReadRun, ErrorsNameFileLineAndColumn) {
  EXPECT_NE(message_of("bad-short").find("epochs.csv: 8 epochs, at least 10"), std::string::npos);
  EXPECT_NE(message_of("bad-column").find("epochs.csv:1: missing column 'angle_error'"),
            std::string::npos);
  EXPECT_NE(message_of("bad-nan").find("epochs.csv:6: column 'reward': 'nan' is not finite"),
            std::string::npos);
  EXPECT_NE(message_of("bad-text").find("epoch_stats.csv:8: column 'success_rate': '0.5x'"),
            std::string::npos);
  EXPECT_NE(message_of("does-not-exist").find("no such run directory"), std::string::npos);
  EXPECT_NE(message_of("").find("not a run directory"),
            std::string::npos);  // the runs folder itself
}

TEST(ReadRun, ValuesNoLogCanHoldAreRefused) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fragaria-run-log-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](double rate_of_row_3, double count_of_row_5) {
    std::ofstream out(dir / "epochs.csv");
    out << "epoch,success_count,reset_count,success_rate,reward,collision,timeout,"
           "first_success,angle_error\n";
    for (int e = 1; e <= 10; ++e) {
      out << 1980 * e << "," << (e == 5 ? count_of_row_5 : 1) << ",4,"
          << (e == 3 ? rate_of_row_3 : 0.25) << ",10.5,2,1,0,0.1\n";
    }
  };
  write(7.0, 1);
  try {
    read_run(dir);
    ADD_FAILURE() << "a success rate of 7 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("epochs.csv:4: success_rate = 7: expected a rate in [0, 1]"),
              std::string::npos)
        << e.what();
  }
  write(0.5, -1);
  try {
    read_run(dir);
    ADD_FAILURE() << "a negative count must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("epochs.csv:6: success_count = -1: expected a count >= 0"),
              std::string::npos)
        << e.what();
  }
  write(0.5, 1);
  EXPECT_EQ(read_run(dir).success_rate.size(), 10u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
