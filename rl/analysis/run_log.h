// One training run's per-epoch log, read from its run directory through the epochs reader
// (rl/rundir/epochs.h: our epochs.csv or the authors' epoch_stats.csv), and the per-run
// metrics of the paper's Table 1 (shared/facts/paper-setup.md, "Protocol and metrics";
// docs/statistics.md).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string_view>
#include <vector>

#include "rl/rundir/epochs.h"

namespace fragaria::rl {

// The metrics use the last 10 epochs of a run: fewer is bad input.
inline constexpr std::size_t kMetricEpochs = 10;

// Reads the epochs file of a run (`dir` may also name the CSV itself) as a finished run:
// read_epochs's checks, then at least kMetricEpochs epochs. Throws std::invalid_argument
// naming the file, the line and the column.
EpochsLog read_run(const std::filesystem::path& dir);

// The five metrics of Table 1, in the paper's column order.
enum class Metric { FS, TO, AE, AR, PS };
inline constexpr std::array<Metric, 5> kAllMetrics = {Metric::FS, Metric::TO, Metric::AE,
                                                      Metric::AR, Metric::PS};
std::string_view metric_name(Metric metric);         // "FS", "TO", ...
std::string_view metric_description(Metric metric);  // "first success (steps)", ...

// Per-run metrics (paper-setup.md): AR = mean epoch reward, PS = mean success_rate and
// AE = mean angle_error, each over the last 10 epochs; FS = final first_success; TO =
// final timeout (outtime).
struct RunMetrics {
  double average_reward = 0;       // AR
  double picking_success = 0;      // PS, a fraction (the authors' rates may pass 1)
  double angle_error_rad = 0;      // AE
  double first_success_steps = 0;  // FS
  double timeouts = 0;             // TO

  double value(Metric metric) const;
};

// Pure: throws std::invalid_argument if the log has fewer than kMetricEpochs epochs.
RunMetrics run_metrics(const EpochsLog& log);

// The last kMetricEpochs per-epoch values of the column behind `metric`
// (reward for AR, success_rate for PS, angle_error for AE, first_success for
// FS, timeout for TO): one run's share of the pooled samples of Table 2.
std::vector<double> last_epochs(const EpochsLog& log, Metric metric);

// The last-10-epoch values of every run, concatenated in run order.
std::vector<double> pooled_last_epochs(const std::vector<EpochsLog>& runs, Metric metric);

}  // namespace fragaria::rl
