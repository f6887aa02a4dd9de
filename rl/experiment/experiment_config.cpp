#include "rl/experiment/experiment_config.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "sim/input/input_error.h"
#include "sim/input/number_text.h"
#include "sim/input/text_file.h"
#include "sim/scene_file.h"

namespace fragaria::rl {
namespace {

void apply_layers(BoundConfig& b, const ConfigSources& sources) {
  if (!sources.config_file.empty()) b.settings.load_toml_file(sources.config_file);
  for (const auto& a : sources.assignments) b.settings.assign(a.key, a.value, a.origin);
}

// The variant's flags (gfwn.enabled, dl2.enabled) follow train.algo, whatever was given. An
// unknown algo is the validator's to report (train.algo's choices), with its origin.
void apply_flags(BoundConfig& b) {
  const auto& names = agents::variant_names();
  if (std::find(names.begin(), names.end(), b.config.train.algo) == names.end()) return;
  agents::apply_variant_flags(b.config.train.algo, b.config.agent);
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

double installed_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace

int automatic_threads() {
  if (const char* given = std::getenv("FRAGARIA_THREADS_PER_RUN")) {
    const std::string text = given;
    std::size_t used = 0;
    int threads = 0;
    try {
      threads = std::stoi(text, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used != text.size() || threads < 1 || threads > 64)
      throw InputError("FRAGARIA_THREADS_PER_RUN = '" + text +
                                  "': expected a whole number from 1 to 64");
    return threads;
  }
  constexpr int kUseful = 2;
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  const int allowed = sched_getaffinity(0, sizeof(cpus), &cpus) == 0 ? CPU_COUNT(&cpus) : 1;
  return std::clamp(allowed, 1, kUseful);
}

std::string memory_problem(const ExperimentConfig& c) {
  // The picking task's sizes: 7 joint increments, 10 observations (7 joints, the target).
  constexpr double obs = 10, act = 7;
  const auto& a = c.agent.common;
  const std::string& algo = c.train.algo;
  const bool sac = algo == "sac", ddpg = algo == "ddpg", tqc = !sac && !ddpg;
  const double h = a.hidden_units, layers = a.hidden_layers, batch = a.batch_size;
  const auto mlp = [&](double in, double out) {
    return in * h + (layers - 1) * h * h + h * out + layers * h + out;
  };
  const double critics = tqc ? c.agent.tqc.n_critics : sac ? c.agent.sac.n_critics : 1;
  const double quantiles = tqc ? c.agent.tqc.n_quantiles : 1;
  const double actor = mlp(obs, ddpg ? act : 2 * act);
  const double critic = critics * mlp(obs + act, quantiles);
  // Weights, gradients and Adam's two moments; the critics have targets too.
  const double networks = 4.0 * (4 * actor + 5 * critic);
  const double buffer = 4.0 * a.buffer_size * (2 * obs + act + 2);
  // One update: every layer's activations and gradients for each network, and TQC's
  // pairwise quantile loss (batch x M x pooled quantiles).
  const double update = 4.0 * (4 * batch * h * layers * (1 + 2 * critics) +
                               2 * batch * quantiles * critics * quantiles);
  const double needed = networks + buffer + update;
  const double installed = installed_memory_bytes();
  // Three quarters: the rest is for the simulation, the system and the other programs.
  if (installed <= 0 || needed <= 0.75 * installed) return "";
  return "expected a run that fits this machine's memory: about " + gib(needed) +
         " (replay buffer " + gib(buffer) + ", networks " + gib(networks) + ", one update " +
         gib(update) + ") of " + gib(installed) + " installed";
}

ExperimentConfig resolve_config(const ConfigSources& sources) {
  // Which scene: its task sections are the layer just above the defaults.
  std::string scene_file;
  {
    BoundConfig first;
    apply_layers(first, sources);
    scene_file = first.config.train.scene;
  }
  const sim::SceneSpec scene = sim::load_scene(scene_file);
  BoundConfig b;
  const BoundConfig defaults;
  const sim::EnvParams from_file = sim::scene_env_params(scene);
  b.config.env.reward = from_file.reward;
  b.config.env.grasp = from_file.grasp;
  const std::string from_scene = "scene " + scene_file;
  for (const auto& key : b.settings.keys()) {
    const std::string& section = b.settings.info(key).section;
    if ((section == sim::kRewardSection || section == sim::kGraspSection) &&
        b.settings.get(key) != defaults.settings.get(key)) {
      b.settings.assign(key, b.settings.get(key), from_scene);
    }
  }
  apply_layers(b, sources);
  finish_config(b);
  return b.config;
}

void finish_config(BoundConfig& bound) {
  apply_flags(bound);
  bound.settings.check_rules();
}

void check_config(const ExperimentConfig& config, const std::string& origin) {
  BoundConfig b(config);
  apply_flags(b);
  const auto problems = b.settings.problems(origin);
  if (!problems.empty()) throw input::SettingError(problems.front());
}

ExperimentConfig config_from_toml(std::string_view text, const std::string& origin) {
  BoundConfig b;
  b.settings.load_toml(text, origin);
  finish_config(b);
  return b.config;
}

std::string config_to_toml(const ExperimentConfig& config) {
  const BoundConfig b(config);
  return b.settings.to_toml();
}

bool has_gfwn(const ExperimentConfig& config) {
  return agents::config_for_variant(config.train.algo).gfwn.enabled;
}

bool has_dl2(const ExperimentConfig& config) {
  return agents::config_for_variant(config.train.algo).dl2.enabled;
}

std::vector<input::SettingState> describe_settings(const ExperimentConfig& config) {
  BoundConfig b(config);
  apply_flags(b);
  auto states = b.settings.states();
  BoundConfig defaults;
  defaults.config.train.algo = config.train.algo;
  apply_flags(defaults);
  for (auto& s : states) s.default_value = defaults.settings.get(s.key);
  return states;
}

namespace {

// "all", "tqc, tqc+dl2", "tqc+gfwn, drfw-tqc", "tqc, ... when tqc.auto_target_entropy = false".
std::string applies_to(const std::string& key) {
  const auto& names = agents::variant_names();
  std::vector<std::string> variants;
  std::string condition;
  for (const auto& name : names) {
    BoundConfig b;
    b.config.train.algo = name;
    apply_flags(b);
    const input::SettingInfo& i = b.settings.info(key);
    bool applies = i.variants.empty() ||
                   std::find(i.variants.begin(), i.variants.end(), name) != i.variants.end();
    if (applies && !i.applies_if.empty()) {
      if (b.settings.info(i.applies_if).set_by_variant) {
        applies = (b.settings.get(i.applies_if) == "true") == i.applies_if_value;
      } else {
        condition = " when " + i.applies_if + " = " + (i.applies_if_value ? "true" : "false");
      }
    }
    if (applies) variants.push_back(name);
  }
  std::string s;
  if (variants.size() == names.size()) {
    s = "all";
  } else {
    for (const auto& v : variants) s += (s.empty() ? "" : ", ") + v;
  }
  return s + condition;
}

std::string cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string settings_reference() {
  std::ostringstream out;
  out << "# Settings\n\n"
         "Every setting of a training run, generated from the declarations beside the fields "
         "(`fragaria train --list-settings` prints this page, and a test checks that the two "
         "agree). A setting has one name, `section.key`, everywhere: in a `--config FILE` "
         "(TOML, `[section]` tables of `key = value`), in `--set section.key=value`, in a "
         "run's `config.toml`, in a `--schedule FILE` (lines of `STEP section.key=value`), in "
         "a scene's `[reward]` and `[grasp]` sections and in the TUI's parameter panel.\n\n"
         "## Layers\n\n"
         "A new run's configuration is built in layers, each overriding the one before:\n\n"
         "1. the defaults below (the paper's values);\n"
         "2. the scene's `[reward]` and `[grasp]` sections (docs/scene-format.md), of the "
         "scene that `train.scene` names once every layer is in;\n"
         "3. `--config FILE`;\n"
         "4. `--scene`, `--algo`, `--seed`, `--epochs`, `--threads` and every `--set`, in the "
         "order given (`--steps` last);\n"
         "5. while it trains: the `--schedule` lines and the TUI's changes, at the steps at "
         "which they apply (live settings only).\n\n"
         "The run's `config.toml` records the result (layers 1 to 4); a resumed run continues "
         "with the values its checkpoint recorded, live changes included.\n\n"
         "## Checks\n\n"
         "Every way in goes through one validator: a number is written in decimal or "
         "scientific notation (`80`, `0.08`, `1e-3`; not `0x10`, `inf` or `nan`), must lie in "
         "its range, and the rules between settings hold (below). A refused value stops the "
         "command with exit code 2 and a message naming where it came from (file and line, "
         "`--set`, the schedule's line), the key, the value and what was expected, before "
         "anything is written; a `--schedule` file is checked whole, line by line in step "
         "order, before the run starts. A live change that the trainer refuses is logged as "
         "an `error` event and changes nothing.\n\n"
         "A `--config` file, a scene and a `--schedule` file are read only when each is a "
         "regular file of at most "
      << (input::kMaxInputFileBytes >> 20)
      << " MiB: a folder, or a device such as `/dev/zero`, is refused at once (exit code 2, "
         "naming the file). In TOML text, a character outside ASCII is allowed only inside "
         "a string or a comment (and not right after a backslash), since toml++ 3.3.0 reaches "
         "undefined behaviour on some of them elsewhere; the refusal names the file, line and "
         "column.\n\n"
         "Rules between settings:\n\n"
         "- GFWN's K (`gfwn.groups`) divides `agent.hidden_units`, and `gfwn.norm_groups` "
         "(0: K) divides `agent.hidden_units` / K (with 256 units and norm_groups = 0, K is "
         "1, 2, 4, 8 or 16). The values a run may take live are exactly those it may start "
         "with; a live change of K or norm_groups re-initialises the GFWN layer (its weights "
         "and optimiser state), and its event says so.\n"
         "- `tqc.drop_per_critic` is below `tqc.n_quantiles`.\n"
         "- `reward.collision_per_kind` and `reward.collision_sum_over_objects` are not both true "
         "(one collision rule at a time).\n"
         "- The run fits this machine's memory (replay buffer, networks with their optimiser "
         "states, one update's activations; at most three quarters of the memory "
         "installed).\n\n"
         "`gfwn.enabled` and `dl2.enabled` are set by `train.algo` (a value given for them is "
         "replaced). \"Applies to\" lists the variants that use a setting; a live change of a "
         "setting that does not apply to the run is refused.\n";
  const BoundConfig defaults;
  std::string section;
  for (const auto& key : defaults.settings.keys()) {
    const input::SettingInfo& i = defaults.settings.info(key);
    if (i.section != section) {
      section = i.section;
      out << "\n## [" << section << "]\n\n"
          << "| key | default | range | unit | live | applies to | description |\n"
          << "|---|---|---|---|---|---|---|\n";
    }
    std::string range;
    if (i.type == input::ValueType::Text) {
      for (const auto& c : i.choices) range += (range.empty() ? "" : ", ") + c;
      range = range.empty() ? "text" : "one of " + range;
    } else if (i.type == input::ValueType::Boolean) {
      range = "true or false";
    } else {
      input::SettingInfo no_unit = i;
      no_unit.unit.clear();
      range = input::range_text(no_unit);
      if (!i.max_reason.empty()) range += " (" + i.max_reason + ")";
    }
    std::string doc = i.doc;
    if (i.set_by_variant) doc += "; set by train.algo";
    out << "| `" << key << "` | `" << cell(defaults.settings.get_toml(key)) << "` | "
        << cell(range) << " | " << cell(i.unit) << " | " << (i.live ? "yes" : "no") << " | "
        << cell(applies_to(key)) << " | " << cell(doc) << " |\n";
  }
  return out.str();
}

}  // namespace fragaria::rl
