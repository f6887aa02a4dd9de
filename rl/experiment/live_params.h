// Live parameter changes: (key, value) messages that a running trainer applies
// at the next step boundary. The TUI sends them through a ParamQueue; a
// schedule file (`step key=value` per line) sends them from the command line.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace fragaria::rl {

struct ParamChange {
  std::string key;    // e.g. "reward.delta1"
  std::string value;  // as text, parsed by the trainer's Settings
  std::int64_t at_step = 0;  // for schedules: apply once this many steps have run
};

// Keys a running trainer accepts; anything else is refused with a message.
bool is_live_key(const std::string& key);
std::vector<std::string> live_keys_help();

// A thread-safe queue: the TUI pushes, the trainer drains between steps.
class ParamQueue {
 public:
  void push(ParamChange change);
  std::vector<ParamChange> drain();

 private:
  std::mutex mutex_;
  std::deque<ParamChange> changes_;
};

// Reads a schedule file: blank lines and `#` comments are skipped, every other
// line is `STEP KEY=VALUE`. Returned sorted by step (stable). Throws
// std::invalid_argument naming the file, line and text.
std::vector<ParamChange> read_schedule(const std::filesystem::path& path);

}  // namespace fragaria::rl
