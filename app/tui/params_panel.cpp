#include "app/tui/params_panel.h"

#include <algorithm>

#include "app/tui/keys.h"
#include "sim/input/number_text.h"

namespace fragaria::app::tui {
namespace {

void recheck(const ParamPanel& panel, ParamField& f) {
  f.error = panel.check && f.pending() ? panel.check(f.key, f.text) : "";
}

void fill(ParamField& f, const input::SettingState& s) {
  f.label = s.label;
  f.unit = s.unit;
  f.range = s.range;
  f.default_value = s.default_value;
  f.choices = s.choices;
  f.unavailable = s.not_applicable.empty() ? "" : "n/a: " + s.not_applicable;
}

}  // namespace

ParamPanel make_param_panel(const std::vector<input::SettingState>& settings, ParamCheck check) {
  ParamPanel panel;
  panel.check = std::move(check);
  for (const auto& s : settings) {
    if (!s.live) continue;
    ParamField f;
    f.key = s.key;
    fill(f, s);
    f.text = f.applied = s.value;
    panel.fields.push_back(std::move(f));
  }
  // The task's and the learner's settings first (the reward weights at the top), the run's
  // own (train.threads) after them.
  std::stable_partition(panel.fields.begin(), panel.fields.end(),
                        [](const ParamField& f) { return f.key.rfind("train.", 0) != 0; });
  return panel;
}

void panel_update(ParamPanel& panel, const std::vector<input::SettingState>& settings) {
  for (const auto& s : settings) {
    for (auto& f : panel.fields) {
      if (f.key != s.key) continue;
      fill(f, s);
      if (f.applied != s.value) panel_sync_applied(panel, s.key, s.value);
      recheck(panel, f);
    }
  }
}

void panel_type(ParamPanel& panel, int key) {
  if (panel.fields.empty()) return;
  ParamField& f = panel.fields[panel.focused];
  if (!f.unavailable.empty()) return;
  if (key == key::kBackspace || key == 127 || key == 8) {
    if (!f.text.empty()) f.text.pop_back();
  } else if (key >= 32 && key < 127 && f.text.size() < 24) {
    f.text.push_back(static_cast<char>(key));
  } else {
    return;
  }
  recheck(panel, f);
}

void panel_set_text(ParamPanel& panel, const std::string& key, const std::string& text) {
  for (auto& f : panel.fields) {
    if (f.key != key) continue;
    f.text = text;
    recheck(panel, f);
  }
}

void panel_cycle_choice(ParamPanel& panel, int direction) {
  if (panel.fields.empty()) return;
  ParamField& f = panel.fields[panel.focused];
  if (f.choices.empty() || !f.unavailable.empty()) return;
  int index = -1;
  for (std::size_t i = 0; i < f.choices.size(); ++i) {
    if (f.choices[i] == f.text) index = static_cast<int>(i);
  }
  const int n = static_cast<int>(f.choices.size());
  index = index < 0 ? 0 : std::clamp(index + direction, 0, n - 1);
  f.text = f.choices[index];
  recheck(panel, f);
}

std::vector<std::pair<std::string, std::string>> panel_pending_changes(const ParamPanel& panel,
                                                                       std::string* error) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f : panel.fields) {
    if (!f.pending() || !f.unavailable.empty()) continue;
    if (!f.error.empty()) {
      if (error) *error = f.label + " = " + f.text + ": " + f.error;
      return {};
    }
    out.emplace_back(f.key, f.text);
  }
  if (error) error->clear();
  return out;
}

void panel_sync_applied(ParamPanel& panel, const std::string& key, const std::string& value) {
  for (auto& f : panel.fields) {
    if (f.key != key) continue;
    const auto typed = input::parse_real(f.text);
    const auto reported = input::parse_real(value);
    const bool same_number = typed && reported && *typed == *reported;
    const bool clean = !f.pending();
    f.applied = value;
    f.sent.clear();
    if (clean || same_number) f.text = value;
    recheck(panel, f);
  }
}

void panel_mark_sent(ParamPanel& panel,
                     const std::vector<std::pair<std::string, std::string>>& changes) {
  for (const auto& [key, value] : changes) {
    for (auto& f : panel.fields) {
      if (f.key == key) f.sent = value;
    }
  }
}

void panel_refused(ParamPanel& panel, const std::string& key) {
  for (auto& f : panel.fields) {
    if (f.key == key) f.sent.clear();
  }
}

void panel_revert(ParamPanel& panel) {
  for (auto& f : panel.fields) {
    f.text = f.applied;
    f.error.clear();
  }
  panel.editing = false;
}

std::optional<double> panel_value(const ParamPanel& panel, const std::string& key, bool typed) {
  const ParamField* f = panel_field(panel, key);
  if (!f) return std::nullopt;
  if (typed && f->error.empty()) return input::parse_real(f->text);
  return input::parse_real(f->applied);
}

const ParamField* panel_field(const ParamPanel& panel, const std::string& key) {
  for (const auto& f : panel.fields) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

double dl2_lambda(double lambda0, double horizon_steps, double step) {
  if (horizon_steps <= 0) return 0.0;
  return std::max(0.0, lambda0 * (1.0 - step / horizon_steps));
}

}  // namespace fragaria::app::tui
