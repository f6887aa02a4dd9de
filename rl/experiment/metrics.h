// The paper's per-epoch log (docs/run-directory.md, shared/facts/paper-setup.md):
// an accumulator fed by the trainer at every step and episode end, closed at
// each epoch boundary into one epochs.csv row. Pure bookkeeping, no I/O.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>

namespace fragaria::rl {

struct EpochRow {
  std::int64_t epoch = 0;          // environment steps so far
  std::int64_t success_count = 0;  // fully successful episodes ended in this epoch
  std::int64_t reset_count = 0;    // episodes ended in this epoch
  double success_rate = 0.0;       // success_count / reset_count (0 when none ended)
  double reward = 0.0;             // sum of step rewards in this epoch
  std::int64_t collision = 0;      // cumulative steps with a penalised contact
  std::int64_t timeout = 0;        // cumulative truncated episodes
  std::int64_t first_success = 0;  // step of the first fully successful episode, 0 until then
  double angle_error = 0.0;        // cumulative mean angle error over all picks (rad)
};

inline constexpr const char* kEpochsHeader =
    "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,"
    "angle_error";
std::string format_epoch_row(const EpochRow& row);
// Reads a row that format_epoch_row wrote; false for a line that is not one (a row cut off
// while being written, text).
bool parse_epoch_row(const std::string& line, EpochRow& row);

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
