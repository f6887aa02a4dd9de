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

#include <nlohmann/json.hpp>

#include "app/tui/session.h"
#include "sim/input/input_error.h"
#include "sim/input/text_file.h"
#include "rl/experiment/experiment_config.h"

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

// The integer after "key": in a JSON line, or `fallback`.
long long json_int(const std::string& line, const std::string& key, long long fallback) {
  const auto at = line.find("\"" + key + "\":");
  if (at == std::string::npos) return fallback;
  return std::strtoll(line.c_str() + at + key.size() + 3, nullptr, 10);
}

class WatchSession final : public TrainingSession {
  // The run's settings now: config.toml holds them as the run started; the "param" events
  // say what changed since.
  rl::ExperimentConfig with_live_changes(const rl::ExperimentConfig& start) const {
    rl::BoundConfig b(start);
    std::ifstream events(dir_ / "events.jsonl");
    std::string line;
    while (std::getline(events, line)) {
      const auto event = nlohmann::json::parse(line, nullptr, false);
      if (!event.is_object() || event.value("type", "") != "param") continue;
      const auto key = event.find("key"), value = event.find("value");
      if (key == event.end() || value == event.end() || !key->is_string()) continue;
      const std::string text = value->is_string() ? value->get<std::string>() : value->dump();
      try {
        b.settings.assign(key->get<std::string>(), text, "events.jsonl");
      } catch (const InputError&) {
        // A change the trainer applied reads back; one that does not is not shown.
      }
    }
    return b.config;
  }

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
  std::string check_change(const std::string&, const std::string&) const override {
    return "read-only: this run is trained elsewhere";
  }
  bool controllable() const override { return false; }

 private:
  void reload() const {
    loaded_ = std::chrono::steady_clock::now();
    rl::TrainerSnapshot s;
    std::string epochs_error;
    s.run_dir = dir_.string();
    try {
      const fs::path file = dir_ / "config.toml";
      const rl::ExperimentConfig config =
          rl::config_from_toml(input::read_input_file(file, "run configuration"), file.string());
      s.algo = config.train.algo;
      s.scene = scene_ = config.train.scene;
      s.seed = config.train.seed;
      s.progress.epochs = config.train.epochs;
      s.progress.total_steps = config.train.total_steps();
      s.settings = rl::describe_settings(with_live_changes(config));
      s.has_gfwn = rl::has_gfwn(config);
      s.has_dl2 = rl::has_dl2(config);
    } catch (const InputError& e) {
      s.algo = "?";
      s.message = e.what();
    }

    // The trainer may be writing the last row: the live reading leaves it for the next reload.
    // A damaged file is refused when the watch begins; later, the rows read before stay.
    try {
      s.epochs = rl::read_epochs(dir_ / rl::kEpochsFile, rl::EpochsReading::kLive).rows;
    } catch (const InputError& e) {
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
    if (s.message.empty()) s.message = epochs_error.empty() ? "watching " + dir_.string() : epochs_error;
    snap_ = std::move(s);
    watching_ = true;
  }

  fs::path dir_;
  mutable std::mutex mutex_;
  mutable std::chrono::steady_clock::time_point loaded_;
  mutable rl::TrainerSnapshot snap_;
  mutable std::string scene_;
  mutable bool watching_ = false;  // a first reload succeeded
};

}  // namespace

std::unique_ptr<TrainingSession> watch_run(const fs::path& run_dir) {
  if (!fs::exists(run_dir / "config.toml") || !fs::exists(run_dir / "epochs.csv")) {
    throw InputError(run_dir.string() +
                                ": not a run directory (expected config.toml and epochs.csv)");
  }
  return std::make_unique<WatchSession>(run_dir);
}

}  // namespace fragaria::app::tui
