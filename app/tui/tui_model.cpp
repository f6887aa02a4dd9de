#include "app/tui/tui_model.h"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <utility>

#include "app/tui/keys.h"

namespace fragaria::app::tui {
namespace {

using Kind = Command::Kind;

void next_tab(TuiModel& m, int direction) {
  const int count = m.editor ? 4 : 3;
  int index = static_cast<int>(m.tab);
  index = ((index + direction) % count + count) % count;
  m.tab = static_cast<Tab>(index);
}

std::vector<Command> need_session(TuiModel& m, Command command) {
  if (!m.has_session) {
    m.status = "no training run: start one with n (new run) or t in the scene editor";
    return {};
  }
  return {std::move(command)};
}

// u: typed values go back to the applied ones; with none typed, the values from before the
// newest applied change are typed, for `a` to apply as a new (logged) change.
std::vector<Command> undo_key(TuiModel& m) {
  ParamPanel& p = m.params;
  const bool typed = std::any_of(p.fields.begin(), p.fields.end(), [](const ParamField& f) {
    return f.pending() && f.unavailable.empty();
  });
  if (typed) {
    panel_revert(p);
    m.status = "reverted the typed values to the applied ones";
    return {};
  }
  if (m.applied_changes.empty()) {
    m.status = "nothing to revert: no live change has applied to this run";
    return {};
  }
  const std::int64_t step = m.applied_changes.back().step;
  std::string what;
  for (auto it = m.applied_changes.rbegin();
       it != m.applied_changes.rend() && it->step == step; ++it) {
    for (auto& f : p.fields) {
      if (f.key != it->key || !f.unavailable.empty() || it->previous.empty()) continue;
      panel_set_text(p, f.key, it->previous);
      what += (what.empty() ? "" : ", ") + f.label + " " + it->value + " -> " + it->previous;
    }
  }
  p.editing = false;
  m.status = what.empty() ? "the change at step " + std::to_string(step) + " cannot be reverted here"
                          : "typed the values from before the change at step " +
                                std::to_string(step) + " (" + what +
                                "): a applies them as a new change, u drops them";
  return {};
}

std::vector<Command> params_key(TuiModel& m, int key) {
  ParamPanel& p = m.params;
  const int n = static_cast<int>(p.fields.size());
  if (n == 0) return {};
  if (p.editing) {
    if (key == key::kEnter) {
      p.editing = false;
    } else if (key == key::kEscape) {
      p.editing = false;
      p.fields[p.focused].text = p.fields[p.focused].applied;
      p.fields[p.focused].error.clear();
    } else {
      panel_type(p, key);
    }
    return {};
  }
  const bool has_choices = !p.fields[p.focused].choices.empty();
  switch (key) {
    case key::kUp:
    case 'k':
      p.focused = std::max(0, p.focused - 1);
      return {};
    case key::kDown:
    case 'j':
      p.focused = std::min(n - 1, p.focused + 1);
      return {};
    case key::kLeft:
    case 'h':
      if (has_choices) panel_cycle_choice(p, -1);
      return {};
    case key::kRight:
    case 'l':
      if (has_choices) panel_cycle_choice(p, 1);
      return {};
    case key::kEnter:
      if (has_choices) {
        m.status = p.fields[p.focused].label + " takes only the values offered: use left/right";
      } else {
        p.editing = true;
      }
      return {};
    case 'a': {
      std::string error;
      auto changes = panel_pending_changes(p, &error);
      if (!error.empty()) {
        m.status = "not applied: " + error;
        return {};
      }
      if (changes.empty()) {
        m.status = "nothing to apply";
        return {};
      }
      if (!m.has_session) {
        m.status = "no training run to apply to";
        return {};
      }
      Command apply(Kind::ApplyParams);
      apply.changes = std::move(changes);
      return {apply};
    }
    case 'u':
      return undo_key(m);
    default:
      // Typing a number starts editing the focused field afresh.
      if (!has_choices && ((key >= '0' && key <= '9') || key == '.' || key == '-')) {
        p.editing = true;
        p.fields[p.focused].text.clear();
        panel_type(p, key);
      }
      return {};
  }
}

std::string weight_text(double w) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2g", w);
  return buf;
}

std::vector<Command> dashboard_key(TuiModel& m, int key) {
  if (key >= '1' && key < '1' + kPanelCount) {
    const auto panel = static_cast<Panel>(key - '1');
    if (m.zoomed == panel) {
      m.zoomed.reset();
      m.status = "all panels";
    } else {
      m.zoomed = panel;
      m.status = std::string("full screen: ") + panel_name(panel) + " (" + static_cast<char>(key) +
                 ", 0 or Esc: all panels)";
    }
    return {};
  }
  switch (key) {
    case '0':
    case key::kEscape:
      if (m.zoomed) m.status = "all panels";
      m.zoomed.reset();
      return {};
    case '<':
    case '>': {
      constexpr int n = static_cast<int>(std::size(kSmoothingSteps));
      int i = 0;
      while (i + 1 < n && kSmoothingSteps[i] < m.smoothing) ++i;
      i = std::clamp(i + (key == '>' ? 1 : -1), 0, n - 1);
      m.smoothing = kSmoothingSteps[i];
      m.status = m.smoothing > 0 ? "charts smoothed: EMA weight " + weight_text(m.smoothing) +
                                       " (the raw bars faint; < less, > more)"
                                 : "charts unsmoothed (> smooths)";
      return {};
    }
    case key::kUp:
    case 'k':
      m.event_scroll = std::min(m.event_scroll + 1, std::max(0, m.event_lines - 1));
      return {};
    case key::kDown:
    case 'j':
      m.event_scroll = std::max(0, m.event_scroll - 1);
      return {};
    case key::kHome:
      m.event_scroll = 0;
      return {};
    default:
      return {};
  }
}

std::vector<Command> runs_key(TuiModel& m, int key) {
  const int last = std::max(0, m.run_count - 1);
  m.run_choice = std::clamp(m.run_choice, 0, last);
  switch (key) {
    case key::kUp:
    case 'k':
      m.run_choice = std::max(0, m.run_choice - 1);
      return {};
    case key::kDown:
    case 'j':
      m.run_choice = std::min(last, m.run_choice + 1);
      return {};
    case key::kEnter:
      if (m.run_count == 0) return {};
      {
        Command c{Kind::ShowRun};
        c.run = m.run_choice;
        return {c};
      }
    case 'x':
      if (m.run_count == 0) return {};
      {
        Command c{Kind::StopRun, true};
        c.run = m.run_choice;
        return {c};
      }
    default:
      return {};
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> kept_values(const ParamPanel& panel) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f : panel.fields) {
    if (f.unavailable.empty() && !f.applied.empty()) out.emplace_back(f.key, f.applied);
  }
  return out;
}

const char* tab_name(Tab tab) {
  switch (tab) {
    case Tab::Dashboard:
      return "Dashboard";
    case Tab::Params:
      return "Parameters";
    case Tab::Runs:
      return "Runs";
    case Tab::Scene:
      return "Scene editor";
  }
  return "";
}

const std::vector<std::string>& help_lines() {
  static const std::vector<std::string> lines = {
      "Everywhere (except while typing into a field)",
      "  q          quit (asks whether to checkpoint the run)",
      "  ?          this help (Esc, q or ? closes it; up/down scroll)",
      "  Tab        next panel        Shift-Tab  previous panel",
      "  e          scene editor      p  pause / resume training",
      "  s          single step (while paused)   c  checkpoint now",
      "  r          render the world as the trainer has it now to a PNG",
      "  g          render the grasp plot of the run to a PNG",
      "  n          new run: any algorithm, this run's values kept or not, this",
      "             run stopped or going on beside it",
      "  F          fork the shown run here: a new run beside it, with the",
      "             parameters typed (not applied) as its changes at the fork",
      "",
      "Dashboard",
      "  1-7        a panel full screen (its number; the same key, 0 or Esc: all)",
      "  < >        less / more smoothing of the charts (EMA; raw bars faint)",
      "  up/down, k/j   scroll the event log    Home  back to the newest events",
      "",
      "Runs (every run this TUI holds, like htop; their curves overlaid)",
      "  up/down, k/j   choose a run      Enter  show it on the dashboard",
      "  x          stop the chosen run (with a checkpoint)",
      "",
      "Parameters",
      "  up/down, k/j   choose a field          Enter  edit it / finish editing",
      "  0-9 . -        start typing a new value  Esc  cancel the edit",
      "  left/right, h/l  K, booleans: previous / next of the values allowed",
      "  a          apply the changed fields to the running trainer (next step)",
      "  u          typed values back to the applied ones; with none typed, types",
      "             the values from before the last applied change (for a)",
      "",
      "Scene editor",
      "  [ ]        select previous / next fruit or leaf",
      "  arrows, hjkl  move in the top view (up/down: x, left/right: y)",
      "  PgUp/PgDn, + -  move up / down (z)",
      "  f          fine (1 mm, 1 deg) / coarse (1 cm, 15 deg) steps",
      "  < >        rotate about the vertical",
      "  a  u  L    add a ripe fruit / an unripe fruit / a leaf",
      "  x, Delete  delete the selected item       z  undo",
      "  m          randomisation ranges (Enter edits or toggles, Esc back)",
      "  J K        scroll the problem list down / up",
      "  w          save (TOML)    t  train on this scene",
      "  v          preview PNG of the layout as it is (problems marked)",
  };
  return lines;
}

bool typing(const TuiModel& m) {
  if (m.overlay != Overlay::None) return false;
  if (m.tab == Tab::Params) return m.params.editing;
  if (m.tab == Tab::Scene && m.editor) return m.editor->ranges_mode && m.editor->range_editing;
  return false;
}

std::vector<Command> tui_key(TuiModel& m, int key) {
  switch (m.overlay) {
    case Overlay::Help:
      if (key == key::kDown || key == 'j') {
        m.help_scroll = std::min(m.help_scroll + 1, static_cast<int>(help_lines().size()) - 1);
      } else if (key == key::kUp || key == 'k') {
        m.help_scroll = std::max(0, m.help_scroll - 1);
      } else if (key == key::kEscape || key == 'q' || key == '?') {
        m.overlay = Overlay::None;
      }
      return {};
    case Overlay::QuitConfirm:
      if (key == 'y' || key == 'Y') return {{Kind::Quit, m.has_session}};
      if (key == 'n' || key == 'N') return {{Kind::Quit, false}};
      if (key == key::kEscape || key == 'c') m.overlay = Overlay::None;
      return {};
    case Overlay::NewRun: {
      const int n = static_cast<int>(m.algorithms.size());
      const bool options = m.has_session && m.new_run_scene.empty();  // from a running run
      if (key == key::kUp || key == 'k') m.new_run_choice = std::max(0, m.new_run_choice - 1);
      if (key == key::kDown || key == 'j') m.new_run_choice = std::min(n - 1, m.new_run_choice + 1);
      if (options && key == 'v') m.new_run_keep_values = !m.new_run_keep_values;
      if (options && key == 'g') m.new_run_keep_running = !m.new_run_keep_running;
      if (key == key::kEscape || key == 'q') {
        m.overlay = Overlay::None;
        m.new_run_scene.clear();
      }
      if (key == key::kEnter) {
        m.overlay = Overlay::None;
        Command c{Kind::NewRun, m.has_session, m.algorithms[m.new_run_choice]};
        c.scene = std::exchange(m.new_run_scene, "");
        if (options && m.new_run_keep_values) c.changes = kept_values(m.params);
        c.keep_running = m.has_session && m.new_run_keep_running;
        return {c};
      }
      return {};
    }
    case Overlay::None:
      break;
  }

  if (typing(m)) {
    if (m.tab == Tab::Params) return params_key(m, key);
    editor_key(*m.editor, key);
    return {};
  }

  switch (key) {
    case 'q':
      m.overlay = Overlay::QuitConfirm;
      return {};
    case '?':
      m.overlay = Overlay::Help;
      m.help_scroll = 0;
      return {};
    case key::kTab:
      next_tab(m, 1);
      return {};
    case key::kBackTab:
      next_tab(m, -1);
      return {};
    case 'e':
      if (m.editor) {
        m.tab = Tab::Scene;
      } else {
        m.status = "no scene loaded in the editor";
      }
      return {};
    case 'p':
      return need_session(m, {Kind::TogglePause});
    case 's':
      return need_session(m, {Kind::SingleStep});
    case 'c':
      return need_session(m, {Kind::Checkpoint});
    case 'r':
      return need_session(m, {Kind::RenderFrame});
    case 'g':
      return need_session(m, {Kind::GraspPlot});
    case 'n':
      m.overlay = Overlay::NewRun;
      m.new_run_scene.clear();
      return {};
    case 'F': {
      // The typed values go to the fork as its changes (the run itself keeps its own).
      std::string error;
      Command c{Kind::ForkRun};
      c.changes = panel_pending_changes(m.params, &error);
      if (!error.empty()) {
        m.status = "fork: the typed values are not all valid (" + error + "); fix or revert them (u)";
        return {};
      }
      return need_session(m, std::move(c));
    }
    default:
      break;
  }

  switch (m.tab) {
    case Tab::Dashboard:
      return dashboard_key(m, key);
    case Tab::Params:
      return params_key(m, key);
    case Tab::Runs:
      return runs_key(m, key);
    case Tab::Scene: {
      if (!m.editor) return {};
      switch (editor_key(*m.editor, key)) {
        case EditorAction::None:
          return {};
        case EditorAction::Save:
          editor_save(*m.editor);
          m.status = m.editor->status;
          if (m.has_session && !m.editor->dirty) {
            m.status += "; the running trainer keeps the scene it loaded (t trains on this one)";
          }
          return {{Kind::SaveScene}};
        case EditorAction::Preview:
          // The layout as it is now, problems and all (marked in the picture); not saved.
          return {{Kind::PreviewScene}};
        case EditorAction::TrainOnScene:
          if (m.editor->dirty && !editor_save(*m.editor)) {
            m.status = m.editor->status;
            return {};
          }
          if (!m.editor->problems.empty()) {
            m.status = "the scene has problems; fix them before training on it";
            return {};
          }
          m.overlay = Overlay::NewRun;  // choose the algorithm, then start
          m.new_run_scene = m.editor->file;
          m.status = "train on " + m.editor->file + ": choose the algorithm";
          return {};
      }
    }
  }
  return {};
}

}  // namespace fragaria::app::tui
