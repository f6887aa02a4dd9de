// The live-tuning panel: one text field per live parameter (reward deltas, d_phi, the
// GFWN group count K, the Dynamic L2 schedule lambda0 and T, the learning rate). Each
// field validates as it is typed; apply collects the changed, valid fields as
// (key, value) changes for the trainer; revert puts back the last applied values.
// Plain data and pure functions: no terminal, no trainer.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fragaria::app::tui {

struct ParamField {
  std::string key;      // "reward.delta1": the trainer's Settings name
  std::string label;    // what the panel shows
  std::string text;     // what is typed now
  std::string applied;  // the value the trainer runs with (last applied)
  std::string error;    // why `text` is not valid; empty when it is
  std::string sent;     // sent to the trainer, not yet confirmed by its log; empty otherwise
  std::vector<std::string> choices;  // when not empty, the only values offered (K)
  std::string unavailable;  // why this run cannot change it (no GFWN, no DL2); "" if it can
  bool pending() const { return text != applied; }
};

struct ParamPanel {
  std::vector<ParamField> fields;
  int focused = 0;
  bool editing = false;  // typing into the focused field
  int hidden_units = 256;
};

// The divisors of the layer width, in increasing order: the values K may take.
std::vector<int> divisors(int n);

// Why `text` is not a valid value for `key` ("" when it is). Checks the number format and
// the range: deltas in [0, 1e6], d_phi in [0, 10] m, K a divisor of hidden_units, lambda0
// in [0, 1], T a whole number of steps in [1, 1e9], 0 < learning rate <= 1.
std::string validate_param(const std::string& key, const std::string& text, int hidden_units);

// The fields of parts the run's variant `algo` does not have (K without GFWN, lambda0 and T
// without DL2; the session knows which it has) become unavailable: typing into them does
// nothing and they are never sent.
void panel_mark_unavailable(ParamPanel& panel, const std::string& algo, bool gfwn, bool dl2);

// The panel with the paper's defaults as applied values (or `initial` overrides, by key).
ParamPanel make_param_panel(int hidden_units,
                            const std::vector<std::pair<std::string, std::string>>& initial = {});

// Typing into the focused field (printable characters, Backspace): text and error update.
void panel_type(ParamPanel& panel, int key);
// K and other fields with choices: step to the previous/next allowed value.
void panel_cycle_choice(ParamPanel& panel, int direction);
// Changes to send: every pending field, or nothing (and `error` set) when any pending
// field is invalid, so that a change set is applied whole or not at all.
std::vector<std::pair<std::string, std::string>> panel_pending_changes(const ParamPanel& panel,
                                                                       std::string* error);
// The trainer took the changes: they become the applied values.
void panel_mark_applied(ParamPanel& panel,
                        const std::vector<std::pair<std::string, std::string>>& changes);
// The changes went to the trainer; they stay "sent" until its log confirms or refuses them.
void panel_mark_sent(ParamPanel& panel,
                     const std::vector<std::pair<std::string, std::string>>& changes);
// The trainer refused the change of `key` (an "error" event): the applied value stays and
// the typed one remains pending.
void panel_refused(ParamPanel& panel, const std::string& key);
// The trainer reports (events.jsonl, type "param") that `key` now runs with `value`: it
// becomes the applied value, and the typed text too unless the user has typed another value
// (the same number written differently, "250" for "250.0", counts as the same).
void panel_sync_applied(ParamPanel& panel, const std::string& key, const std::string& value);
// Back to the last applied values.
void panel_revert(ParamPanel& panel);
// The applied (or, with `typed`, the typed if valid) value of a key as a number.
std::optional<double> panel_value(const ParamPanel& panel, const std::string& key, bool typed);

// Dynamic L2 schedule (Eq. 18): lambda(t) = max(0, lambda0 (1 - t / T)).
double dl2_lambda(double lambda0, double horizon_steps, double step);

}  // namespace fragaria::app::tui
