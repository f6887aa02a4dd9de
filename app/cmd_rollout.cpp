// `fragaria rollout --scene FILE --policy scripted|random --episodes N --seed S [--json]`:
// runs whole episodes of the picking environment with a non-learning policy and prints,
// per episode, the picks, steps, return and mean angle error at the picks.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "sim/picking_env.h"
#include "sim/scene_file.h"
#include "sim/scripted_policy.h"

namespace fragaria::app {
namespace {

struct RolloutOptions {
  std::string scene;
  std::string policy = "scripted";
  int episodes = 1;
  std::uint64_t seed = 0;
  bool json = false;
};

struct EpisodeSummary {
  int picks = 0;
  int targets = 0;
  int steps = 0;
  double episode_return = 0.0;
  double angle_error_sum = 0.0;
  bool success = false;
  bool truncated = false;
  bool failed_grasp = false;
  double mean_angle_error() const { return picks > 0 ? angle_error_sum / picks : NAN; }
};

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int run_rollout(const RolloutOptions& o) {
  const sim::SceneSpec spec = sim::load_scene(o.scene);
  // The scene's [reward] and [grasp] over the defaults, as a run on the scene starts.
  sim::PickingEnv env(spec, sim::scene_env_params(spec));
  sim::ScriptedPolicy scripted(env);
  std::mt19937_64 rng(o.seed);  // the random policy's own generator
  const float limit = static_cast<float>(env.params().action_limit_rad);
  std::uniform_real_distribution<float> uniform(-limit, limit);

  std::vector<EpisodeSummary> episodes;
  std::vector<float> action(env.action_size());
  for (int e = 0; e < o.episodes; ++e) {
    std::vector<float> obs = env.reset(o.seed + static_cast<std::uint64_t>(e));
    EpisodeSummary s;
    s.targets = env.target_count();
    const sim::StepResult* r = nullptr;
    do {
      if (o.policy == "scripted") {
        scripted.act(obs, action);
      } else {
        for (auto& a : action) a = uniform(rng);
      }
      r = &env.step(action);
      obs = r->observation;
      s.episode_return += r->reward;
      for (double err : r->pick_angle_errors_rad) s.angle_error_sum += err;
    } while (!r->terminated && !r->truncated);
    s.picks = r->picked_total;
    s.steps = r->step_index;
    s.success = r->success;
    s.truncated = r->truncated;
    s.failed_grasp = r->failed_grasp;
    episodes.push_back(s);
    if (!o.json)
      std::printf(
          "episode %d  seed %llu  picks %d/%d  steps %d  return %.2f  mean angle error %s rad%s\n",
          e, static_cast<unsigned long long>(o.seed + e), s.picks, s.targets, s.steps,
          s.episode_return, number(s.mean_angle_error()).c_str(),
          s.success     ? "  success"
          : s.truncated ? "  truncated"
                        : "  failed grasp");
  }
  int successes = 0;
  double returns = 0.0;
  for (const auto& s : episodes) {
    successes += s.success ? 1 : 0;
    returns += s.episode_return;
  }
  if (o.json) {
    std::printf("{\"scene\": \"%s\", \"policy\": \"%s\", \"seed\": %llu, \"episodes\": [",
                o.scene.c_str(), o.policy.c_str(), static_cast<unsigned long long>(o.seed));
    for (std::size_t i = 0; i < episodes.size(); ++i) {
      const auto& s = episodes[i];
      std::printf(
          "%s\n  {\"episode\": %zu, \"seed\": %llu, \"picks\": %d, \"targets\": %d, \"steps\": %d, "
          "\"return\": %s, \"mean_angle_error_rad\": %s, \"success\": %s, \"truncated\": %s, "
          "\"failed_grasp\": %s}",
          i ? "," : "", i, static_cast<unsigned long long>(o.seed + i), s.picks, s.targets, s.steps,
          number(s.episode_return).c_str(), number(s.mean_angle_error()).c_str(),
          s.success ? "true" : "false", s.truncated ? "true" : "false",
          s.failed_grasp ? "true" : "false");
    }
    std::printf("],\n \"successes\": %d, \"mean_return\": %s}\n", successes,
                number(returns / static_cast<double>(episodes.size())).c_str());
  } else {
    std::printf("%d of %d episodes picked every target; mean return %.2f\n", successes,
                static_cast<int>(episodes.size()), returns / static_cast<double>(episodes.size()));
  }
  return 0;
}

}  // namespace

void add_rollout_command(CLI::App& cli, Runner& run) {
  auto o = std::make_shared<RolloutOptions>();
  CLI::App* cmd = cli.add_subcommand(
      "rollout", "Run episodes with the scripted picker or random actions and print their outcome");
  cmd->add_option("--scene", o->scene, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--policy", o->policy, "scripted (DLS inverse kinematics) or random")
      ->check(CLI::IsMember({"scripted", "random"}))
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "number of episodes")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the first episode (episode i uses seed + i)")
      ->check(integer_at_least(0, "a seed"))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON document instead of text");
  cmd->callback([&run, o] { run = [o] { return run_rollout(*o); }; });
}

}  // namespace fragaria::app
