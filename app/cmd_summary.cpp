// fragaria summary: the paper's five metrics of each run (Table 1's per-run values).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "rl/analysis/run_log.h"

namespace fragaria::app {

void add_summary_command(CLI::App& cli, Runner& run) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = cli.add_subcommand(
      "summary", "Print AR, PS, AE, FS and TO of each run (the paper's definitions)");
  cmd->add_option("runs", *dirs, "Run directories (ours, or the authors' epoch_stats.csv)")
      ->required();
  cmd->footer(
      "AR: mean epoch reward of the last 10 epochs. PS: mean success rate of the last 10 "
      "epochs.\nAE: final cumulative mean angle error (rad). FS: step of the first fully "
      "successful\nepisode. TO: truncated episodes in the whole run.");
  cmd->callback([dirs, &run] {
    run = [dirs]() -> int {
      // Read everything first: a bad run is reported before anything is printed.
      std::vector<rl::RunMetrics> metrics;
      std::vector<std::size_t> epochs;
      for (const auto& d : *dirs) {
        const rl::RunLog log = rl::read_run(d);
        metrics.push_back(rl::run_metrics(log));
        epochs.push_back(log.epochs());
      }
      std::size_t width = 3;
      for (const auto& d : *dirs) width = std::max(width, d.size());
      std::printf("%-*s  %6s  %12s  %6s  %8s  %8s  %6s\n", static_cast<int>(width), "run",
                  "epochs", "AR", "PS", "AE", "FS", "TO");
      for (std::size_t i = 0; i < dirs->size(); ++i) {
        const auto& m = metrics[i];
        std::printf("%-*s  %6zu  %12.1f  %6.3f  %8.4f  %8.0f  %6.0f\n", static_cast<int>(width),
                    (*dirs)[i].c_str(), epochs[i], m.average_reward, m.picking_success,
                    m.angle_error_rad, m.first_success_steps, m.timeouts);
      }
      return 0;
    };
  });
}

}  // namespace fragaria::app
