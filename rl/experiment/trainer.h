// Trainer: runs the picking environment and a learner through the paper's
// protocol, cuts steps into epochs, writes the run directory
// (docs/run-directory.md), checkpoints, resumes, transfers, and applies live
// parameter changes at step boundaries. One thread drives it (run() or
// step_once()); others talk to it only through RunControl, the ParamQueue and
// snapshot().
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/input/settings.h"
#include "rl/experiment/live_params.h"
#include "rl/experiment/metrics.h"
#include "rl/experiment/progress.h"
#include "rl/rundir/actions.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/learner.h"

namespace fragaria::sim {
class PickingEnv;
}

namespace fragaria::rl::agents {
class Agent;
}

namespace fragaria::rl {

struct ExperimentConfig;

// What to take from a finished run (the paper's transfer strategy, Section 2.4.4).
struct TransferOptions {
  std::filesystem::path from;  // empty: no transfer
  bool networks = true;        // actor, critics, target critics, entropy coefficient
  bool buffer = true;          // the replay buffer (the offline dataset)
};

// Where a fork starts (`train --fork`): a checkpoint of another run and the settings it
// changes there.
struct ForkOptions {
  std::filesystem::path parent;  // the run to fork
  // The checkpoint written at the end of this epoch (a kept one, train.keep_checkpoints, or
  // the latest when it is that epoch's); none: the parent's latest checkpoint.
  std::optional<int> at_epoch;
  // Live settings ("reward.delta1", "80") applied at the fork step, in order, as live
  // changes are (logged as "param" lines with source "fork").
  std::vector<std::pair<std::string, std::string>> settings;
  int threads = 0;  // learner threads of the fork, 0: the parent's train.threads
};

// Flags another thread may set while run() goes on.
struct RunControl {
  std::atomic<bool> stop{false};            // return Stopped (after a checkpoint, unless
  std::atomic<bool> checkpoint_on_stop{true};  //   this is false)
  std::atomic<bool> paused{false};          // run() idles between steps
  std::atomic<int> single_steps{0};         // while paused: steps still to do
  std::atomic<bool> checkpoint_now{false};  // checkpoint at the next step boundary
};

enum class RunState { Running, Paused, Finished, Stopped, Failed };

// The learner of a run of `config` in a world with these observation and action sizes
// (actions in +-env.action_limit_rad): what the trainer trains, a transfer loads and an
// evaluation acts with. Throws as agents::make_agent does.
std::unique_ptr<agents::Agent> make_run_agent(const ExperimentConfig& config, int obs_dim,
                                              int act_dim, std::uint64_t seed);

// The episodes a snapshot keeps (TrainerSnapshot::recent_episodes).
inline constexpr std::size_t kRecentEpisodes = 20;

// What the dashboard shows; copied out under a lock.
struct TrainerSnapshot {
  std::string algo, scene, run_dir;
  std::int64_t seed = 0;
  RunState state = RunState::Running;
  std::string message;  // why it stopped or failed
  ProgressState progress;
  std::vector<EpochRow> epochs;        // every finished epoch
  std::vector<LearnerRow> learner;     // the learner's figures of each (learner.csv)
  EpochRow current;                    // the epoch in progress, as it stands
  std::deque<EpisodeRecord> recent_episodes;  // newest last, at most kRecentEpisodes
  bool episode_terms = true;  // recent_episodes carry their reward terms (a watched run's
                              // logs without episode_terms.csv: false)
  std::deque<std::string> recent_events;      // newest last, at most 50
  std::vector<std::int64_t> change_steps;     // steps at which a live change applied
  double critic_loss = 0, actor_loss = 0, alpha = 0, lambda = 0, dl2_term = 0;
  std::int64_t updates = 0;
  // Every setting as the run has it now (live changes included), with its declaration: the
  // TUI's parameter panel is made from these.
  std::vector<input::SettingState> settings;
  bool has_gfwn = false;  // the learner has a GFWN layer (K applies)
  bool has_dl2 = false;   // ... a Dynamic L2 term (lambda0 and T apply)
  // The episode in progress as actions.bin records an episode (at the step of `progress`):
  // replayed, it gives the world as the trainer has it (the TUI's frame).
  EpisodeActions episode_now;
};

class Trainer {
 public:
  // A new run of `config` (resolve_config makes one from a command line's layers). Checks
  // it and every change of `schedule` (in step order, as they will apply), builds the
  // scene, env and agent, checks and creates `out_dir` (refused if it exists, is not
  // writable or lacks space), takes its lock (rl/rundir/run_lock.h, held while the trainer
  // lives), writes config.toml and the log headers, and applies `transfer`. Throws
  // InputError on bad input, before anything is written.
  static std::unique_ptr<Trainer> create(const ExperimentConfig& config,
                                         const std::filesystem::path& out_dir,
                                         const TransferOptions& transfer = {},
                                         std::vector<ParamChange> schedule = {});
  // Continues a stopped or killed run from its last checkpoint, with the configuration the
  // checkpoint recorded (live changes included); the logs are cut back to what the
  // checkpoint recorded. `schedule` changes at steps not yet reached still apply (checked
  // first, like create's). Refused with InputError before anything is written: a run that
  // another process holds (its lock, named by process id), a config.toml whose values were
  // edited since the run began. A finished run is left as it is: state() is Finished and
  // nothing is written (its finish event stays).
  static std::unique_ptr<Trainer> resume(const std::filesystem::path& run_dir,
                                         std::vector<ParamChange> schedule = {});
  // A new run in `out_dir` that continues another from one of its checkpoints (networks,
  // optimiser states, buffer, counters, generators, and the logs up to it) exactly as the
  // parent would have, with `fork.settings` applied at the fork step: every setting checked
  // as a live change is, then `schedule`'s changes at steps from the fork step on. The
  // events log gets a "fork" line naming the parent, the epoch and the step (read_fork), and
  // the new run checkpoints at once. Throws InputError on bad input (a missing run or
  // checkpoint, an epoch with no checkpoint, a refused setting) before anything is written.
  static std::unique_ptr<Trainer> fork(const ForkOptions& fork,
                                       const std::filesystem::path& out_dir,
                                       std::vector<ParamChange> schedule = {});
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // Runs to the end of the protocol, a stop request or a failure. `on_progress`
  // is called at most every 100 ms and at each epoch end (epoch_end = true).
  using ProgressFn = std::function<void(const ProgressState&, bool epoch_end)>;
  RunState run(RunControl& control, const ProgressFn& on_progress = {});
  // One environment step (and its updates, epoch end, checkpoint). Returns
  // false once the run is finished or failed.
  bool step_once();
  // Writes a checkpoint now (also what SIGINT and RunControl::stop do).
  void checkpoint();

  ParamQueue& param_queue();
  TrainerSnapshot snapshot() const;
  std::int64_t step() const;
  std::int64_t total_steps() const;
  const std::filesystem::path& run_dir() const;
  // The failure message when step_once() returned false on a failure.
  const std::string& failure() const;
  // Running until the run finishes, stops or fails (Finished at once for a finished run
  // resumed).
  RunState state() const;
  // The value a setting ("reward.delta1", ...) has now, live changes included (after a
  // resume: as the checkpoint recorded them). Call it from the thread that runs the trainer,
  // or before run() starts.
  std::string setting(const std::string& key) const;
  // What a live change of `key` to `value` would be refused for, checked against the
  // settings the run has now (the trainer applies them with the same check); nothing when
  // it would be accepted. Safe to call from any thread.
  std::optional<input::SettingProblem> check_change(const std::string& key,
                                                    const std::string& value) const;

 private:
  struct Impl;
  explicit Trainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragaria::rl
