#include "rl/experiment/live_params.h"

#include <algorithm>
#include <sstream>

#include "sim/input/input_error.h"
#include "sim/input/number_text.h"
#include "sim/input/settings.h"
#include "sim/input/text_file.h"
#include "rl/experiment/experiment_config.h"

namespace fragaria::rl {

void ParamQueue::push(ParamChange change) {
  std::lock_guard lock(mutex_);
  changes_.push_back(std::move(change));
}

std::vector<ParamChange> ParamQueue::drain() {
  std::lock_guard lock(mutex_);
  std::vector<ParamChange> out(std::make_move_iterator(changes_.begin()),
                               std::make_move_iterator(changes_.end()));
  changes_.clear();
  return out;
}

std::vector<ParamChange> read_schedule(const std::filesystem::path& path) {
  return parse_schedule(input::read_input_file(path, "schedule"), path.string());
}

std::vector<ParamChange> parse_schedule(std::string_view text, const std::string& origin) {
  std::istringstream in{std::string(text)};
  std::vector<ParamChange> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    const std::string where = origin + ":" + std::to_string(line_no);
    const auto space = line.find_first_of(" \t");
    if (space == std::string::npos) {
      throw InputError(where + ": '" + line + "': expected STEP KEY=VALUE");
    }
    ParamChange change;
    const std::string step_text = line.substr(0, space);
    const auto step = input::parse_integer(step_text);
    if (!step || *step < 0 || step_text.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError(where + ": '" + step_text + "': expected a step count (0 or more)");
    }
    change.at_step = *step;
    auto [key, value] =
        input::split_assignment(line.substr(line.find_first_not_of(" \t", space)), where);
    change.key = key;
    change.value = value;
    change.origin = where;
    out.push_back(std::move(change));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ParamChange& a, const ParamChange& b) { return a.at_step < b.at_step; });
  return out;
}

void check_schedule(const ExperimentConfig& config, const std::vector<ParamChange>& schedule,
                    std::size_t first) {
  BoundConfig b(config);
  agents::apply_variant_flags(b.config.train.algo, b.config.agent);
  for (std::size_t i = first; i < schedule.size(); ++i) {
    const ParamChange& c = schedule[i];
    b.settings.set_live(c.key, c.value, c.origin);
  }
}

std::string format_schedule(const std::vector<LiveChange>& changes, const std::string& title) {
  std::string out = "# " + title + "\n";
  for (const auto& c : changes) {
    if (c.value.find_first_of("#\r\n") != std::string::npos || c.key.find_first_of("#=\r\n ") != std::string::npos)
      throw InputError("the change of " + c.key + " at step " + std::to_string(c.step) + " to '" +
                       c.value + "' cannot be written as a schedule line");
    out += std::to_string(c.step) + " " + c.key + "=" + c.value + "\n";
  }
  return out;
}

}  // namespace fragaria::rl
