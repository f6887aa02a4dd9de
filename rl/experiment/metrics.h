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
  // count_resets: reset_count counts the resets that began an episode in the epoch, as the
  // authors' logs did: the reset after an episode that ends on an epoch's last step falls
  // in the next epoch, and the run's first reset is not counted, so success_rate can
  // exceed 1. false: the episodes that ended in the epoch (success_rate <= 1).
  explicit EpochMetrics(bool count_resets = false) : count_resets_(count_resets) {}

  // One environment step: its total reward, what the collision counter adds (0 or 1 per
  // step by the paper's rule), and the angle errors of the picks it made.
  void on_step(double reward, int collisions, std::span<const double> pick_angle_errors);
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
  // Counting resets: the step of the last episode end; the reset that follows an end on
  // the epoch's closing step belongs to the next epoch. Not saved: a checkpoint is taken
  // at step boundaries, and the next closing step is always later than a resume.
  bool count_resets_ = false;
  std::int64_t last_end_step_ = -1;
};

}  // namespace fragaria::rl
