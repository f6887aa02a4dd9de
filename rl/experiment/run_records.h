// The trainer's records beyond the paper's logs: every ended episode's actions
// (actions.bin), its reward terms and what their weights multiply (episode_terms.csv), and
// the learner's figures per epoch (learner.csv). The trainer tells it what happened; it
// writes the files and says in a checkpoint how far they had got, so that a resumed run
// continues them exactly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rl/experiment/run_files.h"
#include "rl/rundir/actions.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/learner.h"

namespace fragaria::input {
class Settings;
}

namespace fragaria::rl {

using input::Settings;

// The logs' lengths at a checkpoint: a resume cuts each log back to them.
struct LogLengths {
  std::uint64_t epochs = 0, episodes = 0, contacts = 0, events = 0;
};

// The paper's logs of a run, written line by line: epochs.csv, episodes.csv, contacts.csv
// and events.jsonl (rl/rundir gives their names and rows).
struct RunLogs {
  AppendLog epochs, episodes, contacts, events;

  // A new run's: each file made with its header.
  static RunLogs create(const std::filesystem::path& dir);
  // A resumed run's: each file cut back to its length at the checkpoint.
  static RunLogs open_at(const std::filesystem::path& dir, const LogLengths& lengths);
  LogLengths lengths() const {
    return {epochs.bytes(), episodes.bytes(), contacts.bytes(), events.bytes()};
  }
  void sync();  // fsync of each: what they hold survives a crash
};

class RunRecords {
 public:
  // A new run in `dir`: creates the three files. `settings` are the run's as config.toml
  // holds them (the base that start settings are told against).
  void create(const std::filesystem::path& dir, const Settings& settings);
  // A resumed run: `config_toml` its config.toml; then resume() with what checkpoint_blob()
  // gave (empty for a checkpoint written before these files existed: they start anew).
  void set_base(const Settings& config_toml);
  void resume(const std::filesystem::path& dir, const std::string& blob);

  // The live settings that differ from config.toml's (for an episode's reset).
  std::vector<std::pair<std::string, std::string>> changed_settings(const Settings& now) const;

  void on_update(double critic_loss, double actor_loss, double alpha_loss, double entropy,
                 double dl2_term, double lambda);
  // An ended episode: its row, and the actions record (episode and seed as in `e`).
  void end_episode(const EpisodeRecord& e, const EpisodeActions& actions);
  // An ended epoch; the figures of its updates start again from zero.
  LearnerRow end_epoch(std::int64_t epoch, std::int64_t updates, double alpha,
                       double steps_per_s, double updates_per_s);

  std::string checkpoint_blob() const;  // the files' lengths and the epoch's sums so far
  void sync();

 private:
  AppendLog actions_, terms_, learner_;
  LearnerSums sums_;
  std::vector<std::pair<std::string, std::string>> base_;  // live key -> config.toml value
};

}  // namespace fragaria::rl
