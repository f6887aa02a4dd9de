#include "rl/analysis/run_log.h"

#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rl/rundir/epochs.h"

namespace fragaria::rl {
namespace {

const std::vector<double>& column_of(const RunLog& log, Metric metric) {
  switch (metric) {
    case Metric::FS:
      return log.first_success;
    case Metric::TO:
      return log.timeout;
    case Metric::AE:
      return log.angle_error;
    case Metric::AR:
      return log.reward;
    case Metric::PS:
      return log.success_rate;
  }
  throw std::logic_error("unknown metric");
}

void require_epochs(const RunLog& log) {
  if (log.epochs() < kMetricEpochs) {
    throw std::invalid_argument(log.file.string() + ": " + std::to_string(log.epochs()) +
                                (log.epochs() == 1 ? " epoch" : " epochs") + ", at least " +
                                std::to_string(kMetricEpochs) +
                                " are needed (the metrics use the last " +
                                std::to_string(kMetricEpochs) + ")");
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
      return "mean angle error of the picks (rad)";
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

namespace {

std::string format_cell(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

}  // namespace

RunLog read_run(const std::filesystem::path& dir) {
  const EpochsLog epochs = read_epochs(find_epochs_file(dir), EpochsReading::kFinished);
  const std::filesystem::path& file = epochs.file;
  RunLog log;
  log.file = file;
  for (const EpochRow& row : epochs.rows) {
    log.epoch_steps.push_back(static_cast<double>(row.epoch));
    log.success_count.push_back(static_cast<double>(row.success_count));
    log.reset_count.push_back(static_cast<double>(row.reset_count));
    log.success_rate.push_back(row.success_rate);
    log.reward.push_back(row.reward);
    log.collision.push_back(static_cast<double>(row.collision));
    log.timeout.push_back(static_cast<double>(row.timeout));
    log.first_success.push_back(static_cast<double>(row.first_success));
    log.angle_error.push_back(row.angle_error);
  }
  // Values no log can hold: a rate outside [0, 1], a negative count or angle.
  const auto check = [&](const char* name, const std::vector<double>& values, double most,
                         const char* expected) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i] < 0.0 || values[i] > most) {
        throw std::invalid_argument(file.string() + ":" + std::to_string(i + 2) + ": " + name +
                                    " = " + format_cell(values[i]) + ": expected " + expected);
      }
    }
  };
  constexpr double kAny = std::numeric_limits<double>::infinity();
  check("success_rate", log.success_rate, 1.0, "a rate in [0, 1]");
  check("success_count", log.success_count, kAny, "a count >= 0");
  check("reset_count", log.reset_count, kAny, "a count >= 0");
  check("collision", log.collision, kAny, "a count >= 0");
  check("timeout", log.timeout, kAny, "a count >= 0");
  check("first_success", log.first_success, kAny, "a step >= 0");
  check("angle_error", log.angle_error, kAny, "an angle >= 0 (rad)");
  require_epochs(log);
  return log;
}

RunMetrics run_metrics(const RunLog& log) {
  require_epochs(log);
  const auto last_mean = [&](const std::vector<double>& v) {
    return std::accumulate(v.end() - kMetricEpochs, v.end(), 0.0) /
           static_cast<double>(kMetricEpochs);
  };
  RunMetrics m;
  m.average_reward = last_mean(log.reward);
  m.picking_success = last_mean(log.success_rate);
  m.angle_error_rad = log.angle_error.back();
  m.first_success_steps = log.first_success.back();
  m.timeouts = log.timeout.back();
  return m;
}

std::vector<double> last_epochs(const RunLog& log, Metric metric) {
  require_epochs(log);
  const auto& v = column_of(log, metric);
  if (v.size() != log.epochs()) {
    throw std::invalid_argument(log.file.string() + ": column '" +
                                std::string(metric_name(metric)) +
                                "' has a different length than 'epoch'");
  }
  return {v.end() - kMetricEpochs, v.end()};
}

std::vector<double> pooled_last_epochs(const std::vector<RunLog>& runs, Metric metric) {
  std::vector<double> pooled;
  pooled.reserve(runs.size() * kMetricEpochs);
  for (const auto& run : runs) {
    const auto part = last_epochs(run, metric);
    pooled.insert(pooled.end(), part.begin(), part.end());
  }
  return pooled;
}

}  // namespace fragaria::rl
