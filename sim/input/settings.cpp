#include "sim/input/settings.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/input/number_text.h"
#include "sim/input/text_file.h"

namespace fragaria::input {
namespace {

// A number in a phrase: shortest form, no forced ".0" ("0 to 10000", "above 0").
std::string plain(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool outside(const SettingInfo& i, double v) {
  if (i.min && (i.min_open ? !(v > *i.min) : !(v >= *i.min))) return true;
  if (i.max && (i.max_open ? !(v < *i.max) : !(v <= *i.max))) return true;
  return i.whole && v != std::floor(v);
}

std::string expected_range(const SettingInfo& i) {
  std::string s = "expected " + range_text(i);
  if (!i.max_reason.empty()) s += " (" + i.max_reason + ")";
  return s;
}

// What a value of this type must look like, for a text that is none.
std::string expected_form(const SettingInfo& i, std::string_view text) {
  switch (i.type) {
    case ValueType::Real:
      if (looks_like_number(text)) return "expected a finite number (this one is out of range)";
      if (i.whole) return "expected a whole number (decimal or scientific notation, e.g. 100000 or 1e5)";
      return "expected a number (decimal or scientific notation, e.g. 80 or 1e-3)";
    case ValueType::Integer:
      if (parse_real(text)) return "expected a whole number";
      return "expected a whole number (decimal or scientific notation, e.g. 256 or 1e6)";
    case ValueType::Boolean:
      return "expected true or false";
    case ValueType::Text:
      return "expected one of " + joined(i.choices);
  }
  return "";
}

}  // namespace

std::string range_text(const SettingInfo& i) {
  std::string s;
  if (i.type == ValueType::Real && i.whole) s = "a whole number ";
  if (i.min && i.max && !i.min_open && !i.max_open) {
    s += (s.empty() ? "" : "from ") + plain(*i.min) + " to " + plain(*i.max);
  } else {
    std::string lo, hi;
    if (i.min) lo = (i.min_open ? "above " : "at least ") + plain(*i.min);
    if (i.max) hi = (i.max_open ? "below " : "at most ") + plain(*i.max);
    if (!lo.empty() && !hi.empty()) s += lo + " and " + hi;
    else if (!lo.empty() || !hi.empty()) s += lo + hi;
    else s += s.empty() ? "any number" : "";
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (!i.unit.empty()) s += " " + i.unit;
  return s;
}

std::string SettingProblem::message() const {
  std::string s;
  if (!origin.empty()) s = origin + ": ";
  s += key;
  if (!value.empty()) s += " = " + value;
  return s + ": " + expected;
}

SettingError::SettingError(SettingProblem problem)
    : InputError(problem.message()), problem_(std::move(problem)) {}

Settings::Entry& Settings::add_entry(std::string_view name, ValueType type) {
  if (section_.empty()) throw std::logic_error("a setting declared outside a section");
  const std::string key = section_ + "." + std::string(name);
  if (find(key)) throw std::logic_error("setting " + key + " declared twice");
  Entry& e = entries_.emplace_back();
  e.info.section = section_;
  e.info.name = std::string(name);
  e.info.key = key;
  e.info.label = std::string(name);
  e.info.type = type;
  return e;
}

void Settings::resolve_flags() {
  for (Entry& e : entries_) {
    if (!e.flag) continue;
    for (const Entry& f : entries_) {
      if (const auto* p = std::get_if<bool*>(&f.target); p && *p == e.flag) {
        e.info.applies_if = f.info.key;
        e.flag = nullptr;
        break;
      }
    }
  }
}

void Settings::rule(std::vector<std::string> keys, std::function<std::string()> check) {
  for (auto& k : keys) {
    // Declared inside a section (a struct's own rule): its names are the section's.
    if (!section_.empty() && k.find('.') == std::string::npos) k = section_ + "." + k;
    if (!find(k)) throw std::logic_error("a rule reads " + k + ", which is not declared");
  }
  rules_.push_back({std::move(keys), std::move(check)});
}

const Settings::Entry* Settings::find(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.info.key == key) return &e;
  }
  return nullptr;
}

Settings::Entry& Settings::entry(std::string_view key, std::string_view origin,
                                 std::string_view text) {
  if (const Entry* e = find(key)) return const_cast<Entry&>(*e);
  throw SettingError({std::string(origin), std::string(key), "'" + std::string(text) + "'",
                      "unknown setting (`fragaria train --list-settings` lists them)"});
}

std::vector<std::string> Settings::keys() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) out.push_back(e.info.key);
  return out;
}

std::vector<std::string> Settings::sections() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) {
    if (std::find(out.begin(), out.end(), e.info.section) == out.end()) {
      out.push_back(e.info.section);
    }
  }
  return out;
}

const SettingInfo& Settings::info(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) throw std::out_of_range("no setting " + std::string(key));
  if (e->flag) throw std::logic_error(e->info.key + ": its applies_if flag is not a setting");
  return e->info;
}

std::string Settings::variant() const {
  for (const Entry& e : entries_) {
    if (e.info.selects_variant) return get(e.info.key);
  }
  return "";
}

std::string Settings::not_applicable(std::string_view key) const {
  const SettingInfo& i = info(key);
  const std::string v = variant();
  const std::string run = v.empty() ? "this run" : v;
  if (!i.variants.empty() && !v.empty() &&
      std::find(i.variants.begin(), i.variants.end(), v) == i.variants.end()) {
    return "does not apply to " + run + " (only to " + joined(i.variants) + ")";
  }
  if (!i.applies_if.empty()) {
    const bool flag = *std::get<bool*>(find(i.applies_if)->target);
    if (flag != i.applies_if_value) {
      return "does not apply to " + run + " (only when " + i.applies_if + " = " +
             (i.applies_if_value ? "true" : "false") + ")";
    }
  }
  return "";
}

std::string Settings::get(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) throw std::out_of_range("no setting " + std::string(key));
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) return format_real(*p);
        else if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return *p;
        else return std::to_string(*p);
      },
      e->target);
}

std::string Settings::get_toml(std::string_view key) const {
  const std::string v = get(key);
  return info(key).type == ValueType::Text ? toml_quote(v) : v;
}

const std::string& Settings::origin(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) throw std::out_of_range("no setting " + std::string(key));
  return e->origin;
}

void Settings::assign(std::string_view key, std::string_view text, std::string_view origin) {
  Entry& e = entry(key, origin, text);
  const SettingInfo& i = e.info;
  const auto refuse = [&](std::string shown, std::string expected) {
    throw SettingError({std::string(origin), i.key, std::move(shown), std::move(expected)});
  };
  const std::string typed = "'" + std::string(text) + "'";
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          const auto v = parse_real(text);
          if (!v) refuse(typed, expected_form(i, text));
          if (outside(i, *v)) refuse(format_real(*v), expected_range(i));
          *p = *v;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (text != "true" && text != "false") refuse(typed, expected_form(i, text));
          *p = text == "true";
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (!i.choices.empty() &&
              std::find(i.choices.begin(), i.choices.end(), text) == i.choices.end()) {
            refuse(toml_quote(text), expected_form(i, text));
          }
          *p = std::string(text);
        } else {
          const auto v = parse_integer(text);
          if (!v) refuse(typed, expected_form(i, text));
          const double d = static_cast<double>(*v);
          if (outside(i, d)) refuse(std::to_string(*v), expected_range(i));
          if (*v < std::numeric_limits<T>::min() || *v > std::numeric_limits<T>::max()) {
            refuse(std::to_string(*v), "expected at most " +
                                           std::to_string(std::numeric_limits<T>::max()) +
                                           " in size");
          }
          *p = static_cast<T>(*v);
        }
      },
      e.target);
  e.origin = std::string(origin);
}

std::optional<SettingProblem> Settings::rule_problem(const Rule& r, std::string_view key) const {
  const std::string expected = r.check();
  if (expected.empty()) return std::nullopt;
  const Entry* e = find(key);
  return SettingProblem{e->origin, e->info.key, get_toml(key), expected};
}

void Settings::set(std::string_view key, std::string_view text, std::string_view origin) {
  Entry& e = entry(key, origin, text);
  const std::string old_text = get(key);
  const std::string old_origin = e.origin;
  assign(key, text, origin);
  for (const Rule& r : rules_) {
    if (std::find(r.keys.begin(), r.keys.end(), key) == r.keys.end()) continue;
    if (auto problem = rule_problem(r, key)) {
      assign(key, old_text, old_origin);  // it was valid
      e.origin = old_origin;
      throw SettingError(std::move(*problem));
    }
  }
}

void Settings::set_live(std::string_view key, std::string_view text, std::string_view origin) {
  Entry& e = entry(key, origin, text);
  const std::string shown = "'" + std::string(text) + "'";
  if (!e.info.live) {
    std::string live;
    for (const Entry& x : entries_) {
      if (x.info.live) live += (live.empty() ? "" : ", ") + x.info.key;
    }
    throw SettingError({std::string(origin), e.info.key, shown,
                        "cannot change while a run trains (these can: " + live + ")"});
  }
  if (const std::string why = not_applicable(key); !why.empty()) {
    throw SettingError({std::string(origin), e.info.key, shown, why});
  }
  set(key, text, origin);
}

std::optional<SettingProblem> Settings::live_problem(std::string_view key, std::string_view text,
                                                     std::string_view origin) {
  const Entry* e = find(key);
  const std::string old_text = e ? get(key) : "";
  const std::string old_origin = e ? e->origin : "";
  try {
    set_live(key, text, origin);
  } catch (const SettingError& error) {
    return error.problem();
  }
  assign(key, old_text, old_origin);
  const_cast<Entry*>(e)->origin = old_origin;
  return std::nullopt;
}

std::vector<SettingProblem> Settings::problems(std::string_view origin) const {
  std::vector<SettingProblem> out;
  std::vector<std::string> bad;
  for (const Entry& e : entries_) {
    const SettingInfo& i = e.info;
    const std::string at = origin.empty() ? e.origin : std::string(origin);
    std::string expected;
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) {
            if (!std::isfinite(*p)) expected = expected_form(i, "");
            else if (outside(i, *p)) expected = expected_range(i);
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (!i.choices.empty() &&
                std::find(i.choices.begin(), i.choices.end(), *p) == i.choices.end()) {
              expected = expected_form(i, *p);
            }
          } else if constexpr (!std::is_same_v<T, bool>) {
            if (outside(i, static_cast<double>(*p))) expected = expected_range(i);
          }
        },
        e.target);
    if (!expected.empty()) {
      out.push_back({at, i.key, get_toml(i.key), expected});
      bad.push_back(i.key);
    }
  }
  for (const Rule& r : rules_) {
    // A rule reads values that are each within range (K > 0 before K divides anything).
    bool readable = true;
    for (const auto& k : r.keys) {
      readable = readable && std::find(bad.begin(), bad.end(), k) == bad.end();
    }
    if (!readable) continue;
    // Named by the first of its settings that was given, else the first it reads.
    std::string key = r.keys.front();
    for (const auto& k : r.keys) {
      if (!find(k)->origin.empty()) {
        key = k;
        break;
      }
    }
    if (auto p = rule_problem(r, key)) {
      if (!origin.empty()) p->origin = std::string(origin);
      out.push_back(std::move(*p));
    }
  }
  return out;
}

void Settings::check_rules() const {
  const auto all = problems();
  if (!all.empty()) throw SettingError(all.front());
}

std::vector<SettingState> Settings::states() {
  std::vector<SettingState> out;
  for (const Entry& e : entries_) {
    const SettingInfo& i = e.info;
    SettingState s;
    s.key = i.key;
    s.label = i.label;
    s.unit = i.unit;
    s.doc = i.doc;
    s.value = get(i.key);
    s.live = i.live;
    s.not_applicable = not_applicable(i.key);
    if (i.type == ValueType::Text) {
      s.range = i.choices.empty() ? "text" : "one of " + joined(i.choices);
      s.choices = i.choices;
    } else if (i.type == ValueType::Boolean) {
      s.range = "true or false";
      s.choices = {"false", "true"};
    } else {
      s.range = range_text(i);
      const bool integer = i.type == ValueType::Integer || i.whole;
      if (integer && i.live && s.not_applicable.empty() && i.min && i.max &&
          *i.max - *i.min <= 4096) {
        for (auto v = static_cast<std::int64_t>(*i.min); v <= static_cast<std::int64_t>(*i.max);
             ++v) {
          const std::string text = std::to_string(v);
          if (!live_problem(i.key, text, "")) s.choices.push_back(text);
        }
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<SettingProblem> Settings::read_toml(std::string_view text, std::string_view origin,
                                                const std::vector<std::string>* sections,
                                                bool collect) {
  check_toml_text(text, origin);
  toml::table doc;
  try {
    doc = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << origin << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw InputError(msg.str());
  }
  std::vector<SettingProblem> out;
  const std::string where(origin);
  const auto report = [&](SettingProblem p) {
    if (!collect) throw SettingError(std::move(p));
    out.push_back(std::move(p));
  };
  for (const auto& [section_key, section_node] : doc) {
    const std::string section(section_key.str());
    if (sections && std::find(sections->begin(), sections->end(), section) == sections->end()) {
      continue;
    }
    const int section_line = static_cast<int>(section_node.source().begin.line);
    const std::string section_at = where + ":" + std::to_string(section_line);
    const auto* table = section_node.as_table();
    if (!table) {
      report({section_at, section, "", "expected a [" + section + "] table of settings",
              section_line});
      continue;
    }
    const bool known_section =
        std::find_if(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.info.section == section; }) != entries_.end();
    if (!known_section) {
      report({section_at, "[" + section + "]", "",
              "unknown section (the sections: " + joined(this->sections()) + ")", section_line});
      continue;
    }
    for (const auto& [name_key, node] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const int line = static_cast<int>(node.source().begin.line);
      const std::string at = where + ":" + std::to_string(line);
      const Entry* e = find(key);
      if (!e) {
        report({at, key, "", "unknown setting (`fragaria train --list-settings` lists them)",
                line});
        continue;
      }
      const bool text_field = e->info.type == ValueType::Text;
      std::string value;
      std::string shown;  // the value in messages, as written in the file
      std::string wrong;  // what is wrong with the node's type
      if (auto s = node.value_exact<std::string>()) {
        value = *s;
        shown = toml_quote(value);
        if (!text_field) wrong = expected_form(e->info, "") + ", not a quoted string";
      } else if (auto b = node.value_exact<bool>()) {
        shown = value = *b ? "true" : "false";
      } else if (const auto* n = node.as_integer()) {
        shown = value = std::to_string(n->get());
        constexpr auto radix = toml::value_flags::format_as_binary |
                               toml::value_flags::format_as_octal |
                               toml::value_flags::format_as_hexadecimal;
        if ((n->flags() & radix) != toml::value_flags::none) {
          wrong = "expected a number in decimal or scientific notation (not hexadecimal, octal "
                  "or binary)";
        }
      } else if (auto d = node.value_exact<double>()) {
        shown = value = format_real(*d);
      } else {
        wrong = "expected a number, true, false or a quoted string";
      }
      if (text_field && !node.is_string()) wrong = "expected a quoted string";
      if (!wrong.empty()) {
        report({at, key, shown, wrong, line});
        continue;
      }
      try {
        assign(key, value, at);
      } catch (const SettingError& error) {
        SettingProblem p = error.problem();
        p.line = line;
        report(std::move(p));
      }
    }
  }
  return out;
}

void Settings::load_toml(std::string_view text, std::string_view origin) {
  read_toml(text, origin, nullptr, false);
}

std::vector<SettingProblem> Settings::load_toml_sections(std::string_view text,
                                                         std::string_view origin,
                                                         const std::vector<std::string>& sections) {
  return read_toml(text, origin, &sections, true);
}

void Settings::load_toml_file(const std::filesystem::path& path) {
  load_toml(read_input_file(path, "config file"), path.string());
}

std::string Settings::to_toml() const {
  std::ostringstream out;
  std::string section;
  for (const Entry& e : entries_) {
    if (e.info.section != section) {
      if (!section.empty()) out << "\n";
      section = e.info.section;
      out << "[" << section << "]\n";
    }
    out << e.info.name << " = " << get_toml(e.info.key) << "\n";
  }
  return out.str();
}

std::string toml_quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::pair<std::string, std::string> split_assignment(std::string_view text,
                                                     std::string_view origin) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError(std::string(origin) + ": '" + std::string(text) + "': expected key=value");
  }
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return std::string(s);
  };
  return {trim(text.substr(0, eq)), trim(text.substr(eq + 1))};
}

}  // namespace fragaria::input
