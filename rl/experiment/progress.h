// Progress of a training run as text: one line that a terminal redraws in
// place, or one plain line per epoch when the output is not a terminal.
#pragma once

#include <cstdint>
#include <string>

namespace fragaria::rl {

struct ProgressState {
  std::int64_t step = 0;
  std::int64_t total_steps = 0;
  int epoch = 0;  // epochs finished
  int epochs = 0;
  double steps_per_s = 0.0;
  double updates_per_s = 0.0;
  double last_success_rate = 0.0;  // PS of the last finished epoch
  double last_reward = 0.0;        // reward of the last finished epoch
};

// "12:03" or "1:02:03" from seconds; "--" when unknown.
std::string format_duration(double seconds);
// ETA in seconds from the rate so far; negative when unknown.
double eta_seconds(const ProgressState& p);
// The redrawn terminal line: bar, step, epoch, rates, ETA, last PS and AR.
std::string progress_line(const ProgressState& p, int width);
// The plain line written at each epoch end when not on a terminal.
std::string epoch_line(const ProgressState& p);

}  // namespace fragaria::rl
