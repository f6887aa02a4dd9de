// Evaluation and replays of a trained run's actor, without learning (`fragaria eval`,
// `fragaria render --run DIR --episode N --checkpoint FILE`); rl/experiment/replay.h replays
// a recorded episode exactly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rl/rundir/episodes.h"

namespace fragaria::sim {
class PickingEnv;
}

namespace fragaria::rl {

// Evaluation of a trained actor without learning (`fragaria eval`).
struct EvalResult {
  int episodes = 0;
  int successes = 0;
  double success_rate = 0.0;
  double picks_per_episode = 0.0;
  double mean_angle_error = 0.0;  // over all picks; NaN when none
  double mean_steps = 0.0;
  double mean_return = 0.0;
  std::vector<EpisodeRecord> records;
};
EvalResult evaluate_run(const std::filesystem::path& run_dir, int episodes, bool deterministic,
                        std::uint64_t seed, const std::string& scene_override = "");

// Runs episode `episode`'s reset (the seed episodes.csv records for it) with the actor of
// `checkpoint` (default: the run's checkpoint/checkpoint.bin), deterministic unless told
// otherwise: what that actor does from there, not the recorded episode (replay.h replays
// that). `on_frame(env)` is called after the reset and after every step.
EpisodeRecord replay_episode(const std::filesystem::path& run_dir, std::int64_t episode,
                             bool deterministic,
                             const std::function<void(const sim::PickingEnv&)>& on_frame,
                             const std::filesystem::path& checkpoint = {});

}  // namespace fragaria::rl
