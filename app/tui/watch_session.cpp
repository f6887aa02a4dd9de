// A read-only session over a run directory (docs/run-directory.md): what `fragaria tui
// --watch DIR` shows for a run trained elsewhere (`fragaria train`, a cluster job) or
// finished. Needs no trainer: the files are read through rl/rundir.
#include <chrono>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "app/tui/session.h"
#include "sim/input/input_error.h"
#include "sim/input/text_file.h"
#include "rl/experiment/experiment_config.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/events.h"
#include "rl/rundir/layout.h"

namespace fragaria::app::tui {
namespace {

namespace fs = std::filesystem;

class WatchSession final : public TrainingSession {
  // The run's settings now: config.toml holds them as the run started; the "param" events
  // say what changed since.
  rl::ExperimentConfig with_live_changes(const rl::ExperimentConfig& start) const {
    rl::BoundConfig b(start);
    std::vector<rl::LiveChange> changes;
    try {
      changes = rl::read_live_changes(dir_);
    } catch (const InputError&) {
      // A damaged log: the settings as they began (the events' reading says why).
    }
    for (const rl::LiveChange& c : changes) {
      try {
        b.settings.assign(c.key, c.value, rl::kEventsFile);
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
      const fs::path file = dir_ / rl::kConfigFile;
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
    // learner.csv (a run from before it, or the authors' logs, has none): the same rules.
    try {
      if (fs::exists(dir_ / rl::kLearnerFile)) s.learner = rl::read_learner(dir_ / rl::kLearnerFile);
    } catch (const InputError& e) {
      if (!watching_) throw;
      s.learner = snap_.learner;
    }
    if (!s.epochs.empty()) {
      s.current = s.epochs.back();
      s.progress.step = s.epochs.back().epoch;
      s.progress.epoch = static_cast<int>(s.epochs.size());
      s.progress.last_success_rate = s.epochs.back().success_rate;
      s.progress.last_reward = s.epochs.back().reward;
    }

    // As with epochs.csv: a row or line being written waits for the next reload, damage
    // found later keeps what was read before.
    rl::RecentEpisodes recent;
    try {
      recent = rl::read_recent_episodes(dir_, rl::kRecentEpisodes);
    } catch (const std::invalid_argument& e) {
      if (!watching_) throw InputError(e.what());
      recent.episodes = snap_.recent_episodes;
      recent.with_terms = snap_.episode_terms;
      if (epochs_error.empty()) epochs_error = e.what();
    }
    s.recent_episodes = std::move(recent.episodes);
    s.episode_terms = recent.with_terms;

    try {
      for (const rl::Event& e : rl::read_events(dir_)) {
        if (e.type == "param") s.change_steps.push_back(e.step);
        s.recent_events.push_back(e.line);
        if (s.recent_events.size() > 50) s.recent_events.pop_front();
      }
    } catch (const InputError& e) {
      if (!watching_) throw;
      s.change_steps = snap_.change_steps;
      s.recent_events = snap_.recent_events;
      if (epochs_error.empty()) epochs_error = e.what();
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
  if (!fs::exists(run_dir / rl::kConfigFile) || !fs::exists(run_dir / rl::kEpochsFile)) {
    throw InputError(run_dir.string() +
                                ": not a run directory (expected config.toml and epochs.csv)");
  }
  return std::make_unique<WatchSession>(run_dir);
}

}  // namespace fragaria::app::tui
