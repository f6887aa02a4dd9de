// The whole configuration of a training run, one struct per concern, each setting declared
// once beside its field (sim/input/setting.h), so that config files, a scene's task sections,
// --set, schedules, config.toml in the run directory, live changes and the TUI all use the
// same "section.key" names and the same validator.
//
// A new run's configuration is resolved in layers, each overriding the one before:
//   defaults < the scene's [reward] and [grasp] < --config FILE < --set (and --scene, --algo...)
// and, once it trains, < schedule lines and live changes (docs/settings.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/input/settings.h"
#include "rl/agents/config.h"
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
  // Epoch checkpoints kept beside the latest (checkpoint/epoch-N.bin), for forks at an
  // earlier epoch (`train --fork DIR --at N`); 0 keeps only the latest.
  int keep_checkpoints = 0;
  // Learner threads: 0 picks automatic_threads() (below); results do not depend on it.
  int threads = 0;
  bool log_contacts = true;    // contacts.csv
  // epochs.csv's reset_count counts the resets that began an episode in the epoch, as the
  // authors' logs did (rl/experiment/metrics.h): success_rate can then exceed 1.
  bool count_resets = false;

  std::int64_t total_steps() const {
    return static_cast<std::int64_t>(steps_per_epoch) * epochs;
  }

  template <class V>
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("scene", s.scene).label("scene").doc("the scene file (TOML, docs/scene-format.md)");
    v.field("algo", s.algo).one_of(agents::variant_names()).selects_variant().label("algorithm")
        .doc("the learner: tqc, tqc+dl2, tqc+gfwn, drfw-tqc, sac or ddpg");
    v.field("seed", s.seed).min(0).label("seed").doc("seed of every random generator of the run");
    v.field("steps_per_epoch", s.steps_per_epoch).range(1, 1e9).unit("steps")
        .label("steps per epoch").doc("environment steps per epoch (a row of epochs.csv)");
    v.field("epochs", s.epochs).range(1, 1e6).label("epochs").doc("epochs of the run");
    v.field("checkpoint_every_epochs", s.checkpoint_every_epochs).range(0, 1e6)
        .label("checkpoint every").doc("epochs between checkpoints (0: only at the end)");
    v.field("keep_checkpoints", s.keep_checkpoints).range(0, 1e6).label("keep checkpoints")
        .doc("epoch checkpoints kept beside the latest as checkpoint/epoch-N.bin, the newest N, "
             "for `train --fork DIR --at N` (0: only the latest; each costs a checkpoint's size)");
    v.field("threads", s.threads).range(0, 64).live().label("threads")
        .doc("learner threads (0: automatic, the processors the run may use, at most 2; more than "
             "the cores is slower; with 2 or more, an update runs on one while that measures "
             "faster); live: from the next update, e.g. 1 when a fork or another job shares the "
             "cores");
    v.field("log_contacts", s.log_contacts).label("log contacts")
        .doc("write contacts.csv (the confusion matrix's data)");
    v.field("count_resets", s.count_resets).label("count resets")
        .doc("reset_count counts the resets that began an episode, as the authors' logs did");
  }
};

struct ExperimentConfig;
// "" when a run of `config` fits this machine's memory (replay buffer, networks with their
// optimiser states, one update's activations), else what is expected, with the estimate.
std::string memory_problem(const ExperimentConfig& config);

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

  template <class V>
  void for_each_section(V& v) {
    sections(*this, v);
  }
  template <class V>
  void for_each_section(V& v) const {
    sections(*this, v);
  }

 private:
  template <class Self, class V>
  static void sections(Self& c, V& v) {
    v.section("train", c.train);
    v.section(sim::kEnvSection, c.env);
    v.section(sim::kRewardSection, c.env.reward);
    v.section(sim::kGraspSection, c.env.grasp);
    c.agent.for_each_section(v);
    v.rule({"agent.hidden_units", "agent.hidden_layers", "agent.buffer_size", "agent.batch_size",
            "tqc.n_quantiles", "tqc.n_critics", "sac.n_critics"},
           [&c] { return memory_problem(c); });
  }
};

// A configuration and its settings view, kept together and in place.
struct BoundConfig {
  ExperimentConfig config;
  input::Settings settings;
  BoundConfig() { config.for_each_section(settings); }
  explicit BoundConfig(const ExperimentConfig& c) : config(c) { config.for_each_section(settings); }
  BoundConfig(const BoundConfig&) = delete;
  BoundConfig& operator=(const BoundConfig&) = delete;
};

// What a new run's configuration is made of, besides the defaults and the scene.
struct ConfigSources {
  std::filesystem::path config_file;    // --config; "" for none
  std::vector<input::Assignment> assignments;  // applied after the file, in order
};

// The resolved configuration of a new run: defaults < the scene's [reward] and [grasp] (the
// scene named by train.scene once every layer is in) < the config file < the assignments;
// then the variant's flags (gfwn.enabled, dl2.enabled) and every value and rule checked.
// Throws InputError (SettingError, SceneFileError) naming the origin, key and value.
ExperimentConfig resolve_config(const ConfigSources& sources);

// Finishes a configuration filled in by layers: applies the variant's flags (refusing a
// value given for one that disagrees) and checks every value and rule. Throws SettingError.
void finish_config(BoundConfig& bound);

// Checks a configuration that comes whole (a run's config.toml, a checkpoint's, a program's
// value): every value and rule, with `origin` in the message; the variant's flags must be
// what the variant implies. Throws SettingError.
void check_config(const ExperimentConfig& config, const std::string& origin);

// Reads a whole configuration from TOML text (a run's config.toml, a checkpoint's copy) and
// checks it (check_config). Throws InputError naming `origin`.
ExperimentConfig config_from_toml(std::string_view text, const std::string& origin);
std::string config_to_toml(const ExperimentConfig& config);

// Whether the run's learner has the parts that some settings apply to.
bool has_gfwn(const ExperimentConfig& config);
bool has_dl2(const ExperimentConfig& config);

// Every setting of a run of `config`, with its declaration and value (input::SettingState).
std::vector<input::SettingState> describe_settings(const ExperimentConfig& config);

// The reference of every setting, as docs/settings.md holds it (and --list-settings prints):
// key, default, range, unit, live, the variants it applies to, and its description.
std::string settings_reference();

}  // namespace fragaria::rl
