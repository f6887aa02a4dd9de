#include "rl/rundir/events.h"

#include "sim/input/input_error.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// A whole number >= 0 written as digits (JSON's integer form).
bool whole_number(const std::string& text, std::int64_t& out) {
  if (text.empty() || text[0] == '-') return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

}  // namespace

bool parse_flat_json(std::string_view line, std::map<std::string, std::string>& out) {
  std::size_t i = 0;
  auto skip = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
  };
  auto read_string = [&](std::string& s) -> bool {
    if (i >= line.size() || line[i] != '"') return false;
    ++i;
    while (i < line.size() && line[i] != '"') {
      char c = line[i++];
      if (c == '\\') {
        if (i >= line.size()) return false;
        const char e = line[i++];
        switch (e) {
          case 'n':
            c = '\n';
            break;
          case 't':
            c = '\t';
            break;
          case 'r':
            c = '\r';
            break;
          case 'b':
            c = '\b';
            break;
          case 'f':
            c = '\f';
            break;
          case 'u': {
            if (i + 4 > line.size()) return false;
            unsigned code = 0;
            std::from_chars(line.data() + i, line.data() + i + 4, code, 16);
            i += 4;
            c = code < 0x80 ? static_cast<char>(code) : '?';
            break;
          }
          default:
            c = e;
        }
      }
      s += c;
    }
    if (i >= line.size()) return false;
    ++i;
    return true;
  };
  skip();
  if (i >= line.size() || line[i] != '{') return false;
  ++i;
  skip();
  if (i < line.size() && line[i] == '}') return true;
  while (i < line.size()) {
    skip();
    std::string key, value;
    if (!read_string(key)) return false;
    skip();
    if (i >= line.size() || line[i] != ':') return false;
    ++i;
    skip();
    if (i < line.size() && line[i] == '"') {
      if (!read_string(value)) return false;
    } else {
      const std::size_t start = i;
      int depth = 0;
      while (i < line.size() && (depth > 0 || (line[i] != ',' && line[i] != '}'))) {
        if (line[i] == '[' || line[i] == '{') ++depth;
        if (line[i] == ']' || line[i] == '}') --depth;
        ++i;
      }
      value = std::string(trim(line.substr(start, i - start)));
    }
    out[key] = value;
    skip();
    if (i < line.size() && line[i] == ',') {
      ++i;
      continue;
    }
    if (i < line.size() && line[i] == '}') return true;
    return false;
  }
  return false;
}

std::vector<LiveChange> read_live_changes(const fs::path& run_dir) {
  const fs::path file = run_dir / kEventsFile;
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  std::vector<LiveChange> changes;
  int number = 0;
  for (std::size_t at = 0; at < text.size();) {
    const auto newline = text.find('\n', at);
    if (newline == std::string::npos) break;  // a line still being written
    const std::string_view line(text.data() + at, newline - at);
    at = newline + 1;
    ++number;
    if (trim(line).empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    std::map<std::string, std::string> fields;
    if (!parse_flat_json(line, fields))
      throw InputError(where + "not a flat JSON object: " + std::string(trim(line)));
    std::int64_t step = 0;
    if (!fields.count("step") || !whole_number(fields["step"], step))
      throw InputError(where + "expected a whole \"step\" >= 0" +
                                  (fields.count("step") ? ", not " + fields["step"] : ""));
    if (!fields.count("type")) throw InputError(where + "no \"type\"");
    const std::string& type = fields["type"];
    if (type == "resume") {
      // The run went back to its checkpoint at `step`: what came after it never happened.
      while (!changes.empty() && changes.back().step > step) changes.pop_back();
    } else if (type == "param") {
      for (const char* needed : {"key", "value"})
        if (!fields.count(needed))
          throw InputError(where + "a \"param\" line without \"" + needed + "\"");
      changes.push_back(
          {step, fields["key"], fields["value"], fields["previous"], fields["source"]});
    }
  }
  return changes;
}

}  // namespace fragaria::rl
