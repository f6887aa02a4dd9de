// A read-only session over a run directory (docs/run-directory.md): what `fragaria tui
// --watch DIR` shows for a run trained elsewhere (`fragaria train`, a cluster job) or
// finished. Needs no trainer: the files are parsed here.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "app/tui/session.h"

namespace fragaria::app::tui {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& s) {
  return s.empty() ? 0.0 : std::strtod(s.c_str(), nullptr);
}

// [section] key = value lines of config.toml, as "section.key" -> value text (quotes off).
std::map<std::string, std::string> read_config(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::ifstream in(file);
  std::string line, section;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos && line.find('"') == std::string::npos) line.erase(hash);
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '[') {
      section = line.substr(first + 1, line.find(']') - first - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      const auto a = s.find_first_not_of(" \t\"");
      const auto b = s.find_last_not_of(" \t\"");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    out[section + "." + trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return out;
}

// The integer after "key": in a JSON line, or `fallback`.
long long json_int(const std::string& line, const std::string& key, long long fallback) {
  const auto at = line.find("\"" + key + "\":");
  if (at == std::string::npos) return fallback;
  return std::strtoll(line.c_str() + at + key.size() + 3, nullptr, 10);
}

const char* const kPanelKeys[] = {"reward.delta1",     "reward.delta2",      "reward.delta3",
                                  "reward.d_phi_m",    "gfwn.groups",        "dl2.lambda0",
                                  "dl2.horizon_steps", "agent.learning_rate"};

class WatchSession final : public TrainingSession {
 public:
  explicit WatchSession(fs::path dir) : dir_(std::move(dir)) { reload(); }

  rl::TrainerSnapshot snapshot() const override {
    std::lock_guard lock(mutex_);
    if (std::chrono::steady_clock::now() - loaded_ > std::chrono::seconds(1)) reload();
    return snap_;
  }
  void apply(const std::vector<std::pair<std::string, std::string>>&) override {}
  void set_paused(bool) override {}
  void single_step() override {}
  void checkpoint_now() override {}
  void stop(bool) override {}
  fs::path run_dir() const override { return dir_; }
  std::string scene_file() const override { return scene_; }
  std::vector<std::pair<std::string, std::string>> param_values() const override { return values_; }
  int hidden_units() const override { return hidden_units_; }
  bool controllable() const override { return false; }

 private:
  void reload() const {
    loaded_ = std::chrono::steady_clock::now();
    const auto config = read_config(dir_ / "config.toml");
    auto get = [&](const std::string& key, const std::string& fallback) {
      const auto it = config.find(key);
      return it == config.end() ? fallback : it->second;
    };
    rl::TrainerSnapshot s;
    std::string epochs_error;
    s.algo = get("train.algo", "?");
    s.scene = scene_ = get("train.scene", "");
    s.run_dir = dir_.string();
    s.seed = std::atoll(get("train.seed", "0").c_str());
    const int steps_per_epoch = std::atoi(get("train.steps_per_epoch", "1980").c_str());
    s.progress.epochs = std::atoi(get("train.epochs", "111").c_str());
    s.progress.total_steps = static_cast<std::int64_t>(steps_per_epoch) * s.progress.epochs;
    hidden_units_ = std::atoi(get("agent.hidden_units", "256").c_str());
    values_.clear();
    for (const char* key : kPanelKeys) {
      if (config.count(key)) values_.emplace_back(key, config.at(key));
    }

    // The trainer may be writing the last row: the live reading leaves it for the next reload.
    // A damaged file is refused when the watch begins; later, the rows read before stay.
    try {
      s.epochs = rl::read_epochs(dir_ / rl::kEpochsFile, rl::EpochsReading::kLive).rows;
    } catch (const std::invalid_argument& e) {
      if (!watching_) throw;
      s.epochs = snap_.epochs;
      epochs_error = e.what();
    }
    if (!s.epochs.empty()) {
      s.current = s.epochs.back();
      s.progress.step = s.epochs.back().epoch;
      s.progress.epoch = static_cast<int>(s.epochs.size());
      s.progress.last_success_rate = s.epochs.back().success_rate;
      s.progress.last_reward = s.epochs.back().reward;
    }

    std::string line;
    std::ifstream episodes(dir_ / "episodes.csv");
    std::getline(episodes, line);
    std::deque<rl::EpisodeRecord> recent;
    while (std::getline(episodes, line)) {
      const auto c = split_csv(line);
      if (c.size() < 18) continue;
      rl::EpisodeRecord e;
      e.episode = static_cast<std::int64_t>(number(c[0]));
      e.start_step = static_cast<std::int64_t>(number(c[2]));
      e.steps = static_cast<int>(number(c[3]));
      e.episode_return = number(c[4]);
      e.picks = static_cast<int>(number(c[5]));
      e.targets = static_cast<int>(number(c[6]));
      e.success = c[7] == "1";
      e.terminated = c[8] == "1";
      e.truncated = c[9] == "1";
      recent.push_back(e);
      if (recent.size() > 20) recent.pop_front();
    }
    s.recent_episodes = std::move(recent);

    std::ifstream events(dir_ / "events.jsonl");
    while (std::getline(events, line)) {
      if (line.find("\"type\":\"param\"") != std::string::npos) {
        s.change_steps.push_back(json_int(line, "step", 0));
      }
      s.recent_events.push_back(line);
      if (s.recent_events.size() > 50) s.recent_events.pop_front();
    }
    s.state = s.progress.total_steps > 0 && s.progress.step >= s.progress.total_steps
                  ? rl::RunState::Finished
                  : rl::RunState::Running;
    s.message = epochs_error.empty() ? "watching " + dir_.string() : epochs_error;
    snap_ = std::move(s);
    watching_ = true;
  }

  fs::path dir_;
  mutable std::mutex mutex_;
  mutable std::chrono::steady_clock::time_point loaded_;
  mutable rl::TrainerSnapshot snap_;
  mutable std::string scene_;
  mutable std::vector<std::pair<std::string, std::string>> values_;
  mutable int hidden_units_ = 256;
  mutable bool watching_ = false;  // a first reload succeeded
};

}  // namespace

std::unique_ptr<TrainingSession> watch_run(const fs::path& run_dir) {
  if (!fs::exists(run_dir / "config.toml") || !fs::exists(run_dir / "epochs.csv")) {
    throw std::invalid_argument(run_dir.string() +
                                ": not a run directory (expected config.toml and epochs.csv)");
  }
  return std::make_unique<WatchSession>(run_dir);
}

}  // namespace fragaria::app::tui
