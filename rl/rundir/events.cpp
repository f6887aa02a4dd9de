#include "rl/rundir/events.h"

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "rl/experiment/run_files.h"
#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// JSON text of a value; text that is not UTF-8 is written with replacement characters.
std::string dump(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string quoted(std::string_view text) { return dump(Json(std::string(text))); }

std::string text_of(const Json& value) {
  return value.is_string() ? value.get<std::string>() : dump(value);
}

// A whole number >= 0 written as digits (JSON's integer form).
bool whole_number(const std::string& text, std::int64_t& out) {
  if (text.empty() || text[0] == '-') return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

bool blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

}  // namespace

JsonLine::JsonLine(std::int64_t step, std::string_view type) {
  text_ = "{\"step\":" + std::to_string(step) + ",\"type\":" + quoted(type);
}

JsonLine& JsonLine::add(std::string_view key, std::string_view value) {
  text_ += ',';
  text_ += quoted(key);
  text_ += ':';
  text_ += quoted(value);
  return *this;
}
JsonLine& JsonLine::add(std::string_view key, double value) {
  return add_raw(key, format_number(value));
}
JsonLine& JsonLine::add(std::string_view key, std::int64_t value) {
  return add_raw(key, std::to_string(value));
}
JsonLine& JsonLine::add(std::string_view key, bool value) {
  return add_raw(key, value ? "true" : "false");
}
JsonLine& JsonLine::add_raw(std::string_view key, std::string_view json) {
  if (!Json::accept(json)) {
    throw std::logic_error("JsonLine: not a JSON value for " + std::string(key) + ": " +
                           std::string(json));
  }
  text_ += ',';
  text_ += quoted(key);
  text_ += ':';
  text_ += json;
  return *this;
}

bool parse_json_fields(std::string_view line,
                       std::vector<std::pair<std::string, std::string>>& out) {
  const Json j = Json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  for (const auto& [key, value] : j.items()) out.emplace_back(key, text_of(value));
  return true;
}

bool parse_flat_json(std::string_view line, std::map<std::string, std::string>& out) {
  std::vector<std::pair<std::string, std::string>> fields;
  if (!parse_json_fields(line, fields)) return false;
  for (auto& [key, value] : fields) out[key] = std::move(value);
  return true;
}

bool Event::has(std::string_view key) const {
  for (const auto& [k, v] : fields)
    if (k == key) return true;
  return false;
}

std::string Event::get(std::string_view key) const {
  for (const auto& [k, v] : fields)
    if (k == key) return v;
  return "";
}

std::vector<Event> read_events(const fs::path& run_dir) {
  const fs::path file = run_dir / kEventsFile;
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  std::vector<Event> events;
  int number = 0;
  for (std::size_t at = 0; at < text.size();) {
    const auto newline = text.find('\n', at);
    if (newline == std::string::npos) break;  // a line still being written
    const std::string_view line(text.data() + at, newline - at);
    at = newline + 1;
    ++number;
    if (blank(line)) continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    Event e;
    e.line = std::string(line);
    e.line_number = number;
    if (!parse_json_fields(line, e.fields))
      throw InputError(where + "not a flat JSON object: " + e.line);
    if (!e.has("step") || !whole_number(e.get("step"), e.step))
      throw InputError(where + "expected a whole \"step\" >= 0" +
                       (e.has("step") ? ", not " + e.get("step") : ""));
    if (!e.has("type")) throw InputError(where + "no \"type\"");
    e.type = e.get("type");
    events.push_back(std::move(e));
  }
  return events;
}

std::vector<LiveChange> read_live_changes(const fs::path& run_dir) {
  std::vector<LiveChange> changes;
  for (const Event& e : read_events(run_dir)) {
    if (e.type == "resume") {
      // The run went back to its checkpoint at `step`: what came after it never happened.
      while (!changes.empty() && changes.back().step > e.step) changes.pop_back();
    } else if (e.type == "param") {
      for (const char* needed : {"key", "value"})
        if (!e.has(needed))
          throw InputError((run_dir / kEventsFile).string() + ":" +
                           std::to_string(e.line_number) + ": a \"param\" line without \"" +
                           needed + "\"");
      changes.push_back({e.step, e.get("key"), e.get("value"), e.get("previous"), e.get("source")});
    }
  }
  return changes;
}

std::optional<ForkPoint> read_fork(const fs::path& run_dir) {
  std::optional<ForkPoint> fork;
  for (const Event& e : read_events(run_dir)) {
    if (e.type != "fork") continue;
    const std::string where =
        (run_dir / kEventsFile).string() + ":" + std::to_string(e.line_number) + ": ";
    ForkPoint f;
    f.step = e.step;
    f.parent = e.get("parent");
    if (f.parent.empty()) throw InputError(where + "a \"fork\" line without \"parent\"");
    if (!whole_number(e.get("epoch"), f.epoch))
      throw InputError(where + "a \"fork\" line without a whole \"epoch\" >= 0");
    f.checkpoint = e.get("checkpoint");
    fork = f;
  }
  return fork;
}

}  // namespace fragaria::rl
