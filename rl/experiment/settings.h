// Settings: a flat, typed view of parameter structs by "section.key", so that
// config files (TOML), `--set key=value`, run directories, live changes and the
// TUI all speak the same names. It binds to the structs it was given (it stores
// pointers to their fields): keep them alive and in place while it is used.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fragaria::rl {

class Settings {
 public:
  using Target = std::variant<double*, float*, int*, std::int64_t*, std::uint64_t*, bool*,
                              std::string*>;

  // Registers every field of `params` (a struct with for_each_field) under
  // `section`. A `validate()` member, if the struct has one, is called after
  // each change; it throws std::invalid_argument naming its key.
  template <class Params>
  void add_section(const std::string& section, Params& params) {
    params.for_each_field([&](const char* key, auto& field) { add(section, key, &field); });
    if constexpr (requires { params.validate(); }) {
      validators_.push_back({section, [&params] { params.validate(); }});
    }
  }

  // The same with an outside validator: validate(params) throws std::invalid_argument.
  template <class Params, class Validate>
  void add_section(const std::string& section, Params& params, Validate validate) {
    params.for_each_field([&](const char* key, auto& field) { add(section, key, &field); });
    validators_.push_back({section, [&params, validate] { validate(params); }});
  }

  bool has(std::string_view key) const { return find(key) >= 0; }
  std::vector<std::string> keys() const;
  std::vector<std::string> sections() const;

  // Parses `value` for the field's type and stores it, then validates its
  // section; on any error the old value is restored and std::invalid_argument
  // names `origin` (a file, "--set", "schedule line 3"...), the key and value.
  void set(std::string_view key, std::string_view value, std::string_view origin);
  // The value as text, the way set() reads it and to_toml() writes it.
  std::string get(std::string_view key) const;
  // The value as a JSON value: a number or boolean bare, a string quoted.
  std::string get_json(std::string_view key) const;

  // Reads a TOML document: [section] tables of key = value. Unknown sections
  // or keys, wrong types and invalid values are errors naming origin, key, value.
  void load_toml_file(const std::filesystem::path& path);
  void load_toml_string(std::string_view text, std::string_view origin);
  // Every registered key, grouped by section, in registration order.
  std::string to_toml() const;

  // Runs every section's validate(); throws std::invalid_argument.
  void validate_all() const;

 private:
  struct Entry {
    std::string section;
    std::string name;  // within the section
    std::string key;   // section.name
    Target target;
  };
  struct Validator {
    std::string section;
    std::function<void()> check;
  };

  template <class T>
  void add(const std::string& section, const char* name, T* field) {
    entries_.push_back({section, name, section + "." + name, Target{field}});
  }
  int find(std::string_view key) const;
  void validate_section(const std::string& section, std::string_view origin,
                        std::string_view key, std::string_view value) const;

  std::vector<Entry> entries_;
  std::vector<Validator> validators_;
};

// A TOML basic string: quoted, with quotes, backslashes and control characters escaped.
std::string toml_quote(std::string_view s);

// Splits "key=value" (as given to --set); throws std::invalid_argument.
std::pair<std::string, std::string> split_assignment(std::string_view text,
                                                     std::string_view origin);

}  // namespace fragaria::rl
