// fragaria schedule: a run's live changes (events.jsonl) as a --schedule file, so that
// `train --config RUN/config.toml --schedule FILE` trains the same run again.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "rl/experiment/live_params.h"
#include "rl/experiment/run_files.h"
#include "rl/rundir/events.h"
#include "rl/rundir/layout.h"
#include "sim/input/input_error.h"

namespace fragaria::app {

void add_schedule_command(CLI::App& cli, Runner& run) {
  struct Options {
    std::string run_dir, out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = cli.add_subcommand(
      "schedule",
      "Write a run's live changes as a --schedule file: train --config RUN/config.toml "
      "--schedule FILE reproduces the run");
  cmd->add_option("--run", o->run_dir, "Run directory (its events.jsonl)")->required();
  cmd->add_option("--out", o->out, "Schedule file to write (default: print it)");
  cmd->callback([o, &run] {
    run = [o]() -> int {
      namespace fs = std::filesystem;
      std::error_code ec;
      if (!fs::is_directory(o->run_dir, ec))
        throw InputError(o->run_dir + ": no such run directory");
      if (!fs::exists(fs::path(o->run_dir) / rl::kConfigFile, ec))
        throw InputError(o->run_dir + ": not a run directory (no " +
                         std::string(rl::kConfigFile) + ")");
      const auto changes = rl::read_live_changes(o->run_dir);
      const std::string text = rl::format_schedule(
          changes, "the live changes of " + o->run_dir + " (fragaria schedule); train --config " +
                       (fs::path(o->run_dir) / rl::kConfigFile).string() +
                       " --schedule THIS --out NEW trains the run again");
      if (o->out.empty()) {
        std::fputs(text.c_str(), stdout);
        return 0;
      }
      rl::write_file_atomic(o->out, text);
      std::printf("wrote %s (%zu live change%s)\n", o->out.c_str(), changes.size(),
                  changes.size() == 1 ? "" : "s");
      return 0;
    };
  });
}

}  // namespace fragaria::app
