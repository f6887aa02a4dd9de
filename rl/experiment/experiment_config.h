// The whole configuration of a training run, one struct per concern, bound to
// one Settings so that config files, --set, config.toml in the run directory,
// live changes and the TUI all use the same "section.key" names.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "rl/agents/config.h"
#include "rl/experiment/settings.h"
#include "sim/picking_env.h"

namespace fragaria::rl {

// [train]: the run itself. Defaults are the paper's protocol.
struct TrainParams {
  std::string scene = "scenes/four.toml";
  std::string algo = "drfw-tqc";
  std::int64_t seed = 0;
  int steps_per_epoch = 1980;  // 200,000 / 101
  int epochs = 111;            // 219,780 steps
  int checkpoint_every_epochs = 1;
  // Learner threads: 0 picks automatic_threads() (below) when the run starts;
  // results do not depend on it.
  int threads = 0;
  bool log_contacts = true;    // contacts.csv
  // epochs.csv's reset_count counts the resets that began an episode in the epoch, as the
  // authors' logs did (rl/experiment/metrics.h): success_rate can then exceed 1.
  bool count_resets = false;

  std::int64_t total_steps() const {
    return static_cast<std::int64_t>(steps_per_epoch) * epochs;
  }

  template <class V>
  void for_each_field(V&& v) {
    v("scene", scene); v("algo", algo); v("seed", seed); v("steps_per_epoch", steps_per_epoch);
    v("epochs", epochs); v("checkpoint_every_epochs", checkpoint_every_epochs);
    v("threads", threads); v("log_contacts", log_contacts); v("count_resets", count_resets);
  }
  void validate() const {
    if (seed < 0) throw std::invalid_argument("seed must be 0 or more");
    if (steps_per_epoch < 1) throw std::invalid_argument("steps_per_epoch must be at least 1");
    if (epochs < 1) throw std::invalid_argument("epochs must be at least 1");
    if (checkpoint_every_epochs < 0) {
      throw std::invalid_argument("checkpoint_every_epochs must be >= 0 (0: only at the end)");
    }
    if (threads < 0 || threads > 64)
      throw std::invalid_argument("threads must be 0 (automatic) or 1 to 64");
  }
};

/// The learner threads of train.threads = 0: FRAGARIA_THREADS_PER_RUN when it is set (`sweep run`
/// sets it for its trainers: the cores over the jobs, at least 1), else the processors this
/// process may run on (its CPU affinity: a Slurm allocation, taskset), at most 2: after its first
/// phase, an update's phases have two tasks each (rl/agents/soft_agent.h), so a third thread
/// would wait. Measurements: docs/performance.md, "Thread defaults". Throws
/// std::invalid_argument for a FRAGARIA_THREADS_PER_RUN that is not 1 to 64.
int automatic_threads();

struct ExperimentConfig {
  TrainParams train;
  sim::EnvParams env;
  agents::AgentConfig agent;
};

// Registers every section of `config` in `settings` ([train], [env], [reward],
// [grasp], [agent], [tqc], [gfwn], [dl2], [sac], [ddpg]).
void bind_settings(ExperimentConfig& config, Settings& settings);

// A configuration and its settings view, kept together and in place.
struct BoundConfig {
  ExperimentConfig config;
  Settings settings;
  BoundConfig() { bind_settings(config, settings); }
  BoundConfig(const BoundConfig&) = delete;
  BoundConfig& operator=(const BoundConfig&) = delete;
};

}  // namespace fragaria::rl
