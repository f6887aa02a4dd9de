// Truncated Quantile Critics (Kuznetsov et al. 2020) with the paper's Dynamic L2 term
// (Section 2.4.3). The actor, the entropy coefficient and the update order are in
// soft_agent.cpp; this file holds the distributional critic step.
#include "rl/agents/tqc.h"

#include "rl/agents/losses.h"

#include <algorithm>
#include <cmath>

namespace fragaria::rl::agents {

TqcAgent::TqcAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                   const AgentConfig& config, std::uint64_t seed)
    : SoftAgentBase(std::move(variant), obs_dim, act_dim, box, config, seed,
                    config.tqc.auto_target_entropy, config.tqc.target_entropy,
                    config.tqc.initial_alpha) {
  init_critics(config.tqc.n_critics, config.tqc.n_quantiles);
  const int pooled = config.tqc.n_critics * config.tqc.n_quantiles;
  kept_ = pooled - config.tqc.drop_per_critic * config.tqc.n_critics;
  pooled_.resize(static_cast<std::size_t>(pooled));
}

void TqcAgent::critic_update(const Batch& batch, const Matrix& actions, const Matrix& next_actions,
                             const Matrix& next_log_prob, float alpha, std::int64_t env_step,
                             UpdateStats& stats) {
  const int n_critics = config_.tqc.n_critics, quantiles = config_.tqc.n_quantiles;
  const Eigen::Index rows = batch.obs.rows();
  const float gamma = static_cast<float>(config_.common.gamma);

  // Eqs. 8 and 9: pool the target critics' quantiles of (s', a'), sort, drop the top d per
  // critic, and y_i = r + gamma (1 - done) (z_(i) - alpha log pi(a'|s')).
  target_critics_.forward(batch.next_obs, next_actions);
  if (target_.rows() != rows || target_.cols() != kept_) target_.resize(rows, kept_);
  for (Eigen::Index b = 0; b < rows; ++b) {
    for (int n = 0; n < n_critics; ++n)
      for (int m = 0; m < quantiles; ++m)
        pooled_[n * quantiles + m] = target_critics_.output(n)(b, m);
    std::partial_sort(pooled_.begin(), pooled_.begin() + kept_, pooled_.end());
    const float bootstrap = gamma * (1.0f - batch.terminated(b, 0));
    const float entropy = alpha * next_log_prob(b, 0);
    for (int i = 0; i < kept_; ++i)
      target_(b, i) = batch.rewards(b, 0) + bootstrap * (pooled_[i] - entropy);
  }

  // Eqs. 13 to 15 per critic, averaged over the critics; Eqs. 16 to 18 when DL2 is on.
  critics_.forward(batch.obs, actions);
  const double inv_critics = 1.0 / n_critics;
  const double lambda = config_.dl2.enabled
                            ? dl2_lambda(config_.dl2.lambda0, config_.dl2.horizon_steps, env_step)
                            : 0.0;
  double loss = 0.0, spread = 0.0;
  for (int n = 0; n < n_critics; ++n) {
    loss += quantile_huber_loss(critics_.output(n), target_, config_.tqc.huber_kappa,
                                &grad_outputs_[n], inv_critics);
    if (config_.dl2.enabled)
      spread += dl2_spread(critics_.output(n), lambda > 0 ? &grad_outputs_[n] : nullptr,
                           lambda * inv_critics);
  }
  critics_.backward(grad_outputs_);
  critic_opt_.step();
  stats.critic_loss = loss * inv_critics;
  stats.dl2_term = spread * inv_critics;
  stats.lambda = lambda;
}

void TqcAgent::actor_value(Matrix& value, std::vector<Matrix>& grad_outputs) {
  // Eq. 10 uses the mean of all N x M quantiles, untruncated.
  const int n_critics = critics_.size();
  const float weight = 1.0f / static_cast<float>(n_critics * config_.tqc.n_quantiles);
  value.setZero();
  for (int n = 0; n < n_critics; ++n) {
    const Matrix& out = critics_.output(n);
    value += out.rowwise().sum() * weight;
    if (grad_outputs[n].rows() != out.rows() || grad_outputs[n].cols() != out.cols())
      grad_outputs[n].resize(out.rows(), out.cols());
    grad_outputs[n].setConstant(weight);
  }
}

std::int64_t TqcAgent::critic_output_count() const {
  return static_cast<std::int64_t>(config_.tqc.n_critics) * config_.tqc.n_quantiles;
}

}  // namespace fragaria::rl::agents

namespace fragaria::rl::agents {

double TqcAgent::configured_target_entropy(const AgentConfig& config) const {
  return config.tqc.auto_target_entropy ? -static_cast<double>(act_dim_)
                                        : config.tqc.target_entropy;
}

void TqcAgent::require_same_algorithm(const AgentConfig& next) const {
  const TqcParams &now = config_.tqc, &to = next.tqc;
  require_unchanged("tqc.n_critics", now.n_critics, to.n_critics);
  require_unchanged("tqc.n_quantiles", now.n_quantiles, to.n_quantiles);
  require_unchanged("tqc.drop_per_critic", now.drop_per_critic, to.drop_per_critic);
  require_unchanged("tqc.initial_alpha", now.initial_alpha, to.initial_alpha);
  require_unchanged("tqc.huber_kappa", now.huber_kappa, to.huber_kappa);
}

}  // namespace fragaria::rl::agents
