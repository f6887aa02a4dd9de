// The dialogs drawn on top of every panel: the key help, the quit question and the
// new-run chooser. Each is sized to its text and kept inside the screen; its last lines
// (the keys to press) stay visible however small the screen, the rest scrolls.
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/tui/charts.h"
#include "app/tui/views.h"
#include "sim/input/number_text.h"

namespace fragaria::app::tui {
namespace {

struct DialogLine {
  std::string text;
  Style style;
};

// `body` scrolls (from line `scroll`), `footer` is always shown under it.
Rect text_dialog(Canvas& cv, const std::string& title, const std::vector<DialogLine>& body,
                 const std::vector<DialogLine>& footer, int scroll) {
  int width = utf8_length(title) + 4;
  for (const auto* lines : {&body, &footer}) {
    for (const auto& l : *lines) width = std::max(width, utf8_length(l.text));
  }
  const int wanted = static_cast<int>(body.size() + footer.size());
  const Rect box = dialog_rect(cv.bounds(), width, wanted);
  cv.frame(box, title);
  const int inner_w = box.width - 4;
  const int rows = box.height - 2;
  const int footer_rows = std::min(rows, static_cast<int>(footer.size()));
  const int body_rows = rows - footer_rows;
  const int total = static_cast<int>(body.size());
  scroll = std::clamp(scroll, 0, std::max(0, total - body_rows));
  int row = box.row + 1;
  for (int i = 0; i < body_rows && scroll + i < total; ++i) {
    const auto& l = body[scroll + i];
    // A cut list says so on its last visible line.
    const bool more = i == body_rows - 1 && scroll + i + 1 < total;
    cv.text(row++, box.col + 2, more ? "... (down: more)" : l.text, inner_w,
            more ? kDimStyle : l.style);
  }
  row = box.bottom() - 1 - footer_rows;
  for (int i = static_cast<int>(footer.size()) - footer_rows; i < static_cast<int>(footer.size());
       ++i) {
    cv.text(row++, box.col + 2, footer[i].text, inner_w, footer[i].style);
  }
  return box;
}

Rect help_dialog(Canvas& cv, const TuiModel& model) {
  std::vector<DialogLine> body;
  for (const auto& l : help_lines())
    body.push_back({l, l.empty() || l[0] == ' ' ? kNormal : kBoldStyle});
  return text_dialog(cv, "Keys", body, {{"Esc, q or ? closes   up/down scroll", kBoldStyle}},
                     model.help_scroll);
}

Rect quit_dialog(Canvas& cv, const TuiModel& model, const ViewFacts& facts) {
  std::vector<DialogLine> body, footer;
  if (facts.snap && facts.controllable) {
    const int n = static_cast<int>(facts.runs.size());
    body.push_back({n > 1 ? "Checkpoint the " + std::to_string(n) + " runs before quitting?"
                          : "Checkpoint the run before quitting?",
                    kNormal});
    if (n > 1) body.push_back({"(what follows is said of the run shown)", kDimStyle});
    body.push_back({"", kNormal});
    footer.push_back({"y    checkpoint and quit; resume with", kBoldStyle});
    footer.push_back({"     fragaria tui --run " + facts.snap->run_dir, kNormal});
    if (facts.checkpoint_step) {
      footer.push_back({"n    quit without one; a resume starts from step " +
                            std::to_string(*facts.checkpoint_step) + ",",
                        kBoldStyle});
      footer.push_back({"     the last checkpoint", kNormal});
    } else {
      footer.push_back({"n    quit without one: the run has no checkpoint", kBoldStyle});
      footer.push_back({"     yet and cannot be resumed", {Color::Error, attr::kBold}});
    }
    footer.push_back({"Esc  cancel", kBoldStyle});
  } else if (facts.snap) {
    body.push_back({"Stop watching " + facts.snap->run_dir + "?", kNormal});
    body.push_back({"", kNormal});
    footer.push_back({"y or n  quit      Esc  cancel", kBoldStyle});
  } else {
    body.push_back({model.editor && model.editor->dirty ? "The scene has unsaved changes (w saves)."
                                                        : "Quit fragaria?",
                    kNormal});
    body.push_back({"", kNormal});
    footer.push_back({"y or n  quit      Esc  cancel", kBoldStyle});
  }
  return text_dialog(cv, "Quit", body, footer, 0);
}

// "delta1 80, K 8": the kept values that differ from the paper's defaults.
std::string tuned_summary(const ParamPanel& panel) {
  std::string out;
  for (const auto& [key, value] : kept_values(panel)) {
    const ParamField* f = panel_field(panel, key);
    // The same number written differently ("100" and "100.0") is not a change.
    const auto a = input::parse_real(f->default_value), b = input::parse_real(value);
    if (f->default_value.empty() || f->default_value == value || (a && b && *a == *b)) continue;
    const std::string label = f->label.substr(0, f->label.find(" ("));
    out += (out.empty() ? "" : ", ") + label + " " + value;
  }
  return out.empty() ? "all at the defaults" : out;
}

Rect new_run_dialog(Canvas& cv, const TuiModel& model, const ViewFacts& facts) {
  std::vector<DialogLine> body, footer;
  const std::string scene = model.new_run_scene.empty() ? facts.scene_file : model.new_run_scene;
  body.push_back({"scene: " + scene, kDimStyle});
  body.push_back({"algorithm:", kNormal});
  for (int i = 0; i < static_cast<int>(model.algorithms.size()); ++i) {
    const bool chosen = i == model.new_run_choice;
    body.push_back(
        {(chosen ? "> " : "  ") + model.algorithms[i], chosen ? kReverseStyle : kNormal});
  }
  body.push_back({"", kNormal});
  // The options exist when a run is going (not for "train on this scene").
  const bool options = facts.snap && facts.controllable && model.new_run_scene.empty();
  if (options) {
    const auto box = [](bool on) { return std::string(on ? "[x] " : "[ ] "); };
    body.push_back({box(model.new_run_keep_values) + "v  keep this run's values (" +
                        tuned_summary(model.params) + ")",
                    kNormal});
    body.push_back(
        {box(model.new_run_keep_running) + "g  keep this run going beside the new one", kNormal});
    body.push_back({"", kNormal});
  }
  // The chosen algorithm must stay visible: scroll so that it is.
  const int scroll = std::max(0, model.new_run_choice + 3 - (cv.height() - 2 - 2 - 4));
  footer.push_back({options ? "up/down  choose   v g  options   Enter  start   Esc  cancel"
                            : "up/down  choose   Enter  start   Esc  cancel",
                    kBoldStyle});
  if (options) {
    footer.push_back({model.new_run_keep_running
                          ? "this run goes on (one learner thread each); Runs (Tab) lists both"
                          : "this run stops with a checkpoint once the new one has started",
                      kDimStyle});
  }
  return text_dialog(cv, "New run", body, footer, scroll);
}

}  // namespace

Rect draw_dialog(Canvas& cv, const TuiModel& model, const ViewFacts& facts) {
  switch (model.overlay) {
    case Overlay::None:
      return {};
    case Overlay::Help:
      return help_dialog(cv, model);
    case Overlay::QuitConfirm:
      return quit_dialog(cv, model, facts);
    case Overlay::NewRun:
      return new_run_dialog(cv, model, facts);
  }
  return {};
}

}  // namespace fragaria::app::tui
