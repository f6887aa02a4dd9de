// fragaria summary: the paper's five metrics of each run (Table 1's per-run values).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/run_groups.h"
#include "rl/analysis/run_log.h"
#include "rl/analysis/table_text.h"
#include "rl/rundir/learner.h"

namespace fragaria::app {

void add_summary_command(CLI::App& cli, Runner& run) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = cli.add_subcommand(
      "summary", "Print AR, PS, AE, FS and TO of each run (the paper's definitions)");
  cmd->add_option("runs", *dirs,
                  "Run directories (ours, or the authors' epoch_stats.csv); a folder of run "
                  "folders stands for them all")
      ->required();
  cmd->footer(
      "AR: mean epoch reward of the last 10 epochs. PS: mean success rate of the last 10 "
      "epochs.\nAE: mean of the cumulative mean angle error (rad) of the last 10 epochs. FS: "
      "step of the\nfirst fully successful episode. TO: truncated episodes in the whole run. "
      "Values round\nhalf away from zero. See docs/statistics.md. Runs with a learner.csv also show "
      "the learner\nat their last epoch: the means of its updates' losses and entropy, alpha and "
      "lambda at\nits end, the updates so far and the epoch's steps/s.");
  cmd->callback([dirs, &run] {
    run = [dirs]() -> int {
      // Read everything first: a bad run is reported before anything is printed.
      std::vector<std::string> names;
      std::vector<rl::RunMetrics> metrics;
      std::vector<std::size_t> epochs;
      std::vector<std::optional<rl::LearnerRow>> learner;  // the last epoch's, if recorded
      std::vector<std::filesystem::path> paths;
      for (const auto& d : *dirs) {
        for (auto& path : runs_of(d, "summary")) paths.push_back(std::move(path));
      }
      // Every run read first: one error names every refused file.
      const std::vector<rl::EpochsLog> logs = read_logs(paths, RunReading::kMetrics, "summary");
      for (std::size_t r = 0; r < paths.size(); ++r) {
        const auto& path = paths[r];
        names.push_back(path.string());
        metrics.push_back(rl::run_metrics(logs[r]));
        epochs.push_back(logs[r].epochs());
        std::error_code ec;
        const std::filesystem::path file = path / rl::kLearnerFile;
        std::vector<rl::LearnerRow> rows;
        if (std::filesystem::is_regular_file(file, ec)) rows = rl::read_learner(file);
        learner.push_back(rows.empty() ? std::nullopt : std::optional(rows.back()));
      }
      std::size_t width = 3;
      for (const auto& n : names) width = std::max(width, n.size());
      std::printf("%-*s  %6s  %12s  %6s  %8s  %8s  %6s\n", static_cast<int>(width), "run", "epochs",
                  "AR", "PS", "AE", "FS", "TO");
      for (std::size_t i = 0; i < names.size(); ++i) {
        const auto& m = metrics[i];
        std::printf("%-*s  %6zu  %12s  %6s  %8s  %8s  %6s\n", static_cast<int>(width),
                    names[i].c_str(), epochs[i], rl::fixed_half_away(m.average_reward, 1).c_str(),
                    rl::fixed_half_away(m.picking_success, 3).c_str(),
                    rl::fixed_half_away(m.angle_error_rad, 4).c_str(),
                    rl::fixed_half_away(m.first_success_steps, 0).c_str(),
                    rl::fixed_half_away(m.timeouts, 0).c_str());
      }
      bool any = false;
      for (const auto& l : learner) any = any || l.has_value();
      if (!any) return 0;
      // The learner at the last epoch (learner.csv): the means of its updates.
      std::printf("\n%-*s  %10s  %10s  %10s  %8s  %8s  %10s  %9s  %8s\n", static_cast<int>(width),
                  "learner", "critic", "actor", "alpha", "entropy", "lambda", "dl2 term",
                  "updates", "steps/s");
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (!learner[i]) {
          std::printf("%-*s  (no learner.csv)\n", static_cast<int>(width), names[i].c_str());
          continue;
        }
        const rl::LearnerRow& l = *learner[i];
        std::printf("%-*s  %10.4g  %10.4g  %10.4g  %8.3f  %8.2g  %10.4g  %9lld  %8.0f\n",
                    static_cast<int>(width), names[i].c_str(), l.critic_loss, l.actor_loss,
                    l.alpha, l.entropy, l.lambda, l.dl2_term, static_cast<long long>(l.updates),
                    l.steps_per_s);
      }
      return 0;
    };
  });
}

}  // namespace fragaria::app
