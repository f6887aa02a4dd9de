#include "rl/experiment/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fragaria::rl {

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "--";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
  }
  return buf;
}

double eta_seconds(const ProgressState& p) {
  if (p.steps_per_s <= 0 || p.total_steps <= 0) return -1;
  return static_cast<double>(std::max<std::int64_t>(0, p.total_steps - p.step)) / p.steps_per_s;
}

std::string progress_line(const ProgressState& p, int width) {
  char tail[200];
  std::snprintf(tail, sizeof tail,
                " %lld/%lld  epoch %d/%d  %.0f steps/s  %.0f upd/s  ETA %s  PS %.2f  AR %.4g",
                static_cast<long long>(p.step), static_cast<long long>(p.total_steps), p.epoch,
                p.epochs, p.steps_per_s, p.updates_per_s, format_duration(eta_seconds(p)).c_str(),
                p.last_success_rate, p.last_reward);
  const int bar = std::clamp(width - static_cast<int>(std::string(tail).size()) - 2, 0, 30);
  std::string line = "[";
  const double frac =
      p.total_steps > 0 ? std::clamp(static_cast<double>(p.step) / p.total_steps, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(frac * bar));
  line += std::string(filled, '#') + std::string(bar - filled, '.') + "]";
  line += tail;
  if (width > 0 && static_cast<int>(line.size()) > width) line.resize(width);
  return line;
}

std::string epoch_line(const ProgressState& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "epoch %d/%d  step %lld  PS %.3f  reward %.6g  %.0f steps/s  %.0f upd/s  ETA %s",
                p.epoch, p.epochs, static_cast<long long>(p.step), p.last_success_rate,
                p.last_reward, p.steps_per_s, p.updates_per_s,
                format_duration(eta_seconds(p)).c_str());
  return buf;
}

}  // namespace fragaria::rl
