// fragaria: the one executable. Parses the command line, runs the chosen
// subcommand, and maps failures to exit codes: 0 ok, 2 bad input (fragaria::InputError, a
// command-line parse error, a path the user gave that cannot be used), 1 anything else
// (an internal fault: std::invalid_argument from an invariant is one too).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "app/suggest.h"
#include "sim/input/input_error.h"

int main(int argc, char** argv) {
  CLI::App cli{"fragaria: a workbench for robotic strawberry picking with reinforcement learning"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", "fragaria 0.1.0");

  fragaria::app::Runner run;
  fragaria::app::add_scene_command(cli, run);
  fragaria::app::add_train_command(cli, run);
  fragaria::app::add_eval_command(cli, run);
  fragaria::app::add_report_command(cli, run);
  fragaria::app::add_summary_command(cli, run);
  fragaria::app::add_rescore_command(cli, run);
  fragaria::app::add_schedule_command(cli, run);
  fragaria::app::add_rollout_command(cli, run);
  fragaria::app::add_render_command(cli, run);
  fragaria::app::add_plot_command(cli, run);
  fragaria::app::add_tui_command(cli, run);
  fragaria::app::add_sweep_command(cli, run);

  // A mistyped command is named, with the nearest one, before CLI11 calls it an argument.
  if (const std::string unknown = fragaria::app::unknown_command_message(cli, argc, argv);
      !unknown.empty()) {
    std::fprintf(stderr, "fragaria: %s\n", unknown.c_str());
    return 2;
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!run) return 0;
  try {
    return run();
  } catch (const fragaria::InputError& e) {
    // Bad input, stopped where it entered: the message names the file, key and value.
    std::fprintf(stderr, "fragaria: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be created or written (an output under /proc, a
    // read-only folder, ...).
    std::string paths = e.path1().string();
    if (!e.path2().empty()) paths += ", " + e.path2().string();
    std::fprintf(stderr, "fragaria: %s: %s\n", paths.c_str(), e.code().message().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fragaria: error: %s\n", e.what());
    return 1;
  }
}
