#include "app/tui/params_panel.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "app/tui/keys.h"

namespace fragaria::app::tui {
namespace {

// Whole-text decimal number parse: "1e-3" yes, "1e-", "12x", "0x10" or "inf" no.
std::optional<double> parse_number(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789.+-eE") != std::string::npos)
    return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end != begin + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(const std::string& text) {
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

ParamField field(std::string key, std::string label, std::string value) {
  ParamField f;
  f.key = std::move(key);
  f.label = std::move(label);
  f.text = value;
  f.applied = std::move(value);
  return f;
}

}  // namespace

std::vector<int> divisors(int n) {
  std::vector<int> out;
  for (int d = 1; d <= n; ++d) {
    if (n % d == 0) out.push_back(d);
  }
  return out;
}

std::string validate_param(const std::string& key, const std::string& text, int hidden_units) {
  if (key == "gfwn.groups") {
    const auto k = parse_integer(text);
    if (!k) return "a whole number is expected";
    if (*k < 1 || *k > hidden_units || hidden_units % *k != 0) {
      std::ostringstream msg;
      msg << "K must divide the layer width " << hidden_units << " (";
      const auto ds = divisors(hidden_units);
      for (std::size_t i = 0; i < ds.size(); ++i) msg << (i ? ", " : "") << ds[i];
      msg << ")";
      return msg.str();
    }
    return "";
  }
  if (key == "dl2.horizon_steps") {
    // A whole number of steps, however written ("100000", "1e+05" as the run's settings
    // print it).
    const auto t = parse_number(text);
    if (!t || *t != std::floor(*t)) return "T is a whole number of steps";
    return *t >= 1 && *t <= 1e9 ? "" : "T must be 1 to 1e9 steps";
  }
  const auto value = parse_number(text);
  if (!value) {
    const bool digits_only = !text.empty() &&
                             text.find_first_not_of("0123456789.+-eE") == std::string::npos &&
                             std::isinf(std::strtod(text.c_str(), nullptr));
    return digits_only ? "out of range" : "a number is expected";
  }
  if (key == "agent.learning_rate") {
    return *value > 0 && *value <= 1 ? "" : "the learning rate must be in (0, 1]";
  }
  // reward.delta1..3, reward.d_phi_m, dl2.lambda0: weights and offsets, never negative,
  // and bounded well above any sensible value so that a slip of the keyboard is caught.
  if (*value < 0) return "must be >= 0";
  const double most = key == "dl2.lambda0" ? 1.0 : key == "reward.d_phi_m" ? 10.0 : 1e6;
  if (*value > most) {
    std::ostringstream msg;
    msg << "must be <= " << most;
    return msg.str();
  }
  return "";
}

void panel_mark_unavailable(ParamPanel& panel, const std::string& algo, bool gfwn, bool dl2) {
  for (auto& f : panel.fields) {
    f.unavailable.clear();
    if (f.key == "gfwn.groups" && !gfwn) f.unavailable = "n/a: " + algo + " has no GFWN layer";
    if (f.key.rfind("dl2.", 0) == 0 && !dl2) f.unavailable = "n/a: " + algo + " has no DL2 term";
  }
}

ParamPanel make_param_panel(int hidden_units,
                            const std::vector<std::pair<std::string, std::string>>& initial) {
  ParamPanel panel;
  panel.hidden_units = hidden_units;
  // Defaults: sim/task_params.h (RewardParams) and rl/agents/config.h (the paper's values).
  panel.fields = {
      field("reward.delta1", "delta1 (distance)", "100"),
      field("reward.delta2", "delta2 (height)", "150"),
      field("reward.delta3", "delta3 (angle)", "20"),
      field("reward.d_phi_m", "d_phi (m)", "0.3"),
      field("gfwn.groups", "K (GFWN groups)", "4"),
      field("dl2.lambda0", "lambda0 (DL2)", "0.001"),
      field("dl2.horizon_steps", "T (DL2 steps)", "100000"),
      field("agent.learning_rate", "learning rate", "0.0003"),
  };
  for (const auto& d : divisors(hidden_units)) {
    panel.fields[4].choices.push_back(std::to_string(d));
  }
  for (const auto& [key, value] : initial) {
    for (auto& f : panel.fields) {
      if (f.key == key) f.text = f.applied = value;
    }
  }
  for (auto& f : panel.fields) f.error = validate_param(f.key, f.text, hidden_units);
  return panel;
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
  f.error = validate_param(f.key, f.text, panel.hidden_units);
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
  f.error = validate_param(f.key, f.text, panel.hidden_units);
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

void panel_mark_applied(ParamPanel& panel,
                        const std::vector<std::pair<std::string, std::string>>& changes) {
  for (const auto& [key, value] : changes) {
    for (auto& f : panel.fields) {
      if (f.key == key) f.applied = value;
    }
  }
}

void panel_sync_applied(ParamPanel& panel, const std::string& key, const std::string& value) {
  for (auto& f : panel.fields) {
    if (f.key != key) continue;
    const auto typed = parse_number(f.text);
    const auto reported = parse_number(value);
    const bool same_number = typed && reported && *typed == *reported;
    const bool clean = !f.pending();
    f.applied = value;
    f.sent.clear();
    if (clean || same_number) {
      f.text = value;
      f.error = validate_param(f.key, f.text, panel.hidden_units);
    }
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
    f.error = validate_param(f.key, f.text, panel.hidden_units);
  }
  panel.editing = false;
}

std::optional<double> panel_value(const ParamPanel& panel, const std::string& key, bool typed) {
  for (const auto& f : panel.fields) {
    if (f.key != key) continue;
    if (typed && f.error.empty()) return parse_number(f.text);
    return parse_number(f.applied);
  }
  return std::nullopt;
}

double dl2_lambda(double lambda0, double horizon_steps, double step) {
  if (horizon_steps <= 0) return 0.0;
  return std::max(0.0, lambda0 * (1.0 - step / horizon_steps));
}

}  // namespace fragaria::app::tui
