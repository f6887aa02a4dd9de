// fragaria rescore: what a run's recorded episodes would have returned under other reward
// weights, and how their ranking by return changes (episode_terms.csv; nothing is run).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "rl/experiment/rescore.h"
#include "rl/experiment/run_files.h"
#include "sim/input/settings.h"

namespace fragaria::app {

void add_rescore_command(CLI::App& cli, Runner& run) {
  struct Options {
    std::string run_dir;
    std::vector<std::string> set;
    int last = 20;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand(
      "rescore", "Re-score a run's recorded episodes under other reward weights (nothing is run)");
  cmd->add_option("--run", o->run_dir, "Run directory (its episode_terms.csv)")->required();
  cmd->add_option("--set", o->set,
                  "A weight to change, key=value (reward.delta1, delta2, delta3, d_phi_m, "
                  "truncation_penalty, success_reward, ...); repeatable");
  cmd->add_option("--last", o->last, "Re-score the last N recorded episodes (0: all)")
      ->check(integer_at_least(0, "a number of episodes"))
      ->capture_default_str();
  cmd->callback([o, &run] {
    run = [o]() -> int {
      std::vector<std::pair<std::string, std::string>> changes;
      for (const auto& s : o->set) changes.push_back(input::split_assignment(s, "--set"));
      const rl::RunRescore r = rl::rescore_run(o->run_dir, changes, o->last);
      const auto& res = r.result;
      std::printf("%zu of %lld recorded episodes of %s, the run's weights", res.episodes.size(),
                  static_cast<long long>(r.recorded_episodes), o->run_dir.c_str());
      for (const auto& [k, v] : changes) std::printf(", %s = %s", k.c_str(), v.c_str());
      std::printf("\n");
      if (res.episodes.empty()) {
        std::printf("no episode has ended yet\n");
        return 0;
      }
      std::printf("%8s %14s %14s %12s %6s\n", "episode", "recorded", "re-scored", "change",
                  "rank");
      bool any_other = false;
      for (const auto& e : res.episodes) {
        any_other |= e.other_weights;
        std::printf("%8lld %14.3f%s %13.3f %+12.3f %3d->%-3d\n", static_cast<long long>(e.episode),
                    e.recorded, e.other_weights ? "*" : " ", e.rescored, e.rescored - e.recorded,
                    e.rank_before, e.rank_after);
      }
      std::printf("mean return %.3f -> %.3f (%+.3f); %d of %zu episodes change rank, Spearman's "
                  "rho %.3f\n",
                  res.mean_recorded, res.mean_rescored, res.mean_rescored - res.mean_recorded,
                  res.moved, res.episodes.size(), res.spearman_rho);
      if (any_other)
        std::printf("* recorded under other weights (a live change came after or during it); "
                    "its re-score uses the run's weights now\n");
      return 0;
    };
  });
}

}  // namespace fragaria::app
