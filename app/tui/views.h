// The TUI's screens drawn into a Canvas from the model and the trainer's snapshot: the tab
// bar, the run's header line, the dashboard (layout.h places its panels), the scene editor,
// the status line and the dialogs on top. Pure drawing: no terminal, no trainer, so tests
// draw every panel and dialog at any size and read the text back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/tui/canvas.h"
#include "app/tui/charts.h"
#include "app/tui/tui_model.h"
#include "rl/experiment/trainer.h"

namespace fragaria::app::tui {

// One run the TUI holds, for the runs tab.
struct RunFacts {
  const rl::TrainerSnapshot* snap = nullptr;
  bool current = false;       // the one the dashboard shows
  bool controllable = true;   // false: watched
  std::string fork_parent;     // a fork: its parent's folder name ("" for a run not forked)
  std::int64_t fork_step = -1;  // ... and the step it was forked at
};

// What the views know besides the model: the attached run and how it is attached.
struct ViewFacts {
  const rl::TrainerSnapshot* snap = nullptr;  // null: no run attached
  bool controllable = true;                   // false: a watched run (read-only)
  bool training_available = true;             // this build can train
  bool unicode = true;                        // Unicode charts; ASCII otherwise
  std::string scene_file;                     // the run's scene (the new-run dialog shows it)
  // The step of the run's newest checkpoint on disk; none: the run cannot be resumed yet.
  std::optional<std::int64_t> checkpoint_step;
  std::vector<RunFacts> runs;  // every run held, in the order they started
};

// The screen's regions: tab bar (row 0), header (row 1), body, status line (last row).
Rect body_rect(const Canvas& canvas);

// Everything for the model's tab and overlay. The body of the parameter tab is left blank
// (the front end draws it). Returns where the dialog on top went (empty: none). A canvas
// smaller than kMinColumns x kMinRows gets the size it needs instead.
Rect draw_screen(Canvas& canvas, const TuiModel& model, const ViewFacts& facts);

void draw_dashboard(Canvas& canvas, const Rect& body, const TuiModel& model,
                    const ViewFacts& facts);
void draw_editor(Canvas& canvas, const Rect& body, const SceneEditor& editor);
// The runs tab: a list like htop's (run, algorithm, step, epoch, PS, AR, state) and the
// success rate and reward of every run overlaid, each run in its own glyph and colour.
void draw_runs(Canvas& canvas, const Rect& body, const TuiModel& model, const ViewFacts& facts);
// The glyph and colour of the i-th run (0-based) in the overlaid charts.
ChartSeries run_style(int index);
// The dialog of model.overlay; returns its rectangle (empty for Overlay::None).
Rect draw_dialog(Canvas& canvas, const TuiModel& model, const ViewFacts& facts);

// The event log's lines for `width` columns: each event formatted (format_event) and
// wrapped, continuation lines indented; oldest first.
struct LogLine {
  std::string text;
  bool error = false;  // an "error" event
};
std::vector<LogLine> event_log_lines(const rl::TrainerSnapshot& snap, int width);

// A run's epochs as a chart series, with the epochs of its live changes.
enum class EpochMetric { SuccessRate, Reward };
ChartSeries epoch_series(const rl::TrainerSnapshot& snap, EpochMetric metric);

// "running", "paused", ...
const char* run_state_name(rl::RunState state);
// One number through a printf format ("%.1f").
std::string format_number(const char* format, double value);

inline constexpr int kMinColumns = 80;
inline constexpr int kMinRows = 24;

}  // namespace fragaria::app::tui
