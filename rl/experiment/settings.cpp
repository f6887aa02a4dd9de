#include "rl/experiment/settings.h"

#include <toml++/toml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fragaria::rl {
namespace {

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Shortest text that reads back to the same double, always with a '.' or an
  // exponent so that TOML reads it as a float.
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  std::string s(buf, result.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

[[noreturn]] void bad(std::string_view origin, std::string_view key, std::string_view value,
                      std::string_view expected) {
  std::string msg(origin);
  msg += ": ";
  msg += key;
  msg += " = '";
  msg += value;
  msg += "': ";
  msg += expected;
  throw std::invalid_argument(msg);
}

template <class Int>
bool parse_int(std::string_view text, Int& out) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && begin != end;
}

bool parse_double(std::string_view text, double& out) {
  const std::string s(text);
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno != ERANGE && std::isfinite(out);
}

}  // namespace

int Settings::find(std::string_view key) const {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> Settings::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.key);
  return out;
}

std::vector<std::string> Settings::sections() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) {
    if (out.empty() || out.back() != e.section) {
      bool seen = false;
      for (const auto& s : out) seen = seen || s == e.section;
      if (!seen) out.push_back(e.section);
    }
  }
  return out;
}

std::string Settings::get(std::string_view key) const {
  const int i = find(key);
  if (i < 0) throw std::invalid_argument("unknown setting '" + std::string(key) + "'");
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) return format_double(*p);
        else if constexpr (std::is_same_v<T, float>) return format_double(static_cast<double>(*p));
        else if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return *p;
        else return std::to_string(*p);
      },
      entries_[static_cast<std::size_t>(i)].target);
}

std::string Settings::get_json(std::string_view key) const {
  const int i = find(key);
  const std::string v = get(key);
  if (std::holds_alternative<std::string*>(entries_[static_cast<std::size_t>(i)].target)) {
    return toml_quote(v);
  }
  return v;
}

void Settings::validate_section(const std::string& section, std::string_view origin,
                                std::string_view key, std::string_view value) const {
  for (const auto& v : validators_) {
    if (v.section != section) continue;
    try {
      v.check();
    } catch (const std::invalid_argument& e) {
      bad(origin, key, value, e.what());
    }
  }
}

void Settings::set(std::string_view key, std::string_view value, std::string_view origin) {
  const int i = find(key);
  if (i < 0) {
    bad(origin, key, value, "unknown setting (`fragaria train --list-settings` lists them)");
  }
  Entry& e = entries_[static_cast<std::size_t>(i)];
  const std::string old = get(key);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
          double v = 0;
          if (!parse_double(value, v)) bad(origin, key, value, "expected a finite number");
          *p = static_cast<T>(v);
        } else if constexpr (std::is_same_v<T, bool>) {
          if (value == "true" || value == "1") *p = true;
          else if (value == "false" || value == "0") *p = false;
          else bad(origin, key, value, "expected true or false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          *p = std::string(value);
        } else {
          T v{};
          if (!parse_int(value, v)) bad(origin, key, value, "expected an integer");
          *p = v;
        }
      },
      e.target);
  try {
    validate_section(e.section, origin, key, value);
  } catch (...) {
    // Restore the previous value; it was valid.
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
            *p = static_cast<T>(std::strtod(old.c_str(), nullptr));
          } else if constexpr (std::is_same_v<T, bool>) {
            *p = old == "true";
          } else if constexpr (std::is_same_v<T, std::string>) {
            *p = old;
          } else {
            parse_int(old, *p);
          }
        },
        e.target);
    throw;
  }
}

void Settings::validate_all() const {
  for (const auto& v : validators_) {
    try {
      v.check();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("[" + v.section + "] " + e.what());
    }
  }
}

void Settings::load_toml_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument(path.string() + ": no such config file");
  }
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  load_toml_string(text.str(), path.string());
}

void Settings::load_toml_string(std::string_view text, std::string_view origin) {
  toml::table doc;
  try {
    doc = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << origin << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(msg.str());
  }
  const std::string where(origin);
  for (const auto& [section_key, section_node] : doc) {
    const std::string section(section_key.str());
    const auto* table = section_node.as_table();
    if (!table) {
      bad(where, section, "", "expected a [" + section + "] table of settings");
    }
    for (const auto& [name_key, node] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const int line = static_cast<int>(node.source().begin.line);
      const std::string at = where + ":" + std::to_string(line);
      std::string value;
      if (auto s = node.value_exact<std::string>()) value = *s;
      else if (auto b = node.value_exact<bool>()) value = *b ? "true" : "false";
      else if (auto n = node.value_exact<std::int64_t>()) value = std::to_string(*n);
      else if (auto d = node.value_exact<double>()) value = format_double(*d);
      else bad(at, key, "", "expected a number, boolean or string");
      const int i = find(key);
      if (i < 0) bad(at, key, value, "unknown setting");
      // A float in an integer field is a type error, not a silent truncation.
      const bool int_field = std::visit(
          [](auto* p) {
            using T = std::remove_pointer_t<decltype(p)>;
            return std::is_integral_v<T> && !std::is_same_v<T, bool>;
          },
          entries_[static_cast<std::size_t>(i)].target);
      if (int_field && node.is_floating_point()) bad(at, key, value, "expected an integer");
      const bool string_field = std::holds_alternative<std::string*>(
          entries_[static_cast<std::size_t>(i)].target);
      if (string_field != node.is_string()) {
        bad(at, key, value, string_field ? "expected a quoted string" : "expected a bare value");
      }
      set(key, value, at);
    }
  }
}

std::string Settings::to_toml() const {
  std::ostringstream out;
  std::string section;
  for (const auto& e : entries_) {
    if (e.section != section) {
      if (!section.empty()) out << "\n";
      section = e.section;
      out << "[" << section << "]\n";
    }
    const std::string v = get(e.key);
    out << e.name << " = "
        << (std::holds_alternative<std::string*>(e.target) ? toml_quote(v) : v) << "\n";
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
        if (static_cast<unsigned char>(c) < 0x20) {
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
    throw std::invalid_argument(std::string(origin) + ": '" + std::string(text) +
                                "': expected key=value");
  }
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return std::string(s);
  };
  return {trim(text.substr(0, eq)), trim(text.substr(eq + 1))};
}

}  // namespace fragaria::rl
