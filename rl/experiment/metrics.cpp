#include "rl/experiment/metrics.h"

#include <cmath>
#include <cstdlib>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/run_files.h"

namespace fragaria::rl {

void EpochMetrics::on_step(double reward, int collisions, std::span<const double> pick_angle_errors) {
  reward_ += reward;
  collisions_ += collisions;
  for (double e : pick_angle_errors) {
    angle_error_sum_ += e;
    ++picks_;
  }
}

void EpochMetrics::on_episode_end(bool success, bool truncated, std::int64_t step) {
  ++episodes_;
  successes_ += success ? 1 : 0;
  timeouts_ += truncated ? 1 : 0;
  if (success && first_success_ == 0) first_success_ = step;
  last_end_step_ = step;
}

EpochRow EpochMetrics::peek(std::int64_t step) const {
  EpochRow r;
  r.epoch = step;
  r.success_count = successes_;
  // Counting resets, episodes_ holds the resets of this epoch so far plus the one that
  // follows an end at this very step, which is not this epoch's.
  const std::int64_t resets = episodes_ - (count_resets_ && last_end_step_ == step ? 1 : 0);
  r.reset_count = resets;
  r.success_rate = resets > 0 ? static_cast<double>(successes_) / static_cast<double>(resets) : 0.0;
  r.reward = reward_;
  r.collision = collisions_;
  r.timeout = timeouts_;
  r.first_success = first_success_;
  r.angle_error = picks_ > 0 ? angle_error_sum_ / static_cast<double>(picks_) : 0.0;
  return r;
}

EpochRow EpochMetrics::close_epoch(std::int64_t step) {
  const EpochRow r = peek(step);
  successes_ = 0;
  episodes_ = episodes_ - r.reset_count;  // counting resets: the one carried into the next
  reward_ = 0.0;
  return r;
}

void EpochMetrics::save(std::ostream& out) const {
  write_pod(out, successes_);
  write_pod(out, episodes_);
  write_pod(out, reward_);
  write_pod(out, collisions_);
  write_pod(out, timeouts_);
  write_pod(out, first_success_);
  write_pod(out, angle_error_sum_);
  write_pod(out, picks_);
}

void EpochMetrics::load(std::istream& in) {
  successes_ = read_pod<std::int64_t>(in);
  episodes_ = read_pod<std::int64_t>(in);
  reward_ = read_pod<double>(in);
  collisions_ = read_pod<std::int64_t>(in);
  timeouts_ = read_pod<std::int64_t>(in);
  first_success_ = read_pod<std::int64_t>(in);
  angle_error_sum_ = read_pod<double>(in);
  picks_ = read_pod<std::int64_t>(in);
}

}  // namespace fragaria::rl
