// What TQC and SAC share (internal to rl/agents): the squashed Gaussian actor, the learned
// entropy coefficient (Eq. 7), acting, the update skeleton in stable-baselines3's order, and
// saving. The derived classes supply the critics' target and loss (tqc.cpp, sac.cpp).
#pragma once

#include "rl/agents/agent.h"
#include "rl/agents/networks.h"
#include "rl/nn/optim.h"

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
/// Maps environment actions to [-1, 1] and back.
struct ActionBox {
  Eigen::VectorXf low, high, center, half_range;
  ActionBox() = default;
  ActionBox(const Eigen::VectorXf& low_, const Eigen::VectorXf& high_);
  void normalise(const Matrix& env_actions, Matrix& out) const;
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
  UpdateStats update(const ReplayBuffer& buffer, std::int64_t env_step) override;
  std::int64_t update_count() const override { return updates_; }
  bool parameters_finite() const override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  void load_networks_from(const Agent& other) override;
  LiveEffect apply_live(const AgentConfig& config) override;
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
  /// Critic step: from next actions/log-probs (normalised), compute the target, the loss and
  /// its gradient, step the critic optimiser. Fills the loss fields of stats.
  virtual void critic_update(const Batch& batch, const Matrix& actions, const Matrix& next_actions,
                             const Matrix& next_log_prob, float alpha, std::int64_t env_step,
                             UpdateStats& stats) = 0;
  /// From the critics' outputs on (obs, pi actions): the value term Q(s, a) per sample
  /// (batch x 1) and its gradient d(sum_b value_b)/d(output n) into grad_outputs.
  virtual void actor_value(Matrix& value, std::vector<Matrix>& grad_outputs) = 0;
  /// Extra multiply-adds of the critic loss (none for the networks themselves).
  virtual std::int64_t critic_output_count() const = 0;
  /// The target entropy H_T that `config` sets for this algorithm (its own section).
  virtual double configured_target_entropy(const AgentConfig& config) const = 0;
  /// apply_live's check of the algorithm's own settings that cannot change (logic_error).
  virtual void require_same_algorithm(const AgentConfig& next) const = 0;

  std::string variant_;
  int obs_dim_, act_dim_;
  ActionBox box_;
  AgentConfig config_;
  std::mt19937_64 init_rng_, explore_rng_, update_rng_;

  GaussianActor actor_, policy_;  // policy_: a copy for one-observation acting
  std::vector<ParamView> actor_params_, policy_params_;
  bool policy_stale_ = true;
  CriticEnsemble critics_, target_critics_;
  std::vector<ParamView> critic_params_, target_params_;
  nn::Adam actor_opt_, critic_opt_, alpha_opt_;
  Matrix log_alpha_, grad_log_alpha_;  // (1 x 1)
  double target_entropy_;
  std::int64_t updates_ = 0;

  // Workspaces, sized at the first update.
  Batch batch_;
  Matrix actions_, eps_, next_actions_, next_log_prob_, pi_actions_, log_prob_;
  Matrix value_, grad_actions_, grad_log_prob_, grad_mean_, grad_log_std_;
  std::vector<Matrix> grad_outputs_;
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
