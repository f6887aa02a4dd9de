// One training run's per-epoch log, read from its run directory, and the
// per-run metrics of the paper's Table 1 (shared/facts/paper-setup.md,
// "Protocol and metrics").
//
// A run directory holds either our epochs.csv (docs/run-directory.md) or the
// paper authors' epoch_stats.csv, whose columns `collsion` and `outtime` are
// our `collision` and `timeout`.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string_view>
#include <vector>

namespace fragaria::rl {

// Fewer epochs than this is bad input: the metrics use the last 10 epochs.
inline constexpr std::size_t kMetricEpochs = 10;

// The per-epoch columns of one run, one entry per epoch, in file order.
struct RunLog {
  std::filesystem::path file;         // the CSV that was read
  std::vector<double> epoch_steps;    // `epoch`: environment steps so far
  std::vector<double> success_count;  // fully successful episodes ended in the epoch
  std::vector<double> reset_count;    // episodes ended in the epoch
  std::vector<double> success_rate;   // success_count / reset_count
  std::vector<double> reward;         // sum of step rewards in the epoch
  std::vector<double> collision;      // cumulative collision steps
  std::vector<double> timeout;        // cumulative truncated episodes
  std::vector<double> first_success;  // step of the first successful episode, 0 until then
  std::vector<double> angle_error;    // cumulative mean angle error over all picks (rad)

  std::size_t epochs() const { return epoch_steps.size(); }
};

// Reads `dir`/epochs.csv, or else `dir`/epoch_stats.csv (the authors' format);
// `dir` may also name such a CSV file directly. Throws std::invalid_argument
// naming the file, the line and the column for a missing file or column, an
// empty, non-numeric, NaN or infinite cell, and for fewer than kMetricEpochs
// epochs.
RunLog read_run(const std::filesystem::path& dir);

// The five metrics of Table 1, in the paper's column order.
enum class Metric { FS, TO, AE, AR, PS };
inline constexpr std::array<Metric, 5> kAllMetrics = {Metric::FS, Metric::TO, Metric::AE,
                                                      Metric::AR, Metric::PS};
std::string_view metric_name(Metric metric);         // "FS", "TO", ...
std::string_view metric_description(Metric metric);  // "first success (steps)", ...

// Per-run metrics (paper-setup.md): AR = mean epoch reward over the last 10
// epochs; PS = mean success_rate over the last 10 epochs; AE = final
// angle_error; FS = final first_success; TO = final timeout (outtime).
struct RunMetrics {
  double average_reward = 0;       // AR
  double picking_success = 0;      // PS, a fraction in [0, 1]
  double angle_error_rad = 0;      // AE
  double first_success_steps = 0;  // FS
  double timeouts = 0;             // TO

  double value(Metric metric) const;
};

// Pure: throws std::invalid_argument if the log has fewer than kMetricEpochs epochs.
RunMetrics run_metrics(const RunLog& log);

// The last kMetricEpochs per-epoch values of the column behind `metric`
// (reward for AR, success_rate for PS, angle_error for AE, first_success for
// FS, timeout for TO): one run's share of the pooled samples of Table 2.
std::vector<double> last_epochs(const RunLog& log, Metric metric);

// The last-10-epoch values of every run, concatenated in run order.
std::vector<double> pooled_last_epochs(const std::vector<RunLog>& runs, Metric metric);

}  // namespace fragaria::rl
