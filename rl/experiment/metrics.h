// The paper's per-epoch log (docs/run-directory.md, shared/facts/paper-setup.md):
// an accumulator fed by the trainer at every step and episode end, closed at
// each epoch boundary into one epochs.csv row. Pure bookkeeping, no I/O.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <span>

#include "rl/rundir/epochs.h"

namespace fragaria::rl {

class EpochMetrics {
 public:
  // One environment step: its total reward, whether it had a penalised
  // contact, and the angle errors of the picks it made.
  void on_step(double reward, bool collided, std::span<const double> pick_angle_errors);
  // An episode ended at environment step `step` (1-based count of steps so far).
  void on_episode_end(bool success, bool truncated, std::int64_t step);
  // Closes the epoch at `step` and starts the next one.
  EpochRow close_epoch(std::int64_t step);

  // The row as it would be if the epoch closed now (for live displays).
  EpochRow peek(std::int64_t step) const;

  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  // This epoch
  std::int64_t successes_ = 0;
  std::int64_t episodes_ = 0;
  double reward_ = 0.0;
  // Since the run began
  std::int64_t collisions_ = 0;
  std::int64_t timeouts_ = 0;
  std::int64_t first_success_ = 0;
  double angle_error_sum_ = 0.0;
  std::int64_t picks_ = 0;
};

}  // namespace fragaria::rl
