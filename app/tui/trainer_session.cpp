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
#include "rl/agents/config.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/trainer.h"

namespace fragaria::app::tui {
namespace {

const char* const kPanelKeys[] = {"reward.delta1",     "reward.delta2",      "reward.delta3",
                                  "reward.d_phi_m",    "gfwn.groups",        "dl2.lambda0",
                                  "dl2.horizon_steps", "agent.learning_rate"};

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
  TrainerSession(std::unique_ptr<rl::Trainer> trainer, std::string scene,
                 std::vector<std::pair<std::string, std::string>> values, int hidden_units,
                 const rl::agents::AgentConfig& variant)
      : trainer_(std::move(trainer)),
        scene_(std::move(scene)),
        values_(std::move(values)),
        hidden_units_(hidden_units),
        has_gfwn_(variant.gfwn.enabled),
        has_dl2_(variant.dl2.enabled) {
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
    for (const auto& [key, value] : changes) trainer_->param_queue().push({key, value, 0});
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
  std::vector<std::pair<std::string, std::string>> param_values() const override { return values_; }
  int hidden_units() const override { return hidden_units_; }
  bool has_gfwn() const override { return has_gfwn_; }
  bool has_dl2() const override { return has_dl2_; }

 private:
  std::unique_ptr<rl::Trainer> trainer_;
  rl::RunControl control_;
  std::thread thread_;
  std::string scene_;
  std::vector<std::pair<std::string, std::string>> values_;
  int hidden_units_;
  bool has_gfwn_, has_dl2_;
  mutable std::mutex failure_mutex_;
  std::string failure_;  // what run() threw, if it did
};

}  // namespace

bool training_available() {
  return true;
}

std::unique_ptr<TrainingSession> start_session(const SessionRequest& request) {
  rl::BoundConfig bound;
  std::unique_ptr<rl::Trainer> trainer;
  const bool resume =
      !request.run_dir.empty() &&
      std::filesystem::exists(std::filesystem::path(request.run_dir) / "config.toml");
  if (resume) {
    bound.settings.load_toml_file(std::filesystem::path(request.run_dir) / "config.toml");
    trainer = rl::Trainer::resume(request.run_dir);
  } else {
    if (!request.config_file.empty()) bound.settings.load_toml_file(request.config_file);
    if (!request.scene_file.empty())
      bound.settings.set("train.scene", request.scene_file, "--scene");
    if (!request.algo.empty()) bound.settings.set("train.algo", request.algo, "the TUI");
    for (const auto& [key, value] : request.settings) bound.settings.set(key, value, "the TUI");
    rl::agents::config_for_variant(bound.config.train.algo);  // names the valid variants
    const std::string dir =
        request.run_dir.empty() ? default_run_dir(bound.config.train.algo) : request.run_dir;
    trainer = rl::Trainer::create(bound.settings.to_toml(), dir);
  }
  // The values the trainer runs with: after a resume, the live changes made before its
  // checkpoint included (config.toml holds the values the run started with).
  std::vector<std::pair<std::string, std::string>> values;
  for (const char* key : kPanelKeys) {
    if (bound.settings.has(key)) values.emplace_back(key, trainer->setting(key));
  }
  return std::make_unique<TrainerSession>(std::move(trainer), bound.config.train.scene,
                                          std::move(values), bound.config.agent.common.hidden_units,
                                          rl::agents::config_for_variant(bound.config.train.algo));
}

}  // namespace fragaria::app::tui
