// The choice between a team and one thread (see team_choice.h).
#include "rl/nn/team_choice.h"

#include <algorithm>

namespace fragaria::rl::nn {

double TeamChoice::window_mean() const {
  double sum = 0;
  for (double t : times_) sum += t;
  return sum / kWindow;
}

void TeamChoice::record(double seconds) {
  times_[static_cast<std::size_t>(filled_++)] = seconds;
  if (filled_ < kWindow) return;
  filled_ = 0;
  const double mean = window_mean();
  if (probing_) {
    probing_ = false;
    ++probes_;
    decide(mean);
    return;
  }
  last_mean_ = mean;
  if (reference_ == 0) {
    reference_ = mean;
  } else if (mean > reference_ * (1 + kChange)) {
    // Slower than just after the last decision: the other mode may now be the faster.
    wait_ = kFirstWait;
    waited_ = wait_;
  }
  if (++waited_ >= wait_) probing_ = true;
}

void TeamChoice::decide(double probe_mean) {
  waited_ = 0;
  reference_ = 0;
  if (probe_mean < last_mean_ * (1 - kMargin)) {
    team_ = !team_;
    ++switches_;
    wait_ = kFirstWait;
  } else {
    wait_ = std::min(2 * wait_, kMaxWait);
  }
}

}  // namespace fragaria::rl::nn
