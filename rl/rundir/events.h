// events.jsonl, the event log of a run (docs/run-directory.md): one flat JSON object a
// line with at least `step` and `type`. Its writer (JsonLine, also for a sweep's
// attempts.jsonl), the reader of one line and of a whole log, and the live changes a run's
// log records; read and written with nlohmann-json (in the .cpp only).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fragaria::rl {

inline constexpr std::string_view kEventsFile = "events.jsonl";

// A JSON object written as one line: {"step":..,"type":..,...}, members in the order added.
class JsonLine {
 public:
  JsonLine(std::int64_t step, std::string_view type);
  JsonLine& add(std::string_view key, std::string_view value);  // a string
  JsonLine& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
  JsonLine& add(std::string_view key, double value);  // shortest round trip; NaN as "nan"
  JsonLine& add(std::string_view key, std::int64_t value);
  JsonLine& add(std::string_view key, int value) { return add(key, static_cast<std::int64_t>(value)); }
  JsonLine& add(std::string_view key, bool value);
  // An already-encoded value (a setting's TOML text is one); throws std::logic_error for
  // text that is not a JSON value.
  JsonLine& add_raw(std::string_view key, std::string_view json);
  std::string str() const { return text_ + "}"; }

 private:
  std::string text_;
};

// The members of one JSON object in file order, values as text: strings unescaped, the rest
// as JSON writes them (80, 0.5, true, null, [1,2]). False for a line that is not an object.
bool parse_json_fields(std::string_view line,
                       std::vector<std::pair<std::string, std::string>>& out);
// The same, by name.
bool parse_flat_json(std::string_view line, std::map<std::string, std::string>& out);

// One line of events.jsonl.
struct Event {
  std::int64_t step = 0;
  std::string type;
  std::vector<std::pair<std::string, std::string>> fields;  // every member (step, type too)
  std::string line;                                         // as written
  int line_number = 0;                                      // in the file, from 1

  bool has(std::string_view key) const;
  std::string get(std::string_view key) const;  // its text, "" when absent
};

// The events of the run in `run_dir`, in file order. No events.jsonl (the authors' logs have
// none): none. A last line without its line end is a line still being written, left out;
// blank lines are skipped. Throws InputError naming the file and the line for a line that
// is not a JSON object, has no whole `step` >= 0 or no `type`.
std::vector<Event> read_events(const std::filesystem::path& run_dir);

// A setting changed while the run trained (a "param" line: from the TUI or a schedule).
struct LiveChange {
  std::int64_t step = 0;  // environment steps when it took effect
  std::string key;        // e.g. "reward.delta1"
  std::string value;      // as the log writes it, e.g. "80"
  std::string previous;   // the value before, "" if the line does not say
  std::string source;     // "tui", "schedule", ... ("" if not said)
};

// The live changes of the run in `run_dir`, in the order applied, as the run has them now:
// a resume from a checkpoint drops the changes logged after the checkpoint's step (the
// resumed run never had them). Read as read_events; also throws InputError for a "param"
// line without `key` or `value`.
std::vector<LiveChange> read_live_changes(const std::filesystem::path& run_dir);

// Where a forked run (`train --fork`) began: its "fork" line, written once when the fork
// was made, after the parent's lines up to the checkpoint it started from.
struct ForkPoint {
  std::string parent;       // the parent run's directory, absolute
  std::int64_t step = 0;    // environment steps at the fork (the checkpoint's)
  std::int64_t epoch = 0;   // epochs the parent had finished there
  std::string checkpoint;   // the parent's checkpoint file it started from
};

// The fork point of the run in `run_dir`: the last "fork" line of its events.jsonl (a fork
// of a fork holds its parent's too, before it); nothing for a run that was not forked. Throws
// std::invalid_argument (InputError) like read_live_changes for a damaged line, and for a
// "fork" line without `parent` or a whole `epoch`.
std::optional<ForkPoint> read_fork(const std::filesystem::path& run_dir);

}  // namespace fragaria::rl
