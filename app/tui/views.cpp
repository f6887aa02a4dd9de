// The screen around the panels: tab bar, header line, status line, the size message.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/tui/charts.h"
#include "app/tui/views.h"
#include "rl/experiment/progress.h"

namespace fragaria::app::tui {
namespace {

void draw_tabs(Canvas& cv, const TuiModel& model) {
  int col = 0;
  cv.text(0, col, " fragaria ", 10, {Color::Accent, attr::kBold});
  col += 11;
  const int count = model.editor ? 4 : 3;
  for (int i = 0; i < count; ++i) {
    const Tab t = static_cast<Tab>(i);
    const std::string name = std::string(" ") + tab_name(t) + " ";
    cv.text(0, col, name, cv.width() - col,
            t == model.tab ? Style{Color::Default, attr::kReverse | attr::kBold} : kNormal);
    col += static_cast<int>(name.size()) + 1;
  }
  const std::string hint = "Tab panels  ? help  q quit";
  const int hint_col = cv.width() - static_cast<int>(hint.size()) - 1;
  if (hint_col > col) cv.text(0, hint_col, hint, static_cast<int>(hint.size()), kDimStyle);
}

void draw_header(Canvas& cv, const TuiModel& model, const ViewFacts& facts) {
  std::string line;
  if (!facts.snap) {
    line = facts.training_available ? "no training run: t (or n) starts one"
                                    : "no training run (this build has no trainer)";
  } else {
    const auto& snap = *facts.snap;
    const auto& p = snap.progress;
    const double eta = rl::eta_seconds(p);
    const std::string scene = std::filesystem::path(snap.scene).filename().string();
    const std::string state = !facts.controllable ? "watching"
                              : model.paused && snap.state == rl::RunState::Running
                                  ? "pausing"
                                  : run_state_name(snap.state);
    // While paused (or stopped) the last rates would be stale: none are shown.
    const bool moving = !model.paused && snap.state == rl::RunState::Running && facts.controllable;
    std::ostringstream s;
    s << snap.algo << " on " << scene << "  seed " << snap.seed << "  " << state << "  step "
      << p.step << "/" << p.total_steps << "  epoch " << p.epoch << "/" << p.epochs;
    if (moving)
      s << "  " << format_number("%.0f", p.steps_per_s) << " steps/s  "
        << format_number("%.1f", p.updates_per_s) << " updates/s  ETA " << rl::format_duration(eta);
    if (static_cast<int>(s.str().size()) > cv.width() - 2) {  // the short form
      s.str("");
      s << snap.algo << " " << scene << " s" << snap.seed << " " << state << " " << p.step << "/"
        << p.total_steps << " ep " << p.epoch << "/" << p.epochs;
      if (moving)
        s << " " << format_number("%.0f", p.steps_per_s) << "/s "
          << format_number("%.1f", p.updates_per_s) << "u/s ETA " << rl::format_duration(eta);
    }
    if (snap.state == rl::RunState::Failed && !snap.message.empty()) s << "  " << snap.message;
    line = s.str();
  }
  cv.text(1, 1, line, cv.width() - 2, kBoldStyle);
}

}  // namespace

const char* run_state_name(rl::RunState s) {
  switch (s) {
    case rl::RunState::Running:
      return "running";
    case rl::RunState::Paused:
      return "paused";
    case rl::RunState::Finished:
      return "finished";
    case rl::RunState::Stopped:
      return "stopped";
    case rl::RunState::Failed:
      return "FAILED";
  }
  return "";
}

std::string format_number(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

Rect body_rect(const Canvas& cv) {
  return {2, 0, cv.height() - 3, cv.width()};
}

Rect draw_screen(Canvas& cv, const TuiModel& model, const ViewFacts& facts) {
  cv.fill(cv.bounds());
  if (cv.width() < kMinColumns || cv.height() < kMinRows) {
    const std::string need = "terminal too small: " + std::to_string(cv.width()) + "x" +
                             std::to_string(cv.height()) + ", fragaria needs at least " +
                             std::to_string(kMinColumns) + "x" + std::to_string(kMinRows);
    const auto lines = wrap_words(need, cv.width());
    for (std::size_t row = 0; row < lines.size(); ++row)
      cv.text(static_cast<int>(row), 0, lines[row], cv.width());
    return {};
  }
  draw_tabs(cv, model);
  draw_header(cv, model, facts);
  const Rect body = body_rect(cv);
  switch (model.tab) {
    case Tab::Dashboard:
      draw_dashboard(cv, body, model, facts);
      break;
    case Tab::Params:
      break;  // drawn by the front end
    case Tab::Runs:
      draw_runs(cv, body, model, facts);
      break;
    case Tab::Scene:
      if (model.editor) draw_editor(cv, body, *model.editor);
      break;
  }
  cv.text(cv.height() - 1, 1, model.status, cv.width() - 2, {Color::Accent, 0});
  return draw_dialog(cv, model, facts);
}

}  // namespace fragaria::app::tui
