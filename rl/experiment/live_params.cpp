#include "rl/experiment/live_params.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>

#include "rl/experiment/experiment_config.h"
#include "rl/experiment/settings.h"

namespace fragaria::rl {

bool is_live_key(const std::string& key) {
  const auto starts = [&](const char* prefix) { return key.rfind(prefix, 0) == 0; };
  return starts("reward.") || starts("grasp.") || key == "dl2.lambda0" || key == "dl2.horizon_steps" ||
         key == "gfwn.groups" || key == "agent.learning_rate";
}

std::vector<std::string> live_keys_help() {
  return {"reward.* (delta1, delta2, delta3, d_phi, ...)", "grasp.*", "dl2.lambda0",
          "dl2.horizon_steps", "gfwn.groups", "agent.learning_rate"};
}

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
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot open schedule file");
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
    const std::string where = path.string() + ":" + std::to_string(line_no);
    const auto space = line.find_first_of(" \t");
    if (space == std::string::npos) {
      throw std::invalid_argument(where + ": '" + line + "': expected STEP KEY=VALUE");
    }
    ParamChange change;
    const std::string step_text = line.substr(0, space);
    auto [ptr, ec] = std::from_chars(step_text.data(), step_text.data() + step_text.size(),
                                     change.at_step);
    if (ec != std::errc() || ptr != step_text.data() + step_text.size() || change.at_step < 0) {
      throw std::invalid_argument(where + ": '" + step_text +
                                  "': expected a non-negative step count");
    }
    auto [key, value] = split_assignment(line.substr(line.find_first_not_of(" \t", space)), where);
    if (!is_live_key(key)) {
      const BoundConfig all;
      if (!all.settings.has(key)) {
        throw std::invalid_argument(where + ": '" + key +
                                    "': unknown setting (`fragaria train --list-settings` lists "
                                    "them)");
      }
      std::string live;
      for (const auto& k : live_keys_help()) live += (live.empty() ? "" : ", ") + k;
      throw std::invalid_argument(where + ": '" + key +
                                  "' cannot be changed during training (these can: " + live + ")");
    }
    change.key = key;
    change.value = value;
    out.push_back(std::move(change));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ParamChange& a, const ParamChange& b) { return a.at_step < b.at_step; });
  return out;
}

}  // namespace fragaria::rl
