#include "rl/experiment/replay.h"

#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include "rl/experiment/experiment_config.h"
#include "rl/experiment/run_files.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/layout.h"
#include "sim/picking_env.h"
#include "sim/scene_file.h"

namespace fragaria::rl {
namespace fs = std::filesystem;

namespace {

void require_run(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    throw std::invalid_argument(run_dir.string() + ": no such run directory");
  if (!fs::is_regular_file(run_dir / kConfigFile, ec))
    throw std::invalid_argument(run_dir.string() + ": not a run directory (no config.toml)");
}

// The scene as the run named it: as given, else beside the run directory's parent (a
// relative name from the folder the run was started in).
fs::path scene_of(const std::string& scene, const fs::path& run_dir) {
  const fs::path p(scene);
  std::error_code ec;
  if (p.is_absolute() || fs::exists(p, ec)) return p;
  const fs::path beside = fs::absolute(run_dir, ec).parent_path().parent_path() / p;
  return fs::exists(beside, ec) ? beside : p;
}

void apply_reward_and_grasp(sim::PickingEnv& env, const ExperimentConfig& c) {
  env.set_reward_params(c.env.reward);
  env.set_grasp_params(c.env.grasp);
}

std::string number(double v) { return std::isnan(v) ? "none" : format_number(v); }

}  // namespace

void record_ending(EpisodeRecord& e, const sim::StepResult& r, int targets) {
  e.picks = r.picked_total;
  e.targets = targets;
  e.success = r.success;
  e.terminated = r.terminated;
  e.truncated = r.truncated;
  for (int k = 0; k < 3; ++k) {
    e.ee[k] = r.end_effector_m[k];
    e.target[k] = r.target_m[k];
  }
  e.grasp_correct = r.final_grasp_correct;
}

void add_step_sums(EpisodeRecord& e, const sim::StepResult& r) {
  e.episode_return += r.reward;
  e.r_dis += r.terms.distance;
  e.r_tru += r.terms.truncation;
  e.r_col += r.terms.collision;
  e.r_suc += r.terms.success;
  e.factors += r.factors;
  add_touch_steps(r.contacts, e.touch_steps);
}

EpisodeRecord replay_actions(const fs::path& run_dir, const EpisodeActions& record,
                             const FrameFn& on_frame) {
  require_run(run_dir);
  BoundConfig bound;
  bound.settings.load_toml_file(run_dir / kConfigFile);
  agents::apply_variant_flags(bound.config.train.algo, bound.config.agent);
  const std::string origin = (run_dir / kActionsFile).string() + ", episode " +
                             std::to_string(record.episode);
  for (const auto& [key, value] : record.start_settings) bound.settings.set(key, value, origin);
  const ExperimentConfig& c = bound.config;
  const sim::SceneSpec scene = sim::load_scene(scene_of(c.train.scene, run_dir));
  sim::PickingEnv env(scene, c.env, static_cast<std::uint64_t>(c.train.seed));
  if (record.action_size != env.action_size())
    throw std::invalid_argument(origin + ": " + std::to_string(record.action_size) +
                                " joints an action, the scene's arm has " +
                                std::to_string(env.action_size()));

  EpisodeRecord out;
  out.episode = record.episode;
  out.seed = record.seed;
  out.start_step = record.start_step;
  env.reset(record.seed);
  if (on_frame) on_frame(env);
  const int steps = record.steps();
  const auto n = static_cast<std::size_t>(record.action_size);
  std::size_t next_change = 0;
  double angle_sum = 0;
  int angle_count = 0;
  for (int i = 0; i < steps; ++i) {
    // A change at episode step i applied before the action with index i.
    bool changed = false;
    while (next_change < record.changes.size() && record.changes[next_change].episode_step <= i) {
      const auto& ch = record.changes[next_change++];
      bound.settings.set(ch.key, ch.value, origin);
      changed = true;
    }
    if (changed) apply_reward_and_grasp(env, c);
    const sim::StepResult& r =
        env.step(std::span<const float>(record.actions.data() + static_cast<std::size_t>(i) * n, n));
    ++out.steps;
    add_step_sums(out, r);
    for (const double a : r.pick_angle_errors_rad) {
      angle_sum += a;
      ++angle_count;
    }
    record_ending(out, r, env.target_count());
    if (on_frame) on_frame(env);
    if ((r.terminated || r.truncated) && i + 1 < steps)
      throw ReplayMismatch(origin + ": the replay ended at step " + std::to_string(i + 1) +
                           ", the record holds " + std::to_string(steps) + " actions");
  }
  out.mean_angle_error = angle_count > 0 ? angle_sum / angle_count : std::nan("");
  return out;
}

EpisodeRecord replay_recorded_episode(const fs::path& run_dir, std::int64_t episode,
                                      const FrameFn& on_frame) {
  require_run(run_dir);
  const fs::path episodes_csv = run_dir / kEpisodesFile;
  const std::vector<EpisodeRecord> rows = read_episodes(episodes_csv);
  const EpisodeRecord* row = nullptr;
  for (const auto& r : rows)
    if (r.episode == episode) row = &r;
  if (!row)
    throw std::invalid_argument(episodes_csv.string() + ": no episode " + std::to_string(episode) +
                                " (the run has " + std::to_string(rows.size()) +
                                " ended episodes" +
                                (rows.empty() ? std::string()
                                              : ", 0 to " + std::to_string(rows.back().episode)) +
                                ")");
  const fs::path actions_file = run_dir / kActionsFile;
  std::error_code ec;
  if (!fs::exists(actions_file, ec))
    throw std::invalid_argument(run_dir.string() + ": no " + std::string(kActionsFile) +
                                " (the run was made before episodes were recorded); `render "
                                "--run DIR --episode N --checkpoint` runs the reset with an actor");
  const auto record = find_episode_actions(actions_file, episode);
  if (!record)
    throw std::invalid_argument(actions_file.string() + ": episode " + std::to_string(episode) +
                                " is not recorded (it ended before a resume from a checkpoint "
                                "written before episodes were recorded)");
  const EpisodeRecord got = replay_actions(run_dir, *record, on_frame);

  const std::string what = "episode " + std::to_string(episode) + " of " + run_dir.string();
  const auto differs = [&](const std::string& field, const std::string& recorded,
                           const std::string& replayed) {
    throw ReplayMismatch(what + ": the replay differs from episodes.csv in " + field +
                         " (recorded " + recorded + ", replayed " + replayed +
                         "): the scene file, the build or the record changed since the run");
  };
  if (record->seed != row->seed)
    differs("seed", std::to_string(row->seed), std::to_string(record->seed) + " in actions.bin");
  if (got.steps != row->steps) differs("steps", std::to_string(row->steps), std::to_string(got.steps));
  if (got.episode_return != row->episode_return)
    differs("return", format_number(row->episode_return), format_number(got.episode_return));
  if (got.picks != row->picks) differs("picks", std::to_string(row->picks), std::to_string(got.picks));
  if (got.targets != row->targets)
    differs("targets", std::to_string(row->targets), std::to_string(got.targets));
  if (got.success != row->success || got.terminated != row->terminated ||
      got.truncated != row->truncated) {
    const auto how = [](const EpisodeRecord& e) {
      return std::string(e.success ? "success" : e.terminated ? "terminated"
                                                : e.truncated ? "truncated" : "running");
    };
    differs("how it ended", how(*row), how(got));
  }
  for (int k = 0; k < 3; ++k) {
    if (got.ee[k] != row->ee[k])
      differs(std::string("ee_") + "xyz"[k], format_number(row->ee[k]), format_number(got.ee[k]));
    if (got.target[k] != row->target[k])
      differs(std::string("target_") + "xyz"[k], format_number(row->target[k]),
              format_number(got.target[k]));
  }
  if (got.grasp_correct != row->grasp_correct)
    differs("grasp_correct", row->grasp_correct ? "1" : "0", got.grasp_correct ? "1" : "0");
  const bool both_none = std::isnan(got.mean_angle_error) && std::isnan(row->mean_angle_error);
  if (!both_none && got.mean_angle_error != row->mean_angle_error)
    differs("angle_error", number(row->mean_angle_error), number(got.mean_angle_error));
  return got;
}

}  // namespace fragaria::rl
