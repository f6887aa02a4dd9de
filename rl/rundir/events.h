// events.jsonl, the event log of a run (docs/run-directory.md): one flat JSON object a
// line with at least `step` and `type`. The reader of such a line (also used for a sweep's
// attempts.jsonl) and of the live changes a run's log records.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl {

inline constexpr std::string_view kEventsFile = "events.jsonl";

// The fields of one flat JSON object, values kept as text (strings unescaped, numbers and
// true/false/null as written). False for a line that is not such an object.
bool parse_flat_json(std::string_view line, std::map<std::string, std::string>& out);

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
// resumed run never had them). No events.jsonl (the authors' logs have none): no changes.
// A last line without its line end is a line still being written, left out. Throws
// std::invalid_argument naming the file and the line for a line that is not a flat JSON
// object, has no whole `step` >= 0 or no `type`, or is a "param" line without `key` or
// `value`.
std::vector<LiveChange> read_live_changes(const std::filesystem::path& run_dir);

}  // namespace fragaria::rl
