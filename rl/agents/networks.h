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

/// obs -> hidden features: L hidden layers of H units with ReLU, and GFWN after the second
/// one when enabled (after the last one when L < 2).
class ActorTrunk {
 public:
  ActorTrunk() = default;
  ActorTrunk(int obs_dim, const OffPolicyParams& common, const GfwnParams& gfwn,
             std::mt19937_64& rng);

  const Matrix& forward(const Matrix& obs);
  /// The output of the last forward.
  const Matrix& forward_output() const { return *output_; }
  /// Overwrites the parameter gradients from dL/d(features).
  void backward(const Matrix& grad_features);
  void collect(std::vector<ParamView>& out);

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
  const Matrix* output_ = nullptr;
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
  const Matrix& mean() const { return mean_; }
  const Matrix& raw_log_std() const { return log_std_; }
  /// Overwrites the parameter gradients from dL/dmean and dL/draw_log_std.
  void backward(const Matrix& grad_mean, const Matrix& grad_log_std);
  std::vector<ParamView> params();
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
  const Matrix& output(int n) const { return *outputs_[n]; }
  int size() const { return static_cast<int>(critics_.size()); }
  /// Parameter gradients from dL/d(output n) for each critic.
  void backward(const std::vector<Matrix>& grad_outputs);
  /// dL/d(actions) only (parameter gradients untouched): the actor's path.
  void backward_to_actions(const std::vector<Matrix>& grad_outputs, Matrix& grad_actions);
  std::vector<ParamView> params();
  std::int64_t macs_per_sample() const;  // all critics, forward

 private:
  int worker_threads() const;

  int obs_dim_ = 0, act_dim_ = 0;
  std::vector<nn::Mlp> critics_;
  std::vector<const Matrix*> outputs_;
  Matrix input_;
  std::vector<Matrix> grad_inputs_;  // per critic, dL/d[obs, action]
};

}  // namespace fragaria::rl::agents
