// The training loop in stable-baselines3's order: act (uniform random before
// learning_starts), step the env, store the transition (truncation is not
// terminal), reset at episode end, then gradient steps once past
// learning_starts. Epoch ends write epochs.csv and checkpoint.
#include "rl/experiment/trainer.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/input/number_text.h"
#include "rl/agents/agent.h"
#include "rl/agents/replay_buffer.h"
#include "rl/experiment/binary_io.h"
#include "rl/experiment/checkpoints.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/run_files.h"
#include "rl/rundir/events.h"
#include "rl/experiment/replay.h"
#include "rl/experiment/run_records.h"
#include "rl/experiment/trainer_state.h"
#include "rl/rundir/contacts.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/layout.h"
#include "rl/rundir/run_lock.h"
#include "sim/picking_env.h"
#include "sim/scene_file.h"
#include "sim/input/input_error.h"
#include "sim/input/text_file.h"

namespace fragaria::rl {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


namespace {

fs::path resolve_scene(const std::string& scene, const fs::path& base) {
  fs::path p(scene);
  if (p.is_relative() && !fs::exists(p) && !base.empty() && fs::exists(base / p)) p = base / p;
  return p;
}

// Replay-buffer and checkpoint size estimate for the disk-space check.
std::uint64_t estimated_run_bytes(const ExperimentConfig& c, int obs_dim, int act_dim) {
  const std::uint64_t transitions = std::min<std::uint64_t>(
      static_cast<std::uint64_t>(c.train.total_steps()),
      static_cast<std::uint64_t>(c.agent.common.buffer_size));
  const std::uint64_t per = sizeof(float) * (2ull * obs_dim + act_dim + 2);
  // The checkpoint and its temporary copy, plus logs and networks.
  return 2 * transitions * per + (64ull << 20);
}

// Where a checkpoint stands: the first fields of its trainer state.
CheckpointPoint checkpoint_point(const BlobFile& file, const fs::path& what) {
  try {
    return decode_checkpoint_point(file.at("state", what));
  } catch (const std::invalid_argument& e) {
    throw InputError(what.string() + ": " + e.what());
  }
}

// The checkpoint of `parent` that a fork at `at_epoch` starts from (the latest without one).
fs::path fork_checkpoint(const fs::path& parent, std::optional<int> at_epoch) {
  const fs::path latest = latest_checkpoint(parent);
  std::error_code ec;
  if (!at_epoch) {
    if (!fs::exists(latest, ec))
      throw InputError(parent.string() + ": has no checkpoint yet (" +
                       (fs::path(kCheckpointDir) / kCheckpointFile).string() + "): nothing to fork");
    return latest;
  }
  const auto kept = kept_checkpoints(parent);
  if (const auto it = kept.find(*at_epoch); it != kept.end()) return it->second;
  std::string there;
  if (fs::exists(latest, ec)) {
    const BlobFile file = BlobFile::load(latest);
    const CheckpointPoint p = checkpoint_point(file, latest);
    const ExperimentConfig c = config_from_toml(file.at("config", latest), latest.string());
    if (p.epochs == *at_epoch && p.step == static_cast<std::int64_t>(p.epochs) * c.train.steps_per_epoch)
      return latest;
    there = "the latest, at step " + std::to_string(p.step) + " (" + std::to_string(p.epochs) +
            " epochs done)";
  }
  for (const auto& [e, path] : kept) {
    there += (there.empty() ? "" : ", ") + std::string("epoch ") + std::to_string(e);
  }
  throw InputError(parent.string() + ": --at " + std::to_string(*at_epoch) +
                   ": no checkpoint of epoch " + std::to_string(*at_epoch) + " (it has " +
                   (there.empty() ? std::string("none") : there) +
                   "; train.keep_checkpoints = N keeps the newest N epochs' checkpoints)");
}

}  // namespace

std::unique_ptr<agents::Agent> make_run_agent(const ExperimentConfig& config, int obs_dim,
                                              int act_dim, std::uint64_t seed) {
  const Eigen::VectorXf high =
      Eigen::VectorXf::Constant(act_dim, static_cast<float>(config.env.action_limit_rad));
  return agents::make_agent(config.train.algo, obs_dim, act_dim, -high, high, config.agent, seed);
}

struct Trainer::Impl {
  BoundConfig bound;
  ExperimentConfig& cfg = bound.config;
  fs::path dir;
  RunLock lock;            // held while this trainer may write `dir`
  std::string run_config;  // config.toml as the run began (every checkpoint keeps a copy)
  bool nothing_to_do = false;  // resumed when finished: the run is left as it is
  sim::SceneSpec scene;
  std::unique_ptr<sim::PickingEnv> env;
  std::unique_ptr<agents::Agent> agent;
  std::unique_ptr<agents::ReplayBuffer> buffer;

  RunLogs logs;        // epochs.csv, episodes.csv, contacts.csv, events.jsonl
  RunRecords records;  // actions.bin, episode_terms.csv, learner.csv
  // Counters, the episode in progress, the seeds of the resets, the schedule's position:
  // what a checkpoint keeps of the trainer (rl/experiment/trainer_state.h).
  TrainerState st;
  RunState state = RunState::Running;
  std::string failure;
  // The settings of the episode in progress's reset that differ from config.toml's.
  std::vector<std::pair<std::string, std::string>> episode_start_settings;
  std::vector<float> action;
  std::vector<std::pair<int, int>> touching_now;  // (fruit, kind) pairs of this step

  ParamQueue queue;
  std::vector<ParamChange> schedule;

  // Rates
  Clock::time_point epoch_clock = Clock::now();
  std::int64_t epoch_clock_step = 0, epoch_clock_updates = 0;
  double steps_per_s = 0, updates_per_s = 0;
  agents::UpdateStats last_stats;

  mutable std::mutex snapshot_mutex;
  TrainerSnapshot snap;
  ExperimentConfig published_config;  // cfg as of the last change, for check_change

  // `config` is checked (check_config); the scene it names is loaded and the agent built.
  void build(const ExperimentConfig& config) {
    cfg = config;
    agents::apply_variant_flags(cfg.train.algo, cfg.agent);
    const fs::path scene_path = resolve_scene(cfg.train.scene, fs::current_path());
    scene = sim::load_scene(scene_path);
    env = std::make_unique<sim::PickingEnv>(scene, cfg.env,
                                            static_cast<std::uint64_t>(cfg.train.seed));
    st.metrics = EpochMetrics(cfg.train.count_resets);
    const int obs_dim = env->observation_size();
    const int act_dim = env->action_size();
    agents::set_num_threads(learner_threads());
    const auto seed = static_cast<std::uint64_t>(cfg.train.seed);
    agent = make_run_agent(cfg, obs_dim, act_dim, seed);
    buffer = std::make_unique<agents::ReplayBuffer>(
        static_cast<std::size_t>(cfg.agent.common.buffer_size), obs_dim, act_dim,
        seed ^ 0x9e3779b97f4a7c15ull);
    st.episode_seeds.seed(seed * 0x2545f4914f6cdd1dull + 1);
    st.now.obs.assign(static_cast<std::size_t>(obs_dim), 0.f);
    action.assign(static_cast<std::size_t>(act_dim), 0.f);
    snap.algo = cfg.train.algo;
    snap.scene = cfg.train.scene;
    snap.seed = cfg.train.seed;
    snap.run_dir = dir.string();
    snap.has_gfwn = has_gfwn(cfg);
    snap.has_dl2 = has_dl2(cfg);
    publish_settings();
  }

  // The settings as they are now, for the panel and for checking changes typed there.
  void publish_settings() {
    auto states = describe_settings(cfg);
    std::lock_guard lock(snapshot_mutex);
    published_config = cfg;
    snap.settings = std::move(states);
  }

  // After a resume: the finished epochs, the steps of live changes and the latest events
  // from the logs (already cut back to the checkpoint), so that a dashboard shows the whole
  // run and not only what follows the resume.
  void restore_dashboard() {
    std::lock_guard lock(snapshot_mutex);
    // The log was cut back to the checkpoint at a row's end: every row in it is whole.
    snap.epochs = read_epochs(dir / kEpochsFile, EpochsReading::kFinished).rows;
    snap.learner = read_learner(dir / kLearnerFile);
    snap.recent_episodes = read_recent_episodes(dir, kRecentEpisodes).episodes;
    for (const Event& e : read_events(dir)) {
      if (e.type == "param") snap.change_steps.push_back(e.step);
      snap.recent_events.push_back(e.line);
      while (snap.recent_events.size() > 50) snap.recent_events.pop_front();
    }
  }

  void event(const JsonLine& line) { event_line(line.str()); }
  void event_line(const std::string& line) {
    logs.events.write_line(line);
    std::lock_guard lock(snapshot_mutex);
    snap.recent_events.push_back(line);
    while (snap.recent_events.size() > 50) snap.recent_events.pop_front();
  }

  void begin_episode() {
    const std::uint64_t seed = st.episode_seeds();
    std::string config = bound.settings.to_toml();
    episode_start_settings = records.changed_settings(bound.settings);
    st.now.begin(seed, st.step, std::move(config), env->reset(seed));
  }

  // The learner threads train.threads asks for (0: automatic).
  int learner_threads() const {
    return cfg.train.threads > 0 ? cfg.train.threads : automatic_threads();
  }

  // Applies one live change; returns false (with an event) when it is refused.
  bool apply_change(const ParamChange& change, const char* source, bool log) {
    const std::string& key = change.key;
    const std::string origin = (change.origin.empty() ? std::string(source) : change.origin) +
                               " at step " + std::to_string(st.step);
    try {
      const std::string previous_json = bound.settings.get_toml(key);
      bound.settings.set_live(key, change.value, origin);
      const std::string& section = bound.settings.info(key).section;
      std::string effect;
      if (section == sim::kRewardSection) {
        env->set_reward_params(cfg.env.reward);
      } else if (section == sim::kGraspSection) {
        env->set_grasp_params(cfg.env.grasp);
      } else if (key == "train.threads") {
        agent->set_threads(learner_threads());
        effect = "learner threads: " + std::to_string(learner_threads());
      } else {
        effect = apply_agent_live();
      }
      st.now.changes.push_back({static_cast<int>(st.step - st.now.start_step), key, change.value});
      if (log) {
        JsonLine line(st.step, "param");
        line.add("key", key).add_raw("value", bound.settings.get_toml(key))
            .add_raw("previous", previous_json).add("source", source);
        if (!effect.empty()) line.add("note", effect);
        event(line);
        std::lock_guard lock(snapshot_mutex);
        snap.change_steps.push_back(st.step);
      }
      publish_settings();
      return true;
    } catch (const input::SettingError& e) {
      if (log) {
        event(JsonLine(st.step, "error").add("key", key).add("value", change.value)
                  .add("message", e.what()));
      }
      return false;
    }
  }

  // The agent's share of a live change (the values are valid: the settings checked them):
  // what it did beyond taking the values ("" when nothing else), e.g. that a new K
  // re-initialised the GFWN layer.
  std::string apply_agent_live() { return agent->apply_live(cfg.agent).note; }

  void apply_due_changes() {
    while (st.schedule_next < schedule.size() && schedule[st.schedule_next].at_step <= st.step) {
      const auto& c = schedule[st.schedule_next++];
      apply_change(c, "schedule", true);
    }
    for (const auto& c : queue.drain()) apply_change(c, "tui", true);
  }

  void log_contacts(const sim::StepResult& r) {
    touching_now.clear();
    for (const auto& c : r.contacts) {
      const bool fruit = c.kind == sim::ContactKind::TargetFruit ||
                         c.kind == sim::ContactKind::OtherRipeFruit ||
                         c.kind == sim::ContactKind::UnripeFruit;
      if (!fruit) continue;
      const std::pair<int, int> key{c.object_index, static_cast<int>(c.kind)};
      bool seen = false;
      for (const auto& t : touching_now) seen = seen || t == key;
      if (seen) continue;
      touching_now.push_back(key);
      bool before = false;
      for (const auto& t : st.now.touching) before = before || t == key;
      if (before || !cfg.train.log_contacts) continue;
      const bool target = c.kind == sim::ContactKind::TargetFruit;
      logs.contacts.write_line(format_contact_row(
          {st.step, st.episode, c.object_index, target, false, r.angle_error_rad, c.arm_link}));
    }
    std::swap(st.now.touching, touching_now);
    if (!cfg.train.log_contacts) return;
    for (std::size_t i = 0; i < r.picked_fruits.size(); ++i) {
      const double err =
          i < r.pick_angle_errors_rad.size() ? r.pick_angle_errors_rad[i] : r.angle_error_rad;
      // A grasp's pick is of the target it was judged on; any other pick in the step
      // was a touch pick of another ripe fruit (the authors' option).
      const bool target = r.grasp_attempted && i == 0;
      logs.contacts.write_line(
          format_contact_row({st.step, st.episode, r.picked_fruits[i], target, true, err, -1}));
    }
  }

  // The episode so far as actions.bin records it.
  EpisodeActions episode_record() const {
    EpisodeActions a;
    a.episode = st.episode;
    a.seed = st.now.seed;
    a.start_step = st.now.start_step;
    a.action_size = static_cast<int>(action.size());
    a.start_settings = episode_start_settings;
    for (const auto& c : st.now.changes) a.changes.push_back({c.episode_step, c.key, c.value});
    a.actions = st.now.actions;
    return a;
  }

  void end_episode(const sim::StepResult& r) {
    EpisodeRecord& e = st.now.sums;
    e.episode = st.episode;
    e.seed = st.now.seed;
    e.start_step = st.now.start_step;
    e.steps = static_cast<int>(st.step - st.now.start_step);
    record_ending(e, r, env->target_count());
    e.mean_angle_error = st.now.picks > 0 ? st.now.angle_sum / st.now.picks : std::nan("");
    logs.episodes.write_line(format_episode_row(e));
    records.end_episode(e, episode_record());
    st.metrics.on_episode_end(r.success, r.truncated, st.step);
    agent->on_episode_end();
    {
      std::lock_guard lock(snapshot_mutex);
      snap.recent_episodes.push_back(e);
      while (snap.recent_episodes.size() > kRecentEpisodes) snap.recent_episodes.pop_front();
    }
    ++st.episode;
    begin_episode();
  }

  // What a failed run leaves to resume from.
  std::string kept_checkpoint() const {
    const fs::path ckpt = dir / kCheckpointDir / kCheckpointFile;
    if (!fs::exists(ckpt)) return "and no checkpoint had been written yet (nothing to resume)";
    return "the last good checkpoint (" + ckpt.string() + ") is kept";
  }

  void fail(const std::string& message) {
    failure = message;
    state = RunState::Failed;
    event(JsonLine(st.step, "error").add("message", message));
    lock = RunLock{};  // it writes no more: the run may be resumed while this one is shown
    std::lock_guard lock(snapshot_mutex);
    snap.state = state;
    snap.message = message;
  }

  bool check_stats(const agents::UpdateStats& s) {
    const std::pair<const char*, double> values[] = {
        {"critic loss", s.critic_loss}, {"actor loss", s.actor_loss}, {"alpha", s.alpha},
        {"alpha loss", s.alpha_loss}, {"dl2 term", s.dl2_term}};
    for (const auto& [name, v] : values) {
      if (!std::isfinite(v)) {
        fail("step " + std::to_string(st.step) + ": the " + name + " is " + input::format_real(v) +
             "; training stopped, " + kept_checkpoint());
        return false;
      }
    }
    if (!s.finite) {
      fail("step " + std::to_string(st.step) +
           ": a network weight became NaN or infinite; training stopped, " + kept_checkpoint());
      return false;
    }
    return true;
  }

  bool step_once() {
    if (state == RunState::Failed || state == RunState::Finished) return false;
    apply_due_changes();
    if (st.step < cfg.agent.common.learning_starts) {
      agent->random_action(action);
    } else {
      agent->act(st.now.obs, action, false);
    }
    const sim::StepResult& r = env->step(action);
    buffer->add(st.now.obs, action, static_cast<float>(r.reward), r.observation, r.terminated);
    ++st.step;
    st.metrics.on_step(r.reward, r.collision_count, r.pick_angle_errors_rad);
    st.now.add_step(action, r);
    log_contacts(r);
    if (r.terminated || r.truncated) {
      end_episode(r);
    } else {
      st.now.obs.assign(r.observation.begin(), r.observation.end());
    }
    const auto& common = cfg.agent.common;
    if (st.step > common.learning_starts && st.step % common.train_freq == 0) {
      for (int g = 0; g < common.gradient_steps; ++g) {
        last_stats = agent->update(*buffer, st.step);
        if (!check_stats(last_stats)) return false;
        records.on_update(last_stats.critic_loss, last_stats.actor_loss, last_stats.alpha_loss,
                          last_stats.entropy, last_stats.dl2_term, last_stats.lambda);
      }
    }
    if (st.step % cfg.train.steps_per_epoch == 0) end_epoch();
    return state != RunState::Failed && state != RunState::Finished;
  }

  void end_epoch() {
    const EpochRow row = st.metrics.close_epoch(st.step);
    logs.epochs.write_line(format_epoch_row(row));
    ++st.epochs_done;
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - epoch_clock).count();
    if (dt > 0) {
      steps_per_s = static_cast<double>(st.step - epoch_clock_step) / dt;
      updates_per_s = static_cast<double>(agent->update_count() - epoch_clock_updates) / dt;
    }
    epoch_clock = now;
    epoch_clock_step = st.step;
    epoch_clock_updates = agent->update_count();
    const LearnerRow learner = records.end_epoch(st.step, agent->update_count(), agent->alpha(),
                                                 steps_per_s, updates_per_s);
    if (!agent->parameters_finite()) {
      fail("step " + std::to_string(st.step) +
           ": a network weight became NaN or infinite; training stopped, " + kept_checkpoint());
      return;
    }
    {
      std::lock_guard lock(snapshot_mutex);
      snap.epochs.push_back(row);
      snap.learner.push_back(learner);
    }
    const bool last = st.epochs_done >= cfg.train.epochs;
    const int every = cfg.train.checkpoint_every_epochs;
    if ((last || (every > 0 && st.epochs_done % every == 0))) {
      if (!write_checkpoint()) return;
      try {
        keep_epoch_checkpoint(dir, st.epochs_done, cfg.train.keep_checkpoints);
      } catch (const std::exception& e) {
        fail("step " + std::to_string(st.step) + ": " + e.what() + "; training stopped, " +
             kept_checkpoint());
        return;
      }
    }
    if (last) {
      state = RunState::Finished;
      event(JsonLine(st.step, "finish").add("epochs", st.epochs_done));
      lock = RunLock{};  // it writes no more
    }
  }

  ProgressState progress() const {
    ProgressState p;
    p.step = st.step;
    p.total_steps = cfg.train.total_steps();
    p.epoch = st.epochs_done;
    p.epochs = cfg.train.epochs;
    p.steps_per_s = steps_per_s;
    p.updates_per_s = updates_per_s;
    std::lock_guard lock(snapshot_mutex);
    if (!snap.epochs.empty()) {
      p.last_success_rate = snap.epochs.back().success_rate;
      p.last_reward = snap.epochs.back().reward;
    }
    return p;
  }

  // ---- checkpoints -----------------------------------------------------------
  // The checkpoint's file first, then its event, so that an event names a checkpoint in
  // place. The checkpoint records the events log's length before its event and the event
  // itself, which a resume writes again there: a crash between the two loses nothing, and a
  // resumed run's log reads as the uninterrupted run's. A file that cannot be written fails
  // the run with an error event (the last good checkpoint stays): false then.
  bool write_checkpoint() {
    if (nothing_to_do) return true;
    const std::string line = JsonLine(st.step, "checkpoint").add("epoch", st.epochs_done).str();
    BlobFile file;
    file.blobs["config"] = bound.settings.to_toml();
    file.blobs["run_config"] = run_config;
    file.blobs["event"] = line;
    st.logs = logs.lengths();
    file.blobs["state"] = encode_trainer_state(st);
    std::ostringstream a, b;
    agent->save(a);
    buffer->save(b);
    file.blobs["agent"] = std::move(a).str();
    file.blobs["buffer"] = std::move(b).str();
    file.blobs["records"] = records.checkpoint_blob();
    try {
      logs.sync();
      records.sync();
      fs::create_directories(dir / kCheckpointDir);
      file.save_atomic(dir / kCheckpointDir / kCheckpointFile);
    } catch (const std::exception& e) {
      fail("step " + std::to_string(st.step) + ": cannot write the checkpoint (" + e.what() +
           "); training stopped, " + kept_checkpoint());
      return false;
    }
    event_line(line);
    return true;
  }

  // Takes the checkpoint's state: the logs cut back to its lengths, the agent and buffer
  // loaded, and the episode in progress replayed from its seed to the same world.
  void restore(const BlobFile& file, const fs::path& what) {
    try {
      TrainerState saved = decode_trainer_state(file.at("state", what), cfg.train.count_resets);
      st.step = saved.step;
      st.epochs_done = saved.epochs_done;
      st.episode = saved.episode;
      st.schedule_next = saved.schedule_next;
      st.metrics = saved.metrics;
      // A finished run is left as it is: its logs end with its finish.
      if (st.epochs_done >= cfg.train.epochs) {
        state = RunState::Finished;
        nothing_to_do = true;
        return;
      }
      {
        BoundConfig base;
        base.settings.load_toml_file(dir / kConfigFile);
        records.set_base(base.settings);
      }

      std::istringstream a(file.at("agent", what)), b(file.at("buffer", what));
      agent->load(a);
      buffer->load(b);

      // Replay the episode in progress from its seed, with the settings it began
      // with and the changes it saw, to reach the same simulator state.
      const std::string final_config = bound.settings.to_toml();
      EpisodeInProgress& now = saved.now;
      bound.settings.load_toml(now.start_config, what.string() + " (episode start)");
      episode_start_settings = records.changed_settings(bound.settings);
      env->set_reward_params(cfg.env.reward);
      env->set_grasp_params(cfg.env.grasp);
      const std::vector<float>& o = env->reset(now.seed);
      std::vector<float> replay_obs(o.begin(), o.end());
      const std::size_t act_dim = action.size();
      const std::size_t n = now.actions.size() / act_dim;
      std::size_t next_change = 0;
      for (std::size_t i = 0; i < n; ++i) {
        while (next_change < now.changes.size() &&
               now.changes[next_change].episode_step <= static_cast<int>(i)) {
          const EpisodeChange& c = now.changes[next_change];
          bound.settings.assign(c.key, c.value, "replay");
          env->set_reward_params(cfg.env.reward);
          env->set_grasp_params(cfg.env.grasp);
          ++next_change;
        }
        const auto& r =
            env->step(std::span<const float>(now.actions.data() + i * act_dim, act_dim));
        replay_obs.assign(r.observation.begin(), r.observation.end());
        now.sums.factors += r.factors;  // not in the state: the replay gives them again
        add_touch_steps(r.contacts, now.sums.touch_steps);
      }
      bound.settings.load_toml(final_config, what.string());
      env->set_reward_params(cfg.env.reward);
      env->set_grasp_params(cfg.env.grasp);
      if (replay_obs != now.obs) {
        throw std::runtime_error(
            "replaying the episode in progress did not reach the checkpointed state (the "
            "scene file or the build changed since the checkpoint)");
      }
      st = std::move(saved);

      logs = RunLogs::open_at(dir, st.logs);
      // Its own event, written after the file (older checkpoints: within events_bytes).
      if (const auto e = file.blobs.find("event"); e != file.blobs.end()) event_line(e->second);
      const auto blob = file.blobs.find("records");
      records.resume(dir, blob == file.blobs.end() ? std::string() : blob->second);
    } catch (const std::invalid_argument& e) {
      throw InputError(what.string() + ": " + e.what());
    }
  }
};

namespace {

// A run's config.toml is what it began with; a resumed run goes on with its checkpoint's
// values, so an edit would be ignored: it is refused, naming the first changed setting
// (comments and layout may change: the values are compared). Returns the text the run began
// with (a checkpoint from before it kept one: config.toml as it is).
std::string check_run_config_unedited(const fs::path& file, const BlobFile& checkpoint) {
  const std::string now = input::read_input_file(file, "run configuration");
  const auto kept = checkpoint.blobs.find("run_config");
  if (kept == checkpoint.blobs.end() || kept->second == now) return now;
  const std::string& began = kept->second;
  const std::string advice =
      ": a run's configuration cannot be changed on resume (put it back; to change a live "
      "setting give --schedule, for anything else start a new run)";
  BoundConfig before, after;
  before.settings.load_toml(began, file.string() + " (as the run began)");
  try {
    after.settings.load_toml(now, file.string());
  } catch (const std::exception& e) {
    throw InputError(e.what() + advice);
  }
  for (const auto& key : before.settings.keys()) {
    if (before.settings.get(key) != after.settings.get(key)) {
      throw InputError(file.string() + ": " + key + " = " + after.settings.get_toml(key) +
                       ", but the run began with " + before.settings.get_toml(key) + advice);
    }
  }
  return began;
}

}  // namespace

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Trainer::~Trainer() = default;

std::unique_ptr<Trainer> Trainer::create(const ExperimentConfig& config, const fs::path& out_dir,
                                         const TransferOptions& transfer,
                                         std::vector<ParamChange> schedule) {
  check_config(config, "the configuration");
  check_schedule(config, schedule);
  auto impl = std::make_unique<Impl>();
  impl->dir = out_dir;
  impl->build(config);
  impl->schedule = std::move(schedule);

  // Transfer sources are read before anything is written.
  std::unique_ptr<agents::Agent> source_agent;
  std::unique_ptr<agents::ReplayBuffer> source_buffer;
  if (!transfer.from.empty()) {
    const fs::path ckpt = transfer.from / kCheckpointDir / kCheckpointFile;
    const BlobFile file = BlobFile::load(ckpt);
    BoundConfig source(config_from_toml(file.at("config", ckpt), ckpt.string()));
    const int obs_dim = impl->env->observation_size();
    const int act_dim = impl->env->action_size();
    {
      std::istringstream peek(file.at("buffer", ckpt));
      // A buffer of other dimensions refuses to load: the sizes differ.
      source_buffer = std::make_unique<agents::ReplayBuffer>(
          static_cast<std::size_t>(impl->cfg.agent.common.buffer_size), obs_dim, act_dim);
      try {
        source_buffer->load(peek);
      } catch (const std::invalid_argument& e) {
        throw InputError(transfer.from.string() +
                                    ": its observation or action size differs from this "
                                    "scene's (" + std::to_string(obs_dim) + ", " +
                                    std::to_string(act_dim) + "): " + e.what());
      }
    }
    if (transfer.networks) {
      source_agent = make_run_agent(source.config, obs_dim, act_dim, 0);
      std::istringstream a(file.at("agent", ckpt));
      source_agent->load(a);
      if (source_agent->obs_dim() != obs_dim || source_agent->act_dim() != act_dim) {
        throw InputError(transfer.from.string() +
                                    ": observation or action size differs");
      }
      impl->agent->load_networks_from(*source_agent);
    }
    if (!transfer.buffer) source_buffer.reset();
  }

  check_output_directory(out_dir, false,
                         estimated_run_bytes(impl->cfg, impl->env->observation_size(),
                                             impl->env->action_size()));
  impl->lock = RunLock::acquire(out_dir);
  impl->run_config = impl->bound.settings.to_toml();
  write_file_atomic(out_dir / kConfigFile, impl->run_config);
  impl->logs = RunLogs::create(out_dir);
  impl->records.create(out_dir, impl->bound.settings);
  impl->event(JsonLine(0, "start").add("algo", impl->cfg.train.algo)
                  .add("scene", impl->cfg.train.scene).add("seed", impl->cfg.train.seed));
  if (!transfer.from.empty()) {
    if (source_buffer) {
      std::ostringstream tmp;
      source_buffer->save(tmp);
      std::istringstream in(std::move(tmp).str());
      impl->buffer->load(in);
      impl->buffer->reseed(static_cast<std::uint64_t>(impl->cfg.train.seed) ^ 0x9e3779b97f4a7c15ull);
    }
    impl->event(JsonLine(0, "transfer").add("from", transfer.from.string())
                    .add("networks", transfer.networks).add("buffer", transfer.buffer)
                    .add("transitions", static_cast<std::int64_t>(impl->buffer->size())));
  }
  impl->begin_episode();
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::unique_ptr<Trainer> Trainer::resume(const fs::path& run_dir, std::vector<ParamChange> schedule) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) {
    throw InputError(run_dir.string() + ": no such run directory");
  }
  const fs::path ckpt = run_dir / kCheckpointDir / kCheckpointFile;
  if (!fs::exists(ckpt, ec)) {
    throw InputError(run_dir.string() +
                                ": has no checkpoint yet (checkpoint/checkpoint.bin); start "
                                "it again instead");
  }
  // Before the run is read: a run another process trains is refused whole.
  RunLock lock = RunLock::acquire(run_dir);
  const BlobFile file = BlobFile::load(ckpt);
  auto impl = std::make_unique<Impl>();
  impl->dir = run_dir;
  impl->lock = std::move(lock);
  impl->build(config_from_toml(file.at("config", ckpt), ckpt.string()));
  impl->run_config = check_run_config_unedited(run_dir / kConfigFile, file);
  impl->schedule = std::move(schedule);
  impl->restore(file, ckpt);
  impl->restore_dashboard();
  if (impl->nothing_to_do) {
    impl->lock = RunLock{};  // it writes nothing
    return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
  }
  check_schedule(impl->cfg, impl->schedule, impl->st.schedule_next);
  impl->event(JsonLine(impl->st.step, "resume").add("epoch", impl->st.epochs_done));
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

std::unique_ptr<Trainer> Trainer::fork(const ForkOptions& fork, const fs::path& out_dir,
                                       std::vector<ParamChange> schedule) {
  std::error_code ec;
  if (!fs::is_directory(fork.parent, ec))
    throw InputError(fork.parent.string() + ": no such run directory");
  if (fork.threads < 0 || fork.threads > 64)
    throw InputError("--threads " + std::to_string(fork.threads) + ": expected 1 to 64");
  const fs::path ckpt = fork_checkpoint(fork.parent, fork.at_epoch);
  const BlobFile file = BlobFile::load(ckpt);
  const CheckpointPoint point = checkpoint_point(file, ckpt);
  ExperimentConfig config = config_from_toml(file.at("config", ckpt), ckpt.string());
  if (fork.threads > 0) config.train.threads = fork.threads;

  // Everything is checked before anything is written: the fork's settings as live changes
  // at the fork step, then the schedule's changes from there on, from what they leave.
  std::vector<ParamChange> changes;
  for (const auto& [key, value] : fork.settings)
    changes.push_back({key, value, point.step, "--set " + key + "=" + value});
  check_schedule(config, changes);
  std::size_t first = 0;
  while (first < schedule.size() && schedule[first].at_step < point.step) ++first;
  {
    BoundConfig after(config);
    for (const auto& c : changes) after.settings.set_live(c.key, c.value, c.origin);
    check_schedule(after.config, schedule, first);
  }
  if (point.epochs >= config.train.epochs)
    throw InputError(ckpt.string() + ": the checkpoint of the run's last epoch (" +
                     std::to_string(point.epochs) + " of train.epochs = " +
                     std::to_string(config.train.epochs) +
                     "): a fork of it would have nothing to train; fork an earlier epoch "
                     "(train.keep_checkpoints keeps them)");

  auto impl = std::make_unique<Impl>();
  impl->dir = out_dir;
  impl->build(config);
  check_output_directory(out_dir, false,
                         estimated_run_bytes(impl->cfg, impl->env->observation_size(),
                                             impl->env->action_size()));
  try {
    impl->lock = RunLock::acquire(out_dir);
    copy_run_files(fork.parent, out_dir);
    // config.toml is what the parent began with (its checkpoint keeps a copy).
    if (const auto began = file.blobs.find("run_config"); began != file.blobs.end())
      write_file_atomic(out_dir / kConfigFile, began->second);
    impl->run_config = input::read_input_file(out_dir / kConfigFile, "run configuration");
    impl->schedule = std::move(schedule);
    impl->restore(file, ckpt);
    impl->st.schedule_next = first;
    impl->restore_dashboard();
    impl->event(JsonLine(impl->st.step, "fork")
                    .add("parent", fs::absolute(fork.parent).lexically_normal().string())
                    .add("epoch", impl->st.epochs_done)
                    .add("checkpoint", fs::absolute(ckpt).lexically_normal().string()));
    for (const auto& c : changes) impl->apply_change(c, "fork", true);
    if (!impl->write_checkpoint()) throw std::runtime_error(impl->failure);
  } catch (...) {
    impl.reset();
    fs::remove_all(out_dir, ec);
    throw;
  }
  return std::unique_ptr<Trainer>(new Trainer(std::move(impl)));
}

RunState Trainer::run(RunControl& control, const ProgressFn& on_progress) {
  Impl& m = *impl_;
  auto last_report = Clock::now();
  m.epoch_clock = Clock::now();
  m.epoch_clock_step = m.st.step;
  m.epoch_clock_updates = m.agent->update_count();
  while (m.state != RunState::Finished && m.state != RunState::Failed) {
    if (control.stop.load()) {
      const bool keep = control.checkpoint_on_stop.load();
      if (keep && !m.write_checkpoint()) break;
      m.event(JsonLine(m.st.step, "stop")
                  .add("message", keep ? "stopped on request, checkpointed"
                                       : "stopped on request without a checkpoint"));
      m.state = RunState::Stopped;
      m.lock = RunLock{};  // it writes no more
      break;
    }
    if (control.checkpoint_now.exchange(false)) m.write_checkpoint();
    if (control.paused.load()) {
      if (control.single_steps.load() <= 0) {
        {
          std::lock_guard lock(m.snapshot_mutex);
          m.snap.state = RunState::Paused;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      control.single_steps.fetch_sub(1);
    }
    const int epochs_before = m.st.epochs_done;
    m.step_once();
    const auto now = Clock::now();
    const bool epoch_end = m.st.epochs_done != epochs_before;
    if (epoch_end || now - last_report > std::chrono::milliseconds(100)) {
      last_report = now;
      if (!epoch_end) {
        // Rates within the epoch so far.
        const double dt = std::chrono::duration<double>(now - m.epoch_clock).count();
        if (dt > 0.5) {
          m.steps_per_s = static_cast<double>(m.st.step - m.epoch_clock_step) / dt;
          m.updates_per_s =
              static_cast<double>(m.agent->update_count() - m.epoch_clock_updates) / dt;
        }
      }
      const ProgressState p = m.progress();
      {
        std::lock_guard lock(m.snapshot_mutex);
        m.snap.progress = p;
        m.snap.current = m.st.metrics.peek(m.st.step);
        m.snap.state = control.paused.load() ? RunState::Paused : m.state;
        m.snap.critic_loss = m.last_stats.critic_loss;
        m.snap.actor_loss = m.last_stats.actor_loss;
        m.snap.alpha = m.agent->alpha();
        m.snap.lambda = m.last_stats.lambda;
        m.snap.dl2_term = m.last_stats.dl2_term;
        m.snap.updates = m.agent->update_count();
        m.snap.episode_now = m.episode_record();
      }
      if (on_progress) on_progress(p, epoch_end);
    }
  }
  std::lock_guard lock(m.snapshot_mutex);
  m.snap.state = m.state;
  m.snap.episode_now = m.episode_record();
  if (m.state == RunState::Failed) m.snap.message = m.failure;
  return m.state;
}

bool Trainer::step_once() { return impl_->step_once(); }
void Trainer::checkpoint() { impl_->write_checkpoint(); }
ParamQueue& Trainer::param_queue() { return impl_->queue; }
std::int64_t Trainer::step() const { return impl_->st.step; }
std::int64_t Trainer::total_steps() const { return impl_->cfg.train.total_steps(); }
const fs::path& Trainer::run_dir() const { return impl_->dir; }
const std::string& Trainer::failure() const { return impl_->failure; }
RunState Trainer::state() const { return impl_->state; }
std::string Trainer::setting(const std::string& key) const {
  return impl_->bound.settings.get(key);
}

std::optional<input::SettingProblem> Trainer::check_change(const std::string& key,
                                                           const std::string& value) const {
  ExperimentConfig now;
  {
    std::lock_guard lock(impl_->snapshot_mutex);
    now = impl_->published_config;
  }
  BoundConfig b(now);
  return b.settings.live_problem(key, value, "");
}

TrainerSnapshot Trainer::snapshot() const {
  std::lock_guard lock(impl_->snapshot_mutex);
  return impl_->snap;
}

}  // namespace fragaria::rl
