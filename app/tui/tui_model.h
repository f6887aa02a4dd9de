// The whole TUI as a plain model: which tab is shown (dashboard, parameters, the runs
// held, scene editor), the overlays (help, the quit question, the new-run chooser), the parameter
// panel and the scene editor. tui_key() is the one update function: a key in, the new
// state and the commands for the host (the trainer session, the renderer) out. The
// ncurses front end only draws this state and carries out the commands.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/tui/layout.h"
#include "app/tui/params_panel.h"
#include "app/tui/scene_editor.h"

namespace fragaria::app::tui {

enum class Tab { Dashboard, Params, Runs, Scene };
enum class Overlay { None, Help, QuitConfirm, NewRun };

// What the host must do after a key.
struct Command {
  enum class Kind {
    Quit,  // end the TUI; `checkpoint`: checkpoint the run first
    TogglePause,
    SingleStep,
    Checkpoint,
    RenderFrame,   // `fragaria render` of the run's scene to a PNG
    GraspPlot,     // `fragaria plot grasp` of the run to a PNG
    NewRun,        // start `algo` (on `scene`, with `changes` as its settings); then stop the
                   // current run with a checkpoint unless `keep_running`
    ShowRun,       // show run `run` (the runs tab's order) on the dashboard and panel
    StopRun,       // stop run `run` with a checkpoint (it stays listed)
    ForkRun,       // fork the shown run at its step (a new run beside it, shown), with
                   // `changes` (the panel's typed values) applied at the fork
    ApplyParams,   // send `changes` to the running trainer
    SaveScene,     // the editor saved (done in the model); nothing else to do
    PreviewScene,  // render the editor's layout as it is (unsaved, problems marked) to a PNG
    TrainOnScene,  // start a run on the editor's (saved) scene file
  };
  Command(Kind k, bool checkpoint_first = false, std::string algorithm = {})
      : kind(k), checkpoint(checkpoint_first), algo(std::move(algorithm)) {}
  Kind kind;
  bool checkpoint = false;
  std::string algo;
  std::string scene;  // NewRun: the scene file to train on ("" = the current run's scene)
  std::vector<std::pair<std::string, std::string>> changes;
  bool keep_running = false;  // NewRun: the current run goes on beside the new one
  int run = -1;               // ShowRun, StopRun
};

// A live change the trainer reported applying (a "param" line of events.jsonl).
struct AppliedChange {
  std::int64_t step = 0;
  std::string key, value, previous;  // previous: "" when the line does not say
};

struct TuiModel {
  Tab tab = Tab::Dashboard;
  Overlay overlay = Overlay::None;
  bool has_session = false;  // a training run is attached
  bool paused = false;       // as last requested
  ParamPanel params;  // made from the run's settings once a run is attached
  std::vector<AppliedChange> applied_changes;  // the run's, oldest first (the host adds them)
  std::optional<SceneEditor> editor;
  std::vector<std::string> algorithms{"drfw-tqc", "tqc", "tqc+dl2", "tqc+gfwn", "sac", "ddpg"};
  int new_run_choice = 0;
  std::string new_run_scene;  // set by "train on this scene", else "" (the current scene)
  bool new_run_keep_values = true;    // the new run starts with this run's panel values
  bool new_run_keep_running = false;  // and this run goes on beside it
  int run_count = 0;    // runs the TUI holds (the host keeps it current)
  int current_run = 0;  // the one shown on the dashboard and the panel
  int run_choice = 0;   // the runs tab's cursor
  int event_scroll = 0;       // lines scrolled back in the event log
  int event_lines = 0;        // lines the event log holds (the host keeps it current)
  std::optional<Panel> zoomed;  // the dashboard panel shown full-screen, if any
  double smoothing = 0.0;       // EMA weight of the dashboard charts (0: raw bars only)
  int help_scroll = 0;
  std::string status;  // the last message of the status line
};

// The key help: one line per key, grouped by where it works ("" lines separate groups).
// Every key tui_key handles is in it.
const std::vector<std::string>& help_lines();

// One key press. Commands come back in the order the host must run them.
std::vector<Command> tui_key(TuiModel& model, int key);

// The chart smoothing weights `<` and `>` step through (TensorBoard's slider, in steps).
inline constexpr double kSmoothingSteps[] = {0.0, 0.3, 0.6, 0.8, 0.9, 0.95};

// The values a new run takes with "keep the tuned values": every field of the panel this
// run can change, at its applied value.
std::vector<std::pair<std::string, std::string>> kept_values(const ParamPanel& panel);

// True when a text field takes the keys (global letters are typed, not commands).
bool typing(const TuiModel& model);

const char* tab_name(Tab tab);

}  // namespace fragaria::app::tui
