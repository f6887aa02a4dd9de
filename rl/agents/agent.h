// The learner interface: TQC (with GFWN and Dynamic L2), SAC and DDPG behind one type.
//
// Usage by a trainer (stable-baselines3's loop):
//   auto agent = make_agent("drfw-tqc", obs_dim, act_dim, low, high, config, seed);
//   ReplayBuffer buffer(config.common.buffer_size, obs_dim, act_dim, seed + 1);
//   for step t = 1, 2, ...:
//     if t <= learning_starts: agent->random_action(a) else agent->act(obs, a, false);
//     env step; buffer.add(obs, a, r, next_obs, terminated); if episode ended: on_episode_end()
//     if t > learning_starts and t % train_freq == 0: gradient_steps x agent->update(buffer, t)
// Actions are in the environment's box [low, high]; internally the networks see actions
// normalised to [-1, 1].
#pragma once

#include "rl/agents/config.h"
#include "rl/agents/replay_buffer.h"

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace fragaria::rl::agents {

/// What one gradient step did. Values that do not apply to an algorithm are 0 (alpha for
/// DDPG, dl2_term and lambda without DL2). `finite` is false when a loss or a parameter
/// became NaN or infinite; the update itself never throws.
struct UpdateStats {
  double critic_loss = 0;  // quantile Huber (TQC) or MSE (SAC, DDPG), without the DL2 term
  double actor_loss = 0;
  double alpha = 0;  // entropy coefficient used in this update
  double alpha_loss = 0;
  double entropy = 0;   // -mean log pi of the batch's sampled actions (SAC, TQC; DDPG: 0)
  double dl2_term = 0;  // pairwise quantile spread (Eq. 16) before weighting
  double lambda = 0;    // DL2 weight at this step (Eq. 17)
  bool finite = true;
};

/// What a live change did beyond changing values: a sentence for the run's events and the
/// TUI's status line ("GFWN layer re-initialised (K 4 -> 8)"), empty when only values changed.
struct LiveEffect {
  std::string note;
};

class Agent {
 public:
  virtual ~Agent() = default;

  virtual std::string_view variant() const = 0;
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  virtual const AgentConfig& config() const = 0;

  /// One observation -> one action in [low, high]. Exploration (sampling, DDPG's noise) uses
  /// the agent's own seeded generator; deterministic gives the mean action (no noise).
  /// Does not allocate.
  virtual void act(std::span<const float> obs, std::span<float> action, bool deterministic) = 0;
  /// Uniform action in [low, high] from the exploration generator (before learning_starts).
  virtual void random_action(std::span<float> action) = 0;
  /// Resets per-episode exploration state (the Ornstein-Uhlenbeck noise).
  virtual void on_episode_end() {}

  /// One gradient step on a minibatch sampled from `buffer` (which must hold at least one
  /// transition). env_step is the number of environment steps so far (DL2's t).
  virtual UpdateStats update(const ReplayBuffer& buffer, std::int64_t env_step) = 0;
  /// Gradient steps done so far.
  virtual std::int64_t update_count() const = 0;
  virtual bool parameters_finite() const = 0;

  /// Networks, target networks, optimiser states, entropy coefficient, every generator and
  /// counter, and the settings that shape the state (K, GroupNorm groups; the learning rate,
  /// the DL2 schedule and the entropy target too). The other live values (tau, DDPG's noise
  /// sigma) come from the configuration: a resumed agent is built from the configuration it
  /// was saved with, then loaded. load throws
  /// std::invalid_argument (naming the record) for another variant, other shapes or a
  /// damaged stream; after a successful load the agent continues bit-identically.
  virtual void save(std::ostream& out) const = 0;
  virtual void load(std::istream& in) = 0;
  /// Transfer strategy: copies actor, critics, target networks and the entropy coefficient
  /// from an agent of the same variant and shapes (optimiser states and generators are
  /// kept). Throws std::invalid_argument otherwise.
  virtual void load_networks_from(const Agent& other) = 0;

  /// Applies, between updates, every live setting of `config` that differs from config():
  ///   agent.learning_rate (TQC, SAC; DDPG uses ddpg.learning_rate), ddpg.learning_rate
  ///   (DDPG), agent.tau, the entropy target (tqc.* for TQC, sac.* for SAC:
  ///   auto_target_entropy and target_entropy), gfwn.groups and gfwn.norm_groups (with GFWN),
  ///   dl2.lambda0 and dl2.horizon_steps (with DL2), ddpg.noise_sigma (DDPG).
  /// A new K re-initialises the GFWN layer (its weights from the agent's initialisation
  /// generator, its optimiser state from zero), keeping every other weight and state, and says
  /// so in the note; a new norm_groups alone regroups GroupNorm's statistics and keeps the
  /// weights. The variant's flags are applied to `config` first (as make_agent does).
  /// Fields this agent does not read (the trainer's agent.buffer_size, learning_starts,
  /// train_freq and gradient_steps, and the sections of other algorithms) are taken over into
  /// config() without effect. Any other field that differs (network shapes, batch size, gamma,
  /// critic and quantile counts, initial alpha, the noise kind, ...) is std::logic_error, as is
  /// an invalid K (the settings schema validates every value first: K divides hidden_units,
  /// and norm_groups, 0 meaning K, divides hidden_units / K).
  virtual LiveEffect apply_live(const AgentConfig& config) = 0;
  /// Threads of the updates from the next one on (the calling thread and threads - 1
  /// helpers, rl/nn/workers.h; DDPG's update has one). Results do not depend on it.
  /// Throws std::invalid_argument for threads < 1.
  virtual void set_threads(int threads) = 0;
  /// With threads > 1: whether an update may run on the calling thread alone when that
  /// measures faster, as beside other busy processes (rl/nn/team_choice.h). On by default;
  /// off, every update uses the whole team. The same results either way.
  virtual void set_adaptive_threads(bool /*on*/) {}
  /// The updates so far that a team of threads > 1 ran on one thread.
  virtual std::int64_t solo_updates() const { return 0; }
  /// Entropy coefficient now (0 for DDPG).
  virtual double alpha() const = 0;

  /// Multiply-adds of one update at the configured batch size (for the GFLOP/s figures).
  virtual std::int64_t macs_per_update() const = 0;
};

/// Builds a variant (tqc, tqc+dl2, tqc+gfwn, drfw-tqc, sac, ddpg). The variant's own flags
/// (gfwn.enabled, dl2.enabled) are applied on top of `config`. Throws std::invalid_argument
/// for an unknown variant (listing the valid names) or invalid settings.
std::unique_ptr<Agent> make_agent(std::string_view variant, int obs_dim, int act_dim,
                                  const Eigen::VectorXf& action_low,
                                  const Eigen::VectorXf& action_high, const AgentConfig& config,
                                  std::uint64_t seed);

/// Threads of the updates of the agents made after the call (the calling thread and
/// threads - 1 helpers, see rl/nn/workers.h); 1 until set. Results do not depend on it.
/// Throws std::invalid_argument for threads < 1.
void set_num_threads(int threads);
int num_threads();

}  // namespace fragaria::rl::agents
