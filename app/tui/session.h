// What the TUI needs from a training run, behind an interface so that the front end
// does not depend on how the run is driven: the real one runs rl::Trainer on its own
// thread (app/tui/trainer_session.cpp); tests use a fake. Every call returns at once:
// the TUI never waits on training.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rl/experiment/trainer.h"

namespace fragaria::app::tui {

class TrainingSession {
 public:
  virtual ~TrainingSession() = default;
  // A copy of the trainer's latest published state (with every setting as the run has it,
  // and whether its learner has GFWN and DL2: what the parameter panel is made from).
  virtual rl::TrainerSnapshot snapshot() const = 0;
  // Live changes (key, value), applied by the trainer at its next step.
  virtual void apply(const std::vector<std::pair<std::string, std::string>>& changes) = 0;
  virtual void set_paused(bool paused) = 0;
  virtual void single_step() = 0;
  virtual void checkpoint_now() = 0;
  // Ends the run and joins its thread, with a checkpoint unless `checkpoint` is false.
  virtual void stop(bool checkpoint = true) = 0;
  virtual std::filesystem::path run_dir() const = 0;
  virtual std::string scene_file() const = 0;
  // What a live change of `key` to `text` would be refused for ("" when the trainer would
  // take it): the trainer's own check, against the settings it runs with now.
  virtual std::string check_change(const std::string& key, const std::string& text) const = 0;
  // False for a session that only watches a run directory: no pause, steps, changes.
  virtual bool controllable() const { return true; }
};

// How to start a run from the TUI's command line.
struct SessionRequest {
  std::string scene_file;   // --scene, "" = the config's (or scenes/four.toml)
  std::string config_file;  // --config, "" = defaults
  std::string run_dir;      // --run: resume it if it holds a run, else create it there
  std::string algo;         // "" = the config's
  // Settings over the configuration's ("reward.delta1", "80"), as --set gives them; a new
  // run only (a resumed run keeps its own).
  std::vector<std::pair<std::string, std::string>> settings;
};

// Whether this build can train (the trainer and the picking world are linked in).
bool training_available();
// Starts (or resumes) a run on its own thread. Throws InputError on bad input,
// std::runtime_error when the build cannot train.
std::unique_ptr<TrainingSession> start_session(const SessionRequest& request);
// Forks a run (rl::Trainer::fork: from `fork.parent`'s latest checkpoint unless
// `fork.at_epoch`, with `fork.settings` applied at the fork step) into `out_dir` and trains
// the fork on its own thread. Throws InputError on bad input (nothing is written then).
std::unique_ptr<TrainingSession> fork_session(const rl::ForkOptions& fork,
                                              const std::filesystem::path& out_dir);
// Watches a run directory that another process writes (or a finished run): epochs.csv,
// episodes.csv, events.jsonl and config.toml, re-read at most once a second. Read-only.
// Throws InputError when `run_dir` holds no run (no config.toml or epochs.csv).
std::unique_ptr<TrainingSession> watch_run(const std::filesystem::path& run_dir);

}  // namespace fragaria::app::tui
