// What TQC and SAC share (internal to rl/agents): the squashed Gaussian actor, the learned
// entropy coefficient (Eq. 7), acting, saving, and the steps of an update that both take
// (sampling, the policy's forward pass, the entropy step, a critic's optimiser step, the
// actor's step). tqc.cpp and sac.cpp each write their update top to bottom from these.
//
// Threads: an update is a few phases of independent tasks (rl/nn/workers.h), coarse enough
// that two threads synchronise about eight times per update: the minibatch's copying and its
// noise's arithmetic in two parts (the generators' draws are made first, in order); the
// policy's forward pass on [s'; s] in four parts beside one task per critic's forward pass on
// (s, a); one task per target critic, then the truncated targets in two parts of the batch;
// one task per critic for its loss, backward pass, optimiser step, target average and its
// pass on the policy's actions; the actor's squashing and backward pass in two parts of the
// batch, and its optimiser step in two parts of its parameters. The parts are the same
// whatever the thread count, so the results are too, and each update may run with the helper
// or without it: TeamChoice (rl/nn/team_choice.h) picks whichever the updates' own times
// measure faster (one thread beside busy processes that slow the team down).
#pragma once

#include "rl/agents/agent.h"
#include "rl/agents/networks.h"
#include "rl/nn/optim.h"
#include "rl/nn/team_choice.h"
#include "rl/nn/workers.h"

#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl::nn {
class BinaryWriter;
class BinaryReader;
}  // namespace fragaria::rl::nn

namespace fragaria::rl::agents {

/// Fills m with standard normal values (Box-Muller on the generator's 64-bit outputs, no
/// cached state, so the generator alone is the state).
void fill_standard_normal(Matrix& m, std::mt19937_64& rng);
/// fill_standard_normal in two steps, so that threads can share the arithmetic: the
/// generator's draws for n values (two per pair of values) appended to `draws`, then the
/// values of m (m.size() = n) from them: the same floats.
void draw_standard_normal(Eigen::Index n, std::mt19937_64& rng, std::vector<std::uint64_t>& draws);
void standard_normal_from(const std::uint64_t* draws, Matrix& m);
/// Maps environment actions to [-1, 1] and back.
struct ActionBox {
  Eigen::VectorXf low, high, center, half_range;
  ActionBox() = default;
  ActionBox(const Eigen::VectorXf& low_, const Eigen::VectorXf& high_);
  void normalise(const Matrix& env_actions, Matrix& out) const;
  /// The rows `rows` only, out already sized.
  void normalise(const Matrix& env_actions, Matrix& out, Rows rows) const;
  void to_env(const float* normalised, float* env, int dims) const;
};

/// For apply_live: throws std::logic_error naming `key` when a setting that a running agent
/// cannot take differs.
template <class T>
void require_unchanged(std::string_view key, const T& now, const T& next) {
  if (now == next) return;
  std::ostringstream message;
  message << "apply_live: " << key << " cannot change in a running agent (" << now << " -> "
          << next << ")";
  throw std::logic_error(message.str());
}

/// The rule for K at the start, live and on load: K > 0 divides hidden_units, and the GroupNorm
/// groups (norm_groups, 0 meaning K) divide hidden_units / K.
inline bool gfwn_fits(const GfwnParams& gfwn, int hidden_units) {
  return gfwn.groups > 0 && hidden_units % gfwn.groups == 0 && gfwn.norm_groups >= 0 &&
         (hidden_units / gfwn.groups) % gfwn.effective_norm_groups() == 0;
}

class SoftAgentBase : public Agent {
 public:
  SoftAgentBase(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                const AgentConfig& config, std::uint64_t seed, bool auto_target_entropy,
                double target_entropy, double initial_alpha);

  std::string_view variant() const override { return variant_; }
  int obs_dim() const override { return obs_dim_; }
  int act_dim() const override { return act_dim_; }
  const AgentConfig& config() const override { return config_; }
  void act(std::span<const float> obs, std::span<float> action, bool deterministic) override;
  void random_action(std::span<float> action) override;
  std::int64_t update_count() const override { return updates_; }
  bool parameters_finite() const override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  void load_networks_from(const Agent& other) override;
  LiveEffect apply_live(const AgentConfig& config) override;
  void set_threads(int threads) override;
  double alpha() const override;
  std::int64_t macs_per_update() const override;

  // Inspection (tests, bench): the parameter lists and the actor's optimiser.
  const std::vector<ParamView>& actor_parameters() const { return actor_params_; }
  const std::vector<ParamView>& critic_parameters() const { return critic_params_; }
  const std::vector<ParamView>& target_parameters() const { return target_params_; }
  const nn::Adam& actor_optimizer() const { return actor_opt_; }
  const nn::Adam& critic_optimizer() const { return critic_opt_; }

 protected:
  /// Builds the critics and their targets (called by the derived constructor).
  void init_critics(int n_critics, int outputs);
  /// The target entropy H_T that `config` sets for this algorithm (its own section).
  virtual double configured_target_entropy(const AgentConfig& config) const = 0;
  /// apply_live's check of the algorithm's own settings that cannot change (logic_error).
  virtual void require_same_algorithm(const AgentConfig& next) const = 0;

  void set_adaptive_threads(bool on) override { adaptive_threads_ = on; }
  std::int64_t solo_updates() const override { return solo_updates_; }

  // The shared steps of an update, in the order the updates take them.
  /// The team for this update (made at the first, of threads_), its helpers taking part or
  /// not as team_choice_ has it; starts the update's clock. finish_update records the time.
  nn::Workers& begin_update();
  /// The minibatch (s, a, r, done, s'), its actions normalised, [s'; s] stacked and the
  /// policy's noise for both (eps for s' drawn first).
  void sample(const ReplayBuffer& buffer, nn::Workers& workers);
  /// The policy on [s'; s], reparameterised: a' and a~ with their log-probabilities; beside
  /// it, the critics on the sampled (s, a). One phase.
  void forward_policy_and_critics(nn::Workers& workers);
  /// Eq. 7: J(alpha) = E[-log(alpha) (log pi(a~|s) + H_T)], one step on log(alpha). Returns
  /// alpha from before the step, which every loss of the update uses.
  float entropy_step(UpdateStats& stats);
  /// Critic n's backward pass and optimiser step from the loss gradient in grad_outputs_[n],
  /// then its target's Polyak average (tau).
  void critic_step(int n);
  /// Critic n on (s, a~) with its updated parameters (for Eq. 10).
  void forward_critic_on_policy(int n);
  /// Eq. 10's actor step, from every critic's dQ/da~ (critics_.backward_to_actions done):
  /// through the squashing, the actor's backward pass in two parts, its optimiser step.
  void actor_step(nn::Workers& workers, float alpha);

  /// The rows of s' and of s in the stacked policy batch.
  Rows next_rows() const { return {0, batch_rows()}; }
  Rows current_rows() const { return {batch_rows(), 2 * batch_rows()}; }
  Eigen::Index batch_rows() const { return config_.common.batch_size; }
  auto next_actions() const { return policy_actions_.topRows(batch_rows()); }
  auto next_log_prob() const { return policy_log_prob_.topRows(batch_rows()); }
  auto policy_actions() const { return policy_actions_.bottomRows(batch_rows()); }
  auto policy_log_prob() const { return policy_log_prob_.bottomRows(batch_rows()); }
  void finish_update(UpdateStats& stats);

  std::string variant_;
  int obs_dim_, act_dim_;
  ActionBox box_;
  AgentConfig config_;
  std::mt19937_64 init_rng_, explore_rng_, update_rng_;
  int threads_;  // num_threads() when the agent was made
  std::unique_ptr<nn::Workers> workers_;
  bool adaptive_threads_ = true;
  nn::TeamChoice team_choice_;
  std::chrono::steady_clock::time_point update_start_;
  std::int64_t solo_updates_ = 0;  // updates of a team run by the calling thread alone

  GaussianActor actor_, policy_;  // policy_: a copy for one-observation acting
  std::vector<ParamView> actor_params_, policy_params_;
  std::vector<std::vector<Matrix*>> actor_slot_gradients_;  // the actor's gradient slot 1
  bool policy_stale_ = true;
  CriticEnsemble critics_, target_critics_;
  std::vector<ParamView> critic_params_, target_params_;
  nn::Adam actor_opt_, critic_opt_, alpha_opt_;
  Matrix log_alpha_, grad_log_alpha_;  // (1 x 1)
  double target_entropy_;
  std::int64_t updates_ = 0;

  // Workspaces, sized at the first update. The policy's rows are [s'; s] (2 batch rows).
  Batch batch_;
  Matrix actions_, stacked_obs_, stacked_eps_, policy_actions_, policy_log_prob_;
  Matrix eps_[2];  // the noise of s' and of s, before stacking
  std::vector<std::size_t> picked_;  // the batch's rows of the replay buffer
  std::vector<std::uint64_t> noise_draws_;
  Matrix grad_actions_, grad_log_prob_, grad_mean_, grad_log_std_;
  std::vector<Matrix> grad_outputs_, critic_values_;  // per critic
  std::vector<double> critic_losses_, critic_spreads_;  // per critic
  Matrix value_;
  Matrix obs1_, eps1_, action1_, log_prob1_;

 private:
  void write(nn::BinaryWriter& out) const;
  void read(nn::BinaryReader& in);
  void rebind_actor();
  /// Gives the actor's GFWN layer K groups and `norm_groups` GroupNorm groups per group: a new
  /// K re-initialises the layer from init_rng_; the same K only regroups the statistics.
  void reshape_gfwn(int groups, int norm_groups);
};

}  // namespace fragaria::rl::agents
