#include "rl/analysis/run_log.h"

#include "sim/input/input_error.h"

#include <stdexcept>
#include <string>

#include "rl/rundir/epochs.h"

namespace fragaria::rl {
namespace {

double value_of(const EpochRow& row, Metric metric) {
  switch (metric) {
    case Metric::FS:
      return static_cast<double>(row.first_success);
    case Metric::TO:
      return static_cast<double>(row.timeout);
    case Metric::AE:
      return row.angle_error;
    case Metric::AR:
      return row.reward;
    case Metric::PS:
      return row.success_rate;
  }
  throw std::logic_error("unknown metric");
}

void require_epochs(const EpochsLog& log) {
  if (log.epochs() < kMetricEpochs) {
    throw InputError(
        log.file.string() + ": " + std::to_string(log.epochs()) +
        (log.epochs() == 1 ? " epoch" : " epochs") + ", at least " + std::to_string(kMetricEpochs) +
        " are needed (the metrics use the last " + std::to_string(kMetricEpochs) + ")");
  }
}

}  // namespace

std::string_view metric_name(Metric metric) {
  switch (metric) {
    case Metric::FS:
      return "FS";
    case Metric::TO:
      return "TO";
    case Metric::AE:
      return "AE";
    case Metric::AR:
      return "AR";
    case Metric::PS:
      return "PS";
  }
  return "?";
}

std::string_view metric_description(Metric metric) {
  switch (metric) {
    case Metric::FS:
      return "steps to the first successful episode";
    case Metric::TO:
      return "truncated episodes (cumulative)";
    case Metric::AE:
      return "mean angle error of the picks (rad), last 10 epochs";
    case Metric::AR:
      return "mean epoch reward, last 10 epochs";
    case Metric::PS:
      return "picking success rate, last 10 epochs";
  }
  return "?";
}

double RunMetrics::value(Metric metric) const {
  switch (metric) {
    case Metric::FS:
      return first_success_steps;
    case Metric::TO:
      return timeouts;
    case Metric::AE:
      return angle_error_rad;
    case Metric::AR:
      return average_reward;
    case Metric::PS:
      return picking_success;
  }
  throw std::logic_error("unknown metric");
}

EpochsLog read_run(const std::filesystem::path& dir) {
  EpochsLog log = read_epochs(find_epochs_file(dir), EpochsReading::kFinished);
  require_epochs(log);
  return log;
}

RunMetrics run_metrics(const EpochsLog& log) {
  require_epochs(log);
  const auto last_mean = [&](Metric metric) {
    double sum = 0.0;
    for (auto row = log.rows.end() - kMetricEpochs; row != log.rows.end(); ++row)
      sum += value_of(*row, metric);
    return sum / static_cast<double>(kMetricEpochs);
  };
  RunMetrics m;
  m.average_reward = last_mean(Metric::AR);
  m.picking_success = last_mean(Metric::PS);
  m.angle_error_rad = last_mean(Metric::AE);
  m.first_success_steps = value_of(log.rows.back(), Metric::FS);
  m.timeouts = value_of(log.rows.back(), Metric::TO);
  return m;
}

std::vector<double> last_epochs(const EpochsLog& log, Metric metric) {
  require_epochs(log);
  std::vector<double> values;
  for (auto row = log.rows.end() - kMetricEpochs; row != log.rows.end(); ++row)
    values.push_back(value_of(*row, metric));
  return values;
}

std::vector<double> pooled_last_epochs(const std::vector<EpochsLog>& runs, Metric metric) {
  std::vector<double> pooled;
  pooled.reserve(runs.size() * kMetricEpochs);
  for (const auto& run : runs) {
    const auto part = last_epochs(run, metric);
    pooled.insert(pooled.end(), part.begin(), part.end());
  }
  return pooled;
}

}  // namespace fragaria::rl
