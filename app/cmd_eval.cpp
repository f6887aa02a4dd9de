// fragaria eval: the trained actor of a run, without learning.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "rl/experiment/evaluation.h"
#include "rl/experiment/trainer.h"

namespace fragaria::app {

void add_eval_command(CLI::App& cli, Runner& run) {
  struct Options {
    std::string run_dir, scene;
    int episodes = 20;
    bool deterministic = false;
    std::uint64_t seed = 12345;
    bool per_episode = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand("eval", "Run a trained actor without learning and report how it picks");
  cmd->add_option("--run", o->run_dir, "Run directory with a checkpoint")->required();
  cmd->add_option("--episodes", o->episodes, "Episodes to run")
      ->check(integer_at_least(1, "episodes"));
  cmd->add_flag("--deterministic", o->deterministic, "Use the mean action (no sampling)");
  cmd->add_option("--seed", o->seed, "Seed of the evaluation resets")
      ->check(integer_at_least(0, "a seed"));
  cmd->add_option("--scene", o->scene, "Evaluate on another scene file");
  cmd->add_flag("--episodes-table", o->per_episode, "Also print one line per episode");
  cmd->callback([o, &run] {
    run = [o]() -> int {
      const rl::EvalResult r =
          rl::evaluate_run(o->run_dir, o->episodes, o->deterministic, o->seed, o->scene);
      if (o->per_episode) {
        std::printf("episode  picks  steps  success  return  angle_error\n");
        for (const auto& e : r.records) {
          std::printf("%7lld  %d/%d  %5d  %7s  %9.1f  %.4f\n", static_cast<long long>(e.episode),
                      e.picks, e.targets, e.steps, e.success ? "yes" : "no", e.episode_return,
                      e.mean_angle_error);
        }
      }
      std::printf("episodes            %d (%s)\n", r.episodes,
                  o->deterministic ? "deterministic" : "stochastic");
      std::printf("success rate        %.3f (%d of %d)\n", r.success_rate, r.successes, r.episodes);
      std::printf("picks per episode   %.2f\n", r.picks_per_episode);
      if (std::isnan(r.mean_angle_error)) {
        std::printf("mean angle error    - (no picks)\n");
      } else {
        std::printf("mean angle error    %.4f rad\n", r.mean_angle_error);
      }
      std::printf("mean steps          %.1f\n", r.mean_steps);
      std::printf("mean return         %.1f\n", r.mean_return);
      return 0;
    };
  });
}

}  // namespace fragaria::app
