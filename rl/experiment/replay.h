// Replays of recorded episodes: what happened, rebuilt from actions.bin (the reset's seed
// and live settings, the actions, the live changes at the steps they applied) on the run's
// config.toml and scene, and checked against episodes.csv.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "rl/rundir/actions.h"
#include "rl/rundir/episodes.h"

namespace fragaria::sim {
class PickingEnv;
struct StepResult;
}

namespace fragaria::rl {

// A replay that does not give what the run recorded (the scene file, the build or the
// record changed since): the message names the episode and the first field that differs.
class ReplayMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using FrameFn = std::function<void(const sim::PickingEnv&)>;

// What an episode's last step says of it, into `e`: picks, targets, how it ended, the final
// end-effector and target positions, whether the final grasp point was correct.
void record_ending(EpisodeRecord& e, const sim::StepResult& last, int targets);
// One step into an episode's sums: its return, reward terms, factors and touches.
void add_step_sums(EpisodeRecord& e, const sim::StepResult& step);

// Replays `record` on the run in `run_dir` (its config.toml and scene); `on_frame(env)`
// after the reset and after every step. Returns the episode as the replay went (steps,
// return, picks, how it ended, final positions). Throws std::invalid_argument for a run
// that cannot be read.
EpisodeRecord replay_actions(const std::filesystem::path& run_dir, const EpisodeActions& record,
                             const FrameFn& on_frame);

// Episode `episode` of episodes.csv, replayed from actions.bin and checked field by field
// against its row (steps, return bit for bit, picks, targets, success, how it ended, the
// end-effector and target positions, the grasp and the angle error). Throws
// std::invalid_argument when the run, the row or the record is missing, ReplayMismatch
// when the replay differs from the row.
EpisodeRecord replay_recorded_episode(const std::filesystem::path& run_dir, std::int64_t episode,
                                      const FrameFn& on_frame);

}  // namespace fragaria::rl
