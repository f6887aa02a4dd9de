// The ncurses front end of the TUI: draws a TuiModel and a trainer snapshot ten times a
// second, turns keys into tui_key() calls and carries out the commands (the training
// session, `fragaria render` / `fragaria plot grasp` subprocesses). ncurses is included
// only in screen.cpp.
#pragma once

#include <string>

#include "app/tui/session.h"
#include "app/tui/views.h"

namespace fragaria::app::tui {

struct ScreenOptions {
  SessionRequest request;      // the run to start (or resume)
  bool start_training = true;  // false: `fragaria scene edit` (no run until asked)
  std::string scene_file;      // the scene for the editor tab ("" = none)
  bool open_editor = false;    // start on the editor tab
  bool ascii = false;          // no Unicode charts
  std::string watch_dir;       // watch this run directory (read-only) instead of training
};

// Runs until the user quits. Returns the process exit code. Throws std::invalid_argument
// for a bad scene or configuration before the terminal is taken over.
int run_screen(const ScreenOptions& options);

}  // namespace fragaria::app::tui
