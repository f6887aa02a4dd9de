// Settings: a typed view of parameter structs by "section.key", built from the structs' own
// declarations (sim/input/setting.h), and the one validator every way in goes through: config
// files, a scene's task sections, --set, schedules, live changes, the TUI's panel, resume and
// sweep plans. It binds to the structs it was given (it keeps pointers to their fields): keep
// them alive and in place while it is used.
//
// A value is checked in two stages: by itself (its type, its number format, its range or
// choices) when it is assigned, and against the other settings (the rules) when a change is
// made alone (set) or once a whole layer of changes is in (check_rules), so that the order of
// the keys in a file does not matter.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "sim/input/input_error.h"
#include "sim/input/setting.h"

namespace fragaria::input {

// One refused value: "ORIGIN: KEY = VALUE: EXPECTED".
struct SettingProblem {
  std::string origin;    // "configs/a.toml:12", "--set", "sched.txt:3", "the TUI", ...
  std::string key;       // "reward.delta1"
  std::string value;     // shortest form of the value, or 'text' as typed when it is none
  std::string expected;  // "expected 0 to 10000"
  int line = 0;          // the line in a file (also in origin), 0 when not from a file
  std::string message() const;
};

class SettingError : public InputError {
 public:
  explicit SettingError(SettingProblem problem);
  const SettingProblem& problem() const { return problem_; }

 private:
  SettingProblem problem_;
};

class Settings {
 public:
  Settings() = default;
  Settings(const Settings&) = delete;
  Settings& operator=(const Settings&) = delete;

  // --- the declaration protocol (called from the structs' for_each_field) ---------------
  template <class Params>
  SectionDeclaration section(std::string_view name, Params& params) {
    const std::size_t first = entries_.size();
    section_ = std::string(name);
    params.for_each_field(*this);
    section_.clear();
    resolve_flags();
    std::vector<SettingInfo*> infos;
    for (std::size_t i = first; i < entries_.size(); ++i) infos.push_back(&entries_[i].info);
    return SectionDeclaration(std::move(infos));
  }
  template <class T>
  Declaration field(std::string_view name, T& value) {
    Entry& e = add_entry(name, value_type<T>());
    e.target = &value;
    return Declaration(e.info, e.flag);
  }
  // A rule between settings: check() returns "" when it holds, else what is expected
  // ("expected K dividing agent.hidden_units = 256"). `keys` are the settings it reads; a
  // refusal names the one that was changed (or given last). Declared from a struct's own
  // fields (inside a section), a key without a dot is a name of that section.
  void rule(std::vector<std::string> keys, std::function<std::string()> check);

  // --- what was declared ------------------------------------------------------------------
  bool has(std::string_view key) const { return find(key) != nullptr; }
  std::vector<std::string> keys() const;
  std::vector<std::string> sections() const;
  const SettingInfo& info(std::string_view key) const;  // throws std::out_of_range
  // The run's variant (the setting declared selects_variant), "" when none is declared.
  std::string variant() const;
  // "" when `key` applies to this variant with these settings, else why not ("does not
  // apply to tqc (only when gfwn.enabled = true)").
  std::string not_applicable(std::string_view key) const;

  // --- values -----------------------------------------------------------------------------
  // The value as text: shortest round-trip form for numbers, true/false, the raw text.
  std::string get(std::string_view key) const;
  std::string get_toml(std::string_view key) const;  // a string quoted, the rest as get()
  // Where the value was last set ("" when it is the default).
  const std::string& origin(std::string_view key) const;

  // Checks `text` as a value of `key` by itself and stores it; throws SettingError.
  void assign(std::string_view key, std::string_view text, std::string_view origin);
  // assign, then the rules that read `key`; on a refusal the old value stays.
  void set(std::string_view key, std::string_view text, std::string_view origin);
  // A change while a run trains: `key` must be live and apply to the run, then set().
  void set_live(std::string_view key, std::string_view text, std::string_view origin);
  // What set_live would refuse, without changing anything (nothing when it would accept).
  std::optional<SettingProblem> live_problem(std::string_view key, std::string_view text,
                                             std::string_view origin);
  // Every rule; throws SettingError for the first that fails, naming the origin of the
  // setting it names.
  void check_rules() const;
  // Every problem of the values as they are (each value's own range, then the rules): for
  // structs filled in directly (the scene editor) rather than through assign.
  std::vector<SettingProblem> problems(std::string_view origin = "") const;

  // Every setting with its declaration and value, in declaration order (SettingState).
  std::vector<SettingState> states();

  // Reads a TOML document of [section] tables of key = value, with assign for each (the
  // rules are not checked: call check_rules once every layer is in). An unknown section or
  // key, a wrong type, a hexadecimal number or a bad value throws SettingError naming
  // "ORIGIN:LINE"; a text that is not TOML throws InputError "ORIGIN:LINE:COLUMN: ...".
  void load_toml(std::string_view text, std::string_view origin);
  // The same for the tables named in `sections` only (a scene's [reward] and [grasp]; the
  // other tables are left alone), returning every problem instead of throwing at the first.
  std::vector<SettingProblem> load_toml_sections(std::string_view text, std::string_view origin,
                                                 const std::vector<std::string>& sections);
  void load_toml_file(const std::filesystem::path& path);  // a regular file, size-limited
  // Every setting, grouped by section in declaration order: what config.toml holds.
  std::string to_toml() const;

 private:
  using Target = std::variant<double*, int*, std::int64_t*, bool*, std::string*>;
  struct Entry {
    SettingInfo info;
    Target target;
    const void* flag = nullptr;  // the applies_if boolean, until resolved to info.applies_if
    std::string origin;
  };
  struct Rule {
    std::vector<std::string> keys;
    std::function<std::string()> check;
  };

  template <class T>
  static ValueType value_type() {
    if constexpr (std::is_same_v<T, double>) return ValueType::Real;
    else if constexpr (std::is_same_v<T, bool>) return ValueType::Boolean;
    else if constexpr (std::is_same_v<T, std::string>) return ValueType::Text;
    else {
      static_assert(std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>,
                    "a setting is a double, int, std::int64_t, bool or std::string");
      return ValueType::Integer;
    }
  }
  Entry& add_entry(std::string_view name, ValueType type);
  void resolve_flags();
  const Entry* find(std::string_view key) const;
  Entry& entry(std::string_view key, std::string_view origin, std::string_view text);
  std::optional<SettingProblem> rule_problem(const Rule& r, std::string_view key) const;
  std::vector<SettingProblem> read_toml(std::string_view text, std::string_view origin,
                                        const std::vector<std::string>* sections, bool collect);

  std::deque<Entry> entries_;
  std::vector<Rule> rules_;
  std::string section_;  // while a section's fields are declared
};

// Every problem of one struct's values against its declarations (each value's own range;
// rules are declared across sections, see Settings::rule), with `section` as their section.
template <class Params>
std::vector<SettingProblem> section_problems(std::string_view section, const Params& params,
                                             std::string_view origin = "") {
  Params copy = params;
  Settings settings;
  settings.section(section, copy);
  return settings.problems(origin);
}

// One struct's values as the [section] table of a TOML file (what Settings::to_toml writes).
template <class Params>
std::string section_toml(std::string_view section, const Params& params) {
  Params copy = params;
  Settings settings;
  settings.section(section, copy);
  return settings.to_toml();
}

// A TOML basic string: quoted, with quotes, backslashes and control characters escaped.
std::string toml_quote(std::string_view s);

// Splits "key=value" (as given to --set) and trims both; throws InputError.
std::pair<std::string, std::string> split_assignment(std::string_view text,
                                                     std::string_view origin);

}  // namespace fragaria::input
