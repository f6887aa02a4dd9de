// The TUI's training session: an rl::Trainer driven by run() on its own thread. The TUI
// thread only touches the trainer through snapshot(), the parameter queue and the
// RunControl flags, none of which waits on a training step.
#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "app/tui/session.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/trainer.h"
#include "rl/rundir/layout.h"

namespace fragaria::app::tui {
namespace {

std::string default_run_dir(const std::string& algo) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::gmtime(&now));
  std::string name = algo;
  for (char& c : name) {
    if (c == '+') c = '_';
  }
  std::filesystem::path dir = std::filesystem::path("runs") / (name + "-" + stamp);
  for (int i = 2; std::filesystem::exists(dir); ++i) {
    dir = std::filesystem::path("runs") / (name + "-" + stamp + "-" + std::to_string(i));
  }
  return dir.string();
}

class TrainerSession final : public TrainingSession {
 public:
  TrainerSession(std::unique_ptr<rl::Trainer> trainer, std::string scene)
      : trainer_(std::move(trainer)), scene_(std::move(scene)) {
    thread_ = std::thread([this] {
      // An exception must not leave the thread (std::terminate); the TUI shows it instead.
      try {
        trainer_->run(control_);
      } catch (const std::exception& e) {
        std::lock_guard lock(failure_mutex_);
        failure_ = e.what();
      }
    });
  }
  ~TrainerSession() override { stop(); }

  rl::TrainerSnapshot snapshot() const override {
    rl::TrainerSnapshot s = trainer_->snapshot();
    std::lock_guard lock(failure_mutex_);
    if (!failure_.empty()) {
      s.state = rl::RunState::Failed;
      s.message = failure_;
    }
    return s;
  }
  void apply(const std::vector<std::pair<std::string, std::string>>& changes) override {
    for (const auto& [key, value] : changes) trainer_->param_queue().push({key, value, 0, "the TUI"});
  }
  void set_paused(bool paused) override { control_.paused.store(paused); }
  void single_step() override {
    control_.paused.store(true);
    control_.single_steps.fetch_add(1);
  }
  void checkpoint_now() override { control_.checkpoint_now.store(true); }
  void stop(bool checkpoint = true) override {
    control_.checkpoint_on_stop.store(checkpoint);
    control_.stop.store(true);
    control_.paused.store(false);
    if (thread_.joinable()) thread_.join();
  }
  std::filesystem::path run_dir() const override { return trainer_->run_dir(); }
  std::string scene_file() const override { return scene_; }
  std::string check_change(const std::string& key, const std::string& text) const override {
    const auto problem = trainer_->check_change(key, text);
    return problem ? problem->expected : "";
  }

 private:
  std::unique_ptr<rl::Trainer> trainer_;
  rl::RunControl control_;
  std::thread thread_;
  std::string scene_;
  mutable std::mutex failure_mutex_;
  std::string failure_;  // what run() threw, if it did
};

}  // namespace

bool training_available() {
  return true;
}

std::unique_ptr<TrainingSession> start_session(const SessionRequest& request) {
  std::unique_ptr<rl::Trainer> trainer;
  const bool resume =
      !request.run_dir.empty() &&
      std::filesystem::exists(std::filesystem::path(request.run_dir) / rl::kConfigFile);
  if (resume) {
    trainer = rl::Trainer::resume(request.run_dir);
  } else {
    rl::ConfigSources sources;
    sources.config_file = request.config_file;
    if (!request.scene_file.empty())
      sources.assignments.push_back({"train.scene", request.scene_file, "--scene"});
    if (!request.algo.empty()) sources.assignments.push_back({"train.algo", request.algo, "--algo"});
    for (const auto& [key, value] : request.settings)
      sources.assignments.push_back({key, value, "the TUI"});
    const rl::ExperimentConfig config = rl::resolve_config(sources);
    const std::string dir =
        request.run_dir.empty() ? default_run_dir(config.train.algo) : request.run_dir;
    trainer = rl::Trainer::create(config, dir);
  }
  const std::string scene = trainer->setting("train.scene");
  return std::make_unique<TrainerSession>(std::move(trainer), scene);
}

std::unique_ptr<TrainingSession> fork_session(const rl::ForkOptions& fork,
                                              const std::filesystem::path& out_dir) {
  auto trainer = rl::Trainer::fork(fork, out_dir);
  const std::string scene = trainer->setting("train.scene");
  return std::make_unique<TrainerSession>(std::move(trainer), scene);
}

}  // namespace fragaria::app::tui
