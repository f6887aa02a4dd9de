// Live parameter changes: (key, value) messages that a running trainer applies at the next
// step boundary. The TUI sends them through a ParamQueue; a schedule file (`STEP key=value`
// per line) sends them from the command line. Which settings may change live, and to what,
// is the settings' declaration's to say (sim/input/setting.h, docs/settings.md).
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "rl/rundir/events.h"

namespace fragaria::rl {

struct ExperimentConfig;

struct ParamChange {
  std::string key;    // e.g. "reward.delta1"
  std::string value;  // as text, read by the trainer's settings
  std::int64_t at_step = 0;  // for schedules: apply once this many steps have run
  std::string origin;  // "FILE:LINE" of a schedule line, "the TUI", ...
};

// A thread-safe queue: the TUI pushes, the trainer drains between steps.
class ParamQueue {
 public:
  void push(ParamChange change);
  std::vector<ParamChange> drain();

 private:
  std::mutex mutex_;
  std::deque<ParamChange> changes_;
};

// Reads a schedule file (a regular file, size-limited): blank lines and `#` comments are
// skipped, every other line is `STEP KEY=VALUE`. Returned sorted by step (stable), each
// with its FILE:LINE. Throws InputError naming the file, line and text. The keys and values
// are checked against a run's configuration by check_schedule.
std::vector<ParamChange> read_schedule(const std::filesystem::path& path);

// The same for a schedule's text, its lines named ORIGIN:LINE.
std::vector<ParamChange> parse_schedule(std::string_view text, const std::string& origin);

// Checks every change of `schedule` from index `first` on, in order, as the trainer will
// apply it to a run with `config`: a live setting that applies to the run, a valid value
// and the rules between settings, each from the values the changes before it left. Throws
// SettingError naming the change's origin (the schedule's file and line), key and value.
void check_schedule(const ExperimentConfig& config, const std::vector<ParamChange>& schedule,
                    std::size_t first = 0);

// A schedule file (read_schedule's format) holding `changes` in order, one `STEP key=value`
// line each, after a `#` line saying `title`: trained from the same config.toml, it applies
// each change at the step the run applied it (`fragaria schedule`). Throws InputError for a
// value that a schedule line cannot hold (a line end or a `#`).
std::string format_schedule(const std::vector<LiveChange>& changes, const std::string& title);

}  // namespace fragaria::rl
