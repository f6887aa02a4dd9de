// Soft Actor-Critic (Haarnoja et al. 2018) as stable-baselines3 runs it: N Q-critics, the
// target from the minimum of the target critics, MSE loss summed over critics (with 1/2).
#include "rl/agents/sac.h"

namespace fragaria::rl::agents {

SacAgent::SacAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                   const AgentConfig& config, std::uint64_t seed)
    : SoftAgentBase(std::move(variant), obs_dim, act_dim, box, config, seed,
                    config.sac.auto_target_entropy, config.sac.target_entropy,
                    config.sac.initial_alpha) {
  init_critics(config.sac.n_critics, 1);
}

void SacAgent::critic_update(const Batch& batch, const Matrix& actions, const Matrix& next_actions,
                             const Matrix& next_log_prob, float alpha, std::int64_t,
                             UpdateStats& stats) {
  const Eigen::Index rows = batch.obs.rows();
  const int n_critics = critics_.size();
  const float gamma = static_cast<float>(config_.common.gamma);
  // y = r + gamma (1 - done) (min_n Q'_n(s', a') - alpha log pi(a'|s')).
  target_critics_.forward(batch.next_obs, next_actions);
  if (target_.rows() != rows || target_.cols() != 1) target_.resize(rows, 1);
  target_ = target_critics_.output(0);
  for (int n = 1; n < n_critics; ++n) target_ = target_.cwiseMin(target_critics_.output(n));
  target_ = batch.rewards.array() + gamma * (1.0f - batch.terminated.array()) *
                                        (target_.array() - alpha * next_log_prob.array());
  // L = 1/2 sum_n mean_b (Q_n - y)^2.
  critics_.forward(batch.obs, actions);
  double loss = 0.0;
  const float inv_rows = 1.0f / static_cast<float>(rows);
  for (int n = 0; n < n_critics; ++n) {
    Matrix& grad = grad_outputs_[n];
    if (grad.rows() != rows || grad.cols() != 1) grad.resize(rows, 1);
    grad = critics_.output(n) - target_;
    loss += 0.5 * static_cast<double>(grad.squaredNorm()) / static_cast<double>(rows);
    grad *= inv_rows;
  }
  critics_.backward(grad_outputs_);
  critic_opt_.step();
  stats.critic_loss = loss;
}

void SacAgent::actor_value(Matrix& value, std::vector<Matrix>& grad_outputs) {
  // min_n Q_n(s, a): the gradient goes to the critic that is the minimum (the first on ties).
  const int n_critics = critics_.size();
  const Eigen::Index rows = critics_.output(0).rows();
  for (int n = 0; n < n_critics; ++n) {
    if (grad_outputs[n].rows() != rows || grad_outputs[n].cols() != 1)
      grad_outputs[n].resize(rows, 1);
    grad_outputs[n].setZero();
  }
  for (Eigen::Index b = 0; b < rows; ++b) {
    int best = 0;
    for (int n = 1; n < n_critics; ++n)
      if (critics_.output(n)(b, 0) < critics_.output(best)(b, 0)) best = n;
    value(b, 0) = critics_.output(best)(b, 0);
    grad_outputs[best](b, 0) = 1.0f;
  }
}

double SacAgent::configured_target_entropy(const AgentConfig& config) const {
  return config.sac.auto_target_entropy ? -static_cast<double>(act_dim_)
                                        : config.sac.target_entropy;
}

void SacAgent::require_same_algorithm(const AgentConfig& next) const {
  require_unchanged("sac.n_critics", config_.sac.n_critics, next.sac.n_critics);
  require_unchanged("sac.initial_alpha", config_.sac.initial_alpha, next.sac.initial_alpha);
}

}  // namespace fragaria::rl::agents
