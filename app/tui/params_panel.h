// The live-tuning panel, generated from the settings' declarations (sim/input/setting.h) and the
// run's snapshot: one field per live setting, with its label, unit, range and the values it
// may take, and for a setting the run's variant lacks (K without GFWN, lambda0 and T without
// DL2), why it is not offered. No field has code of its own: a setting declared live appears
// here. Each field is checked as it is typed with the trainer's own validator (the `check`
// the session gives); apply collects the changed, valid fields as (key, value) changes for
// the trainer; revert puts back the applied values. Plain data and pure functions: no
// terminal, no trainer.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/input/setting.h"

namespace fragaria::app::tui {

struct ParamField {
  std::string key;      // "reward.delta1": the settings' name
  std::string label;    // what the panel shows
  std::string unit;     // "m", "rad", "" ...
  std::string range;    // "0 to 10000"
  std::string text;     // what is typed now
  std::string applied;  // the value the trainer runs with
  std::string default_value;  // the paper's default for the run's variant ("" unknown)
  std::string error;    // why `text` is not valid; empty when it is
  std::string sent;     // sent to the trainer, not yet confirmed by it; empty otherwise
  std::vector<std::string> choices;  // when not empty, the only values offered (K, booleans)
  std::string unavailable;  // why this run cannot change it ("n/a: ..."); "" if it can
  bool pending() const { return text != applied; }
};

// The trainer's check of a live change: "" when `text` would be accepted for `key`, else
// what is expected.
using ParamCheck = std::function<std::string(const std::string& key, const std::string& text)>;

struct ParamPanel {
  std::vector<ParamField> fields;
  int focused = 0;
  bool editing = false;  // typing into the focused field
  ParamCheck check;      // none: every value passes (a read-only panel)
};

// The panel of a run: a field for every live setting of `settings` (the trainer's snapshot),
// with its value as the applied one.
ParamPanel make_param_panel(const std::vector<input::SettingState>& settings, ParamCheck check);
// The run's settings changed (a change applied, a schedule line): applied values, choices and
// availability follow; a field the user has typed into keeps its text.
void panel_update(ParamPanel& panel, const std::vector<input::SettingState>& settings);

// Typing into the focused field (printable characters, Backspace): text and error update.
void panel_type(ParamPanel& panel, int key);
// Puts `text` in the field of `key` as if it had been typed (and checks it).
void panel_set_text(ParamPanel& panel, const std::string& key, const std::string& text);
// Fields with choices: step to the previous/next allowed value.
void panel_cycle_choice(ParamPanel& panel, int direction);
// Changes to send: every pending field, or nothing (and `error` set) when any pending
// field is invalid, so that a change set is applied whole or not at all.
std::vector<std::pair<std::string, std::string>> panel_pending_changes(const ParamPanel& panel,
                                                                       std::string* error);
// The changes went to the trainer; they stay "sent" until it applies or refuses them.
void panel_mark_sent(ParamPanel& panel,
                     const std::vector<std::pair<std::string, std::string>>& changes);
// The trainer refused the change of `key` (an "error" event): the applied value stays and
// the typed one remains pending.
void panel_refused(ParamPanel& panel, const std::string& key);
// The trainer runs `key` with `value` now: it becomes the applied value, and the typed text
// too unless the user has typed another value (the same number written differently, "250"
// for "250.0", counts as the same).
void panel_sync_applied(ParamPanel& panel, const std::string& key, const std::string& value);
// Back to the applied values.
void panel_revert(ParamPanel& panel);
// The applied (or, with `typed`, the typed if valid) value of a key as a number.
std::optional<double> panel_value(const ParamPanel& panel, const std::string& key, bool typed);
// The field of `key`, or nullptr.
const ParamField* panel_field(const ParamPanel& panel, const std::string& key);

// Dynamic L2 schedule (Eq. 18): lambda(t) = max(0, lambda0 (1 - t / T)).
double dl2_lambda(double lambda0, double horizon_steps, double step);

}  // namespace fragaria::app::tui
