#include "render/plot_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace fragaria::render {

double nice_tick_step(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
    throw std::invalid_argument("tick range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "]: expected finite lo <= hi");
  const double span = hi - lo;
  if (span == 0.0) return 1.0;
  const double raw = span / std::max(target_count, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (factor * magnitude >= raw * 0.999) {
      const double step = factor * magnitude;
      // Make sure at least two ticks land inside the range.
      if (std::floor(hi / step) - std::ceil(lo / step) >= 1.0) return step;
    }
  return magnitude;  // a tenth of a span: always two or more ticks
}

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  const double step = nice_tick_step(lo, hi, target_count);
  if (hi == lo) return {lo};
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + step * 1e-9; k += 1.0) {
    double value = k * step;
    if (std::abs(value) < step * 1e-9) value = 0.0;
    ticks.push_back(value);
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  char buffer[64];
  if (std::abs(value) < step * 1e-9) value = 0.0;
  const double magnitude = std::max(std::abs(value), step);
  if (magnitude >= 1e6 || step < 1e-4) {
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return buffer;
  }
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) -
                                  std::round(step * std::pow(10.0, decimals))) > 1e-6)
    ++decimals;
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace fragaria::render
