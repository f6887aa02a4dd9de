// `fragaria tui [--scene FILE] [--config FILE] [--run DIR]`: the workbench's terminal UI
// (live dashboard, live tuning, scene editor) on a training run; `fragaria tui --watch DIR`
// shows a run that another process writes; and
// `fragaria scene edit FILE`: the same UI opened on the scene editor, with no run until
// "train on this scene" starts one. Registered after add_scene_command, which owns `scene`.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "app/tui/screen.h"
#include "sim/input/input_error.h"

namespace fragaria::app {
namespace {

struct TuiArgs {
  std::string scene, config, run, algo, watch;
  bool ascii = false;
};

void require_terminal() {
  if (!::isatty(STDIN_FILENO) || !::isatty(STDOUT_FILENO)) {
    throw InputError("the TUI needs a terminal (stdin and stdout are not one)");
  }
}

}  // namespace

void add_tui_command(CLI::App& cli, Runner& run) {
  auto args = std::make_shared<TuiArgs>();
  CLI::App* tui = cli.add_subcommand(
      "tui", "Terminal UI: live training dashboard, live tuning and the scene editor");
  tui->add_option("--scene", args->scene,
                  "Scene file to train on (default: the config's, scenes/four.toml)");
  tui->add_option("--config", args->config, "TOML file with any of the training settings");
  tui->add_option("--run", args->run, "Run directory: resumed if it holds a run, else created");
  tui->add_option("--algo", args->algo, "tqc, tqc+dl2, tqc+gfwn, drfw-tqc, sac or ddpg");
  tui->add_option("--watch", args->watch,
                  "Watch a run directory written elsewhere (read-only; no trainer needed)");
  tui->add_flag("--ascii", args->ascii, "ASCII charts instead of Unicode blocks");
  tui->footer(std::string("Keys: ? in the TUI lists them all. Terminal of at least ") +
              std::to_string(tui::kMinColumns) + "x" + std::to_string(tui::kMinRows) +
              ".\ntraining: " + (tui::training_available() ? "available" : "not built in"));
  tui->callback([args, &run] {
    run = [args] {
      require_terminal();
      tui::ScreenOptions o;
      o.request = {args->scene, args->config, args->run, args->algo, {}};
      o.start_training = args->watch.empty();
      o.watch_dir = args->watch;
      o.ascii = args->ascii;
      // The editor tab shows the scene being trained on.
      // (a watched run's own scene when none is given).
      o.scene_file = args->scene;
      if (o.scene_file.empty() && args->watch.empty() && args->config.empty() &&
          std::filesystem::exists("scenes/four.toml")) {
        o.scene_file = "scenes/four.toml";
      }
      return tui::run_screen(o);
    };
  });

  CLI::App* scene = cli.get_subcommand("scene");
  auto file = std::make_shared<std::string>();
  auto ascii = std::make_shared<bool>(false);
  CLI::App* edit = scene->add_subcommand(
      "edit", "Edit a scene's layout in the terminal (top and side views); w saves the TOML");
  edit->add_option("FILE", *file, "the scene file")->required();
  edit->add_flag("--ascii", *ascii, "ASCII only");
  edit->callback([&run, file, ascii] {
    run = [file, ascii] {
      require_terminal();
      tui::ScreenOptions o;
      o.start_training = false;
      o.scene_file = *file;
      o.open_editor = true;
      o.ascii = *ascii;
      o.request.scene_file = *file;
      return tui::run_screen(o);
    };
  });
}

}  // namespace fragaria::app
