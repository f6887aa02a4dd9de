// Evaluation and replays of a trained run's actor, without learning: `fragaria eval` and
// `fragaria render --run DIR --episode N --checkpoint FILE`.
#include "rl/experiment/evaluation.h"

#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include "rl/agents/agent.h"
#include "rl/experiment/binary_io.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/replay.h"
#include "rl/experiment/trainer.h"
#include "rl/rundir/layout.h"
#include "sim/input/input_error.h"
#include "sim/picking_env.h"
#include "sim/scene_file.h"

namespace fragaria::rl {
namespace fs = std::filesystem;

namespace {

// A finished or stopped run's configuration, environment and actor, for
// evaluation and replays.
struct LoadedRun {
  BoundConfig bound;
  std::unique_ptr<sim::PickingEnv> env;
  std::unique_ptr<agents::Agent> agent;
};

std::unique_ptr<LoadedRun> load_run(const fs::path& run_dir, std::uint64_t seed,
                                    const std::string& scene_override,
                                    const fs::path& checkpoint = {}) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) {
    throw InputError(run_dir.string() + ": no such run directory");
  }
  const fs::path ckpt = checkpoint.empty() ? run_dir / kCheckpointDir / kCheckpointFile : checkpoint;
  if (!fs::exists(ckpt, ec)) {
    throw InputError(checkpoint.empty()
                                    ? run_dir.string() + ": has no checkpoint (checkpoint/checkpoint.bin)"
                                    : ckpt.string() + ": no such checkpoint");
  }
  const BlobFile file = BlobFile::load(ckpt);
  auto run = std::make_unique<LoadedRun>();
  ExperimentConfig& c = run->bound.config;
  c = config_from_toml(file.at("config", ckpt), ckpt.string());
  if (!scene_override.empty()) c.train.scene = scene_override;
  const sim::SceneSpec scene = sim::load_scene(c.train.scene);
  run->env = std::make_unique<sim::PickingEnv>(scene, c.env,
                                               static_cast<std::uint64_t>(c.train.seed));
  run->agent = make_run_agent(c, run->env->observation_size(), run->env->action_size(), seed);
  std::istringstream a(file.at("agent", ckpt));
  run->agent->load(a);
  return run;
}

// One episode of `agent` from the reset of `seed`, recorded (its picks' angle errors summed
// into `angle_sum` and counted in `picks`); `on_frame` after the reset and every step.
EpisodeRecord act_episode(sim::PickingEnv& env, agents::Agent& agent, std::int64_t episode,
                          std::uint64_t seed, bool deterministic,
                          const std::function<void(const sim::PickingEnv&)>& on_frame,
                          double& angle_sum, int& picks) {
  EpisodeRecord rec;
  rec.episode = episode;
  rec.seed = seed;
  const auto& o = env.reset(seed);
  std::vector<float> obs(o.begin(), o.end());
  std::vector<float> action(static_cast<std::size_t>(env.action_size()));
  if (on_frame) on_frame(env);
  double ep_angle = 0;
  int ep_picks = 0;
  while (true) {
    agent.act(obs, action, deterministic);
    const sim::StepResult& r = env.step(action);
    ++rec.steps;
    rec.episode_return += r.reward;
    for (double e : r.pick_angle_errors_rad) {
      ep_angle += e;
      ++ep_picks;
    }
    if (on_frame) on_frame(env);
    if (r.terminated || r.truncated) {
      record_ending(rec, r, env.target_count());
      break;
    }
    obs.assign(r.observation.begin(), r.observation.end());
  }
  rec.mean_angle_error = ep_picks > 0 ? ep_angle / ep_picks : std::nan("");
  angle_sum += ep_angle;
  picks += ep_picks;
  return rec;
}

}  // namespace

EvalResult evaluate_run(const fs::path& run_dir, int episodes, bool deterministic,
                        std::uint64_t seed, const std::string& scene_override) {
  if (episodes < 1) throw InputError("--episodes must be at least 1");
  auto run = load_run(run_dir, seed, scene_override);
  EvalResult out;
  std::mt19937_64 seeds(seed);
  double angle_sum = 0, steps_sum = 0, return_sum = 0;
  int picks_total = 0, angle_count = 0;
  for (int ep = 0; ep < episodes; ++ep) {
    const EpisodeRecord rec = act_episode(*run->env, *run->agent, ep, seeds(), deterministic, {},
                                          angle_sum, angle_count);
    picks_total += rec.picks;
    steps_sum += rec.steps;
    return_sum += rec.episode_return;
    out.successes += rec.success ? 1 : 0;
    out.records.push_back(rec);
  }
  out.episodes = episodes;
  out.success_rate = static_cast<double>(out.successes) / episodes;
  out.picks_per_episode = static_cast<double>(picks_total) / episodes;
  out.mean_angle_error = angle_count > 0 ? angle_sum / angle_count : std::nan("");
  out.mean_steps = steps_sum / episodes;
  out.mean_return = return_sum / episodes;
  return out;
}

EpisodeRecord replay_episode(const fs::path& run_dir, std::int64_t episode, bool deterministic,
                             const std::function<void(const sim::PickingEnv&)>& on_frame,
                             const fs::path& checkpoint) {
  // The episode's seed, from episodes.csv.
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    throw InputError(run_dir.string() + ": no such run directory");
  const fs::path episodes_csv = run_dir / kEpisodesFile;
  std::optional<std::uint64_t> seed;
  const auto rows = read_episodes(episodes_csv);
  for (const auto& r : rows)
    if (r.episode == episode) seed = r.seed;
  if (!seed) {
    throw InputError(episodes_csv.string() + ": no episode " + std::to_string(episode) +
                     " (the run has " + std::to_string(rows.size()) + " ended episodes)");
  }
  auto run = load_run(run_dir, *seed, "", checkpoint);
  double angle_sum = 0;
  int picks = 0;
  return act_episode(*run->env, *run->agent, episode, *seed, deterministic, on_frame, angle_sum,
                     picks);
}

}  // namespace fragaria::rl
