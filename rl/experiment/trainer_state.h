// What a trainer is, beside its agent, replay buffer and run records: its counters, the
// episode in progress, the generator of the resets' seeds, the schedule's position and the
// logs' lengths. A value type: the trainer owns one and changes it step by step, a
// checkpoint writes it (encode_trainer_state) and a resume reads it back.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rl/experiment/metrics.h"
#include "rl/experiment/run_records.h"
#include "rl/rundir/episodes.h"

namespace fragaria::sim {
struct StepResult;
}

namespace fragaria::rl {

// A live change inside the episode in progress (what a resume replays it with).
struct EpisodeChange {
  int episode_step = 0;  // steps of the episode before it applied
  std::string key, value;
};

// The episode in progress: how it began and what it has done so far.
struct EpisodeInProgress {
  std::uint64_t seed = 0;        // its reset's seed
  std::int64_t start_step = 0;   // the run's step at its reset
  std::vector<float> actions;    // every step's action, in order (actions.bin's record)
  std::vector<EpisodeChange> changes;
  std::string start_config;      // the settings at its reset, as TOML
  EpisodeRecord sums;            // return, reward terms, factors and touches so far
  double angle_sum = 0;          // the angle errors of its picks so far ...
  int picks = 0;                 // ... and their number
  std::vector<std::pair<int, int>> touching;  // (fruit, contact kind) pairs of the last step
  std::vector<float> obs;        // the observation the next action is chosen from

  // A new episode: everything of the last one cleared.
  void begin(std::uint64_t reset_seed, std::int64_t step, std::string config,
             std::span<const float> first_obs);
  // One step's action and what it gave (the touches are the trainer's, with its contacts log).
  void add_step(std::span<const float> action, const sim::StepResult& r);
  int steps(std::int64_t step_now) const { return static_cast<int>(step_now - start_step); }
};

struct TrainerState {
  std::int64_t step = 0;     // environment steps so far
  int epochs_done = 0;
  std::int64_t episode = 0;  // the episode in progress's number
  EpisodeInProgress now;
  EpochMetrics metrics;              // the epoch in progress
  std::mt19937_64 episode_seeds;     // the seed of each reset
  std::uint64_t schedule_next = 0;   // the first schedule change not yet applied
  LogLengths logs;                   // at the checkpoint (encode takes them as given)
};

// The checkpoint's "state" blob. The factors and touch counts of the episode's sums are not
// in it: a resume's replay of the episode gives them again.
std::string encode_trainer_state(const TrainerState& state);
// Reads a "state" blob; the metrics count resets as `count_resets` says (a setting, not
// state). Throws std::invalid_argument for a damaged or unknown blob.
TrainerState decode_trainer_state(std::string_view blob, bool count_resets);

// Where a checkpoint stands: the first fields of its state blob.
struct CheckpointPoint {
  std::int64_t step = 0;
  int epochs = 0;
};
CheckpointPoint decode_checkpoint_point(std::string_view blob);

}  // namespace fragaria::rl
