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

EpochsLog hand_log(std::size_t epochs) {
  EpochsLog log;
  for (std::size_t e = 1; e <= epochs; ++e) {
    const auto x = static_cast<std::int64_t>(e);
    EpochRow row;
    row.epoch = 1980 * x;
    row.success_count = x % 3;
    row.reset_count = 4;
    row.success_rate = 0.05 * static_cast<double>(x);  // last 10 of 12: 0.15 .. 0.60, mean 0.375
    row.reward = 100.0 * static_cast<double>(x);       // last 10 of 12: 300 .. 1200, mean 750
    row.collision = 2 * x;
    row.timeout = 3 * x;  // final 36
    row.first_success = e >= 4 ? 5000 : 0;
    row.angle_error = 0.01 * static_cast<double>(x);  // last 10 of 12: 0.03 .. 0.12, mean 0.075
    log.rows.push_back(row);
  }
  return log;
}

TEST(RunMetrics, ByHandOnTwelveEpochs) {
  const auto m = run_metrics(hand_log(12));
  EXPECT_DOUBLE_EQ(m.average_reward, 750.0);
  EXPECT_DOUBLE_EQ(m.picking_success, 0.375);
  // AE is the mean of the last 10 epochs (the paper: "in the last ten epochs"), not the
  // final 0.12.
  EXPECT_DOUBLE_EQ(m.angle_error_rad, 0.075);
  EXPECT_DOUBLE_EQ(m.first_success_steps, 5000.0);
  EXPECT_DOUBLE_EQ(m.timeouts, 36.0);
  EXPECT_DOUBLE_EQ(m.value(Metric::AR), 750.0);
  EXPECT_DOUBLE_EQ(m.value(Metric::TO), 36.0);
  EXPECT_DOUBLE_EQ(m.value(Metric::AE), 0.075);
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
  EXPECT_EQ(ours.rows.back().epoch, 12 * 1980);
  const auto authors = read_run(kRuns + "drfw-1");
  EXPECT_EQ(authors.file.filename(), "epoch_stats.csv");
  ASSERT_EQ(authors.epochs(), 12u);
  // First and last rows of drfw-1/epoch_stats.csv: collsion and outtime read as collision, timeout.
  EXPECT_EQ(authors.rows.front().collision, 23);
  EXPECT_EQ(authors.rows.back().timeout, 19);
  EXPECT_DOUBLE_EQ(authors.rows.back().reward, 24082.05);
  const auto m = run_metrics(authors);
  EXPECT_DOUBLE_EQ(m.timeouts, 19.0);
  EXPECT_DOUBLE_EQ(m.first_success_steps, 1961.0);
  // The mean of the last 10 angle_error cells (rows 3 to 12), not the final 0.169455.
  EXPECT_NEAR(m.angle_error_rad, 0.1698848, 1e-12);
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
    EXPECT_NE(std::string(e.what()).find(
                  "epochs.csv:4: column 'success_rate': 7: expected a rate in [0, 1.5]"),
              std::string::npos)
        << e.what();
  }
  write(0.5, -1);
  try {
    read_run(dir);
    ADD_FAILURE() << "a negative count must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "epochs.csv:6: column 'success_count': -1: expected a whole number >= 0"),
              std::string::npos)
        << e.what();
  }
  write(0.5, 1);
  EXPECT_EQ(read_run(dir).rows.size(), 10u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
