// The actor and critic networks shared by TQC, SAC and DDPG (internal to rl/agents; the tests
// use it too).
#pragma once

#include "rl/agents/config.h"
#include "rl/nn/layers.h"

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

namespace fragaria::rl::agents {

using nn::Matrix;
using nn::ParamView;
using nn::Rows;

// Every network computes a batch in parts when asked: set_input (or set_inputs) sizes the
// activations for the whole batch, then forward_rows computes any range of rows (parts may
// run on different threads at the same time); prepare_backward sizes the gradient buffers
// and backward_rows does a range of rows, its parameter gradients into a gradient slot (see
// rl/nn/layers.h). forward and backward do the whole batch in one part.

/// obs -> hidden features: L hidden layers of H units with ReLU, and GFWN after the second
/// one when enabled (after the last one when L < 2).
class ActorTrunk {
 public:
  ActorTrunk() = default;
  ActorTrunk(int obs_dim, const OffPolicyParams& common, const GfwnParams& gfwn,
             std::mt19937_64& rng);

  const Matrix& forward(const Matrix& obs);
  void set_input(const Matrix& obs);
  /// After set_input: only these rows will go through backward (the GFWN layer keeps the
  /// others' activations no longer than it needs them).
  void keep_for_backward(Rows rows);
  void forward_rows(Rows rows);
  /// The output of the last forward.
  const Matrix& forward_output() const { return second_.output(); }
  /// Overwrites the parameter gradients from dL/d(features).
  void backward(const Matrix& grad_features);
  void prepare_backward();
  void backward_rows(const Matrix& grad_features, Rows rows, int slot);
  void set_gradient_slots(int slots);
  void add_gradient_slots();
  void collect(std::vector<ParamView>& out);
  /// Slot `slot`'s (>= 1) gradients, in collect()'s order.
  void collect_gradient_slot(int slot, std::vector<Matrix*>& out);

  bool has_gfwn() const { return gfwn_ != nullptr; }
  int gfwn_groups() const { return gfwn_ ? gfwn_->groups() : 0; }
  int gfwn_norm_groups() const { return gfwn_ ? gfwn_->norm_groups() : 0; }
  /// Replaces the GFWN layer (fresh initialisation); other layers untouched.
  void rebuild_gfwn(int groups, int norm_groups, std::mt19937_64& rng);
  /// Regroups the GFWN layer's GroupNorm statistics, keeping its weights.
  void set_gfwn_norm_groups(int norm_groups) { gfwn_->set_norm_groups(norm_groups); }
  int features() const { return features_; }
  std::int64_t macs_per_sample() const;
  /// Multiply-adds of the GFWN layer per sample (its two branch products).
  std::int64_t gfwn_macs_per_sample() const;

  ActorTrunk(const ActorTrunk& other);
  ActorTrunk& operator=(const ActorTrunk& other);

 private:
  int features_ = 0;
  nn::Mlp first_, second_;
  std::unique_ptr<nn::Gfwn> gfwn_;
  Matrix gfwn_out_, grad_mid_, grad_gfwn_in_;
};

/// Squashed Gaussian policy: trunk, then mean and log-std heads (Linear H -> A).
class GaussianActor {
 public:
  GaussianActor() = default;
  GaussianActor(int obs_dim, int act_dim, const OffPolicyParams& common, const GfwnParams& gfwn,
                std::mt19937_64& rng);

  /// Fills mean() and raw_log_std() for the batch.
  void forward(const Matrix& obs);
  void set_input(const Matrix& obs);
  /// After set_input: only these rows will go through backward.
  void keep_for_backward(Rows rows) { trunk_.keep_for_backward(rows); }
  void forward_rows(Rows rows);
  const Matrix& mean() const { return mean_; }
  const Matrix& raw_log_std() const { return log_std_; }
  /// Overwrites the parameter gradients from dL/dmean and dL/draw_log_std.
  void backward(const Matrix& grad_mean, const Matrix& grad_log_std);
  void prepare_backward();
  void backward_rows(const Matrix& grad_mean, const Matrix& grad_log_std, Rows rows, int slot);
  void set_gradient_slots(int slots);
  /// Slots 1, 2, ... added into the parameters' gradients on one thread (the agents add them
  /// inside their optimiser's step instead, from gradient_slot's lists: the same floats).
  void add_gradient_slots();
  std::vector<ParamView> params();
  /// Slot `slot`'s (>= 1) gradients, in params()'s order: what add_gradient_slots adds.
  std::vector<Matrix*> gradient_slot(int slot);
  ActorTrunk& trunk() { return trunk_; }
  const ActorTrunk& trunk() const { return trunk_; }
  std::int64_t macs_per_sample() const;

 private:
  ActorTrunk trunk_;
  nn::Linear mean_head_, log_std_head_;
  Matrix mean_, log_std_, grad_features_, grad_part_;
};

/// Deterministic policy (DDPG): trunk, Linear H -> A, tanh.
class DeterministicActor {
 public:
  DeterministicActor() = default;
  DeterministicActor(int obs_dim, int act_dim, const OffPolicyParams& common,
                     const GfwnParams& gfwn, std::mt19937_64& rng);
  /// Returns the action in [-1, 1] (batch x A).
  const Matrix& forward(const Matrix& obs);
  void backward(const Matrix& grad_action);
  std::vector<ParamView> params();
  ActorTrunk& trunk() { return trunk_; }
  const ActorTrunk& trunk() const { return trunk_; }
  std::int64_t macs_per_sample() const;

 private:
  ActorTrunk trunk_;
  nn::Linear head_;
  Matrix pre_, action_, grad_pre_, grad_features_;
};

/// N critics over [obs, action] with `outputs` values each (M quantiles, or 1 Q-value).
class CriticEnsemble {
 public:
  CriticEnsemble() = default;
  CriticEnsemble(int obs_dim, int act_dim, int n_critics, int outputs,
                 const OffPolicyParams& common, std::mt19937_64& rng);

  /// Forward of every critic; output(n) is (batch x outputs).
  void forward(const Matrix& obs, const Matrix& actions);
  /// The input [obs, actions] of every critic (before forward_rows), in input slot 0.
  void set_inputs(const Eigen::Ref<const Matrix>& obs, const Eigen::Ref<const Matrix>& actions);
  /// Another input in slot `slot` (0 or 1), read by a critic after use_inputs(n, slot): the
  /// critics can then take the two inputs at different times, in different threads.
  void fill_inputs(const Eigen::Ref<const Matrix>& obs, const Eigen::Ref<const Matrix>& actions,
                   int slot);
  void use_inputs(int n, int slot) { critics_[n].set_input(inputs_[slot]); }
  /// Rows of critic n.
  void forward_rows(int n, Rows rows) { critics_[n].forward_rows(rows); }
  const Matrix& output(int n) const { return critics_[n].output(); }
  int size() const { return static_cast<int>(critics_.size()); }
  /// Parameter gradients from dL/d(output n) for each critic.
  void backward(const std::vector<Matrix>& grad_outputs);
  /// Critic n alone, the whole batch.
  void backward(int n, const Matrix& grad_output);
  /// dL/d(actions) only (parameter gradients untouched): the actor's path.
  void backward_to_actions(const std::vector<Matrix>& grad_outputs, Matrix& grad_actions);
  /// Critic n's part of it, into its own buffer (see sum_action_gradients).
  void backward_to_actions(int n, const Matrix& grad_output);
  /// grad_actions (batch x act_dim) = the sum over critics of their dL/d(actions), in critic
  /// order.
  void sum_action_gradients(Eigen::Ref<Matrix> grad_actions) const;
  /// The same for the batch's rows `rows` only: grad_actions is (rows.size() x act_dim).
  void sum_action_gradients(Eigen::Ref<Matrix> grad_actions, Rows rows) const;
  /// Critic n's parameters: the range [first, last) of params().
  std::pair<std::size_t, std::size_t> parameter_range(int n) const;
  std::vector<ParamView> params();
  std::int64_t macs_per_sample() const;  // all critics, forward

 private:
  int obs_dim_ = 0, act_dim_ = 0;
  std::vector<nn::Mlp> critics_;
  Matrix inputs_[2];
  std::vector<Matrix> grad_inputs_;  // per critic, dL/d[obs, action]
};

}  // namespace fragaria::rl::agents
