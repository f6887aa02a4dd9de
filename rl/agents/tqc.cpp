// Truncated Quantile Critics (Kuznetsov et al. 2020) with the paper's Dynamic L2 term
// (Section 2.4.3): the update, top to bottom in the paper's order. The actor, the entropy
// coefficient and the steps TQC shares with SAC are in soft_agent.cpp.
#include "rl/agents/tqc.h"

#include "rl/agents/losses.h"

#include <algorithm>
#include <cmath>

namespace fragaria::rl::agents {

namespace {

// Eqs. 8 and 9 for the rows `rows`: per sample, the N M quantiles of the target critics
// pooled, the d N largest dropped (a partial selection: the G kept come out in no particular
// order, which the loss does not depend on), and y_i = r + gamma (1 - done) (z_i - alpha
// log pi(a'|s')).
void truncated_targets(const CriticEnsemble& target_critics, const Batch& batch,
                       const Eigen::Ref<const Matrix>& next_log_prob, float alpha, float gamma,
                       int kept, Rows rows, std::vector<float>& pooled, Matrix& target) {
  const int n_critics = target_critics.size();
  const int quantiles = static_cast<int>(target_critics.output(0).cols());
  for (Eigen::Index b = rows.begin; b < rows.end; ++b) {
    for (int n = 0; n < n_critics; ++n)
      for (int m = 0; m < quantiles; ++m)
        pooled[static_cast<std::size_t>(n * quantiles + m)] = target_critics.output(n)(b, m);
    if (kept < static_cast<int>(pooled.size()))
      std::nth_element(pooled.begin(), pooled.begin() + kept, pooled.end());
    const float bootstrap = gamma * (1.0f - batch.terminated(b, 0));
    const float entropy = alpha * next_log_prob(b, 0);
    for (int i = 0; i < kept; ++i)
      target(b, i) = batch.rewards(b, 0) + bootstrap * (pooled[static_cast<std::size_t>(i)] - entropy);
  }
}

}  // namespace

TqcAgent::TqcAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                   const AgentConfig& config, std::uint64_t seed)
    : SoftAgentBase(std::move(variant), obs_dim, act_dim, box, config, seed,
                    config.tqc.auto_target_entropy, config.tqc.target_entropy,
                    config.tqc.initial_alpha) {
  init_critics(config.tqc.n_critics, config.tqc.n_quantiles);
  const int pooled = config.tqc.n_critics * config.tqc.n_quantiles;
  kept_ = pooled - config.tqc.drop_per_critic * config.tqc.n_critics;
  for (auto& p : pooled_) p.resize(static_cast<std::size_t>(pooled));
}

UpdateStats TqcAgent::update(const ReplayBuffer& buffer, std::int64_t env_step) {
  UpdateStats stats;
  nn::Workers& workers = begin_update();
  const int n_critics = critics_.size(), quantiles = config_.tqc.n_quantiles;
  const Eigen::Index rows = batch_rows();
  const float inv_batch = 1.0f / static_cast<float>(rows);
  sample(buffer, workers);

  // The policy's a' ~ pi(.|s') and a~ ~ pi(.|s), and the critics' quantiles of (s, a).
  forward_policy_and_critics(workers);

  // Eq. 7, the entropy coefficient's step (alpha from before it serves every loss below).
  const float alpha = entropy_step(stats);

  // Eqs. 8 and 9: the truncated target, from the target critics on (s', a').
  const float gamma = static_cast<float>(config_.common.gamma);
  if (target_.rows() != rows || target_.cols() != kept_) target_.resize(rows, kept_);
  target_critics_.set_inputs(batch_.next_obs, next_actions());
  // Each target critic whole on one thread (its weights stay in that core's cache), then
  // the pooled selection over rows.
  workers.run(n_critics, [&](int n) { target_critics_.forward_rows(n, {0, rows}); });
  workers.run(kTargetParts, [&](int part) {
    truncated_targets(target_critics_, batch_, next_log_prob(), alpha, gamma, kept_,
                      nn::split_rows(rows, part, kTargetParts), pooled_[part], target_);
  });

  // Per critic: Eqs. 13 to 15, averaged over the critics, plus Eqs. 16 to 18 with DL2; the
  // critic's step and its target's average; then the updated critic on (s, a~) for Eq. 10,
  // which takes the mean of all N M quantiles, untruncated (a constant gradient).
  const double inv_critics = 1.0 / n_critics;
  const double lambda = config_.dl2.enabled
                            ? dl2_lambda(config_.dl2.lambda0, config_.dl2.horizon_steps, env_step)
                            : 0.0;
  const float weight = 1.0f / static_cast<float>(n_critics * quantiles);
  critics_.fill_inputs(batch_.obs, policy_actions(), 1);
  workers.run(n_critics, [&](int n) {
    Matrix& grad = grad_outputs_[n];
    critic_losses_[n] =
        quantile_huber_loss(critics_.output(n), target_, config_.tqc.huber_kappa, &grad, inv_critics);
    critic_spreads_[n] = config_.dl2.enabled
                             ? dl2_spread(critics_.output(n), lambda > 0 ? &grad : nullptr,
                                          lambda * inv_critics)
                             : 0.0;
    critic_step(n);
    forward_critic_on_policy(n);
    critic_values_[n].noalias() = critics_.output(n).rowwise().sum() * weight;
    grad.setConstant(weight * -inv_batch);
    critics_.backward_to_actions(n, grad);
  });
  double loss = 0.0, spread = 0.0;
  for (int n = 0; n < n_critics; ++n) {
    loss += critic_losses_[n];
    spread += critic_spreads_[n];
  }
  stats.critic_loss = loss * inv_critics;
  stats.dl2_term = spread * inv_critics;
  stats.lambda = lambda;

  // Eq. 10: J(pi) = E[alpha log pi(a~|s) - mean_{n,m} theta_nm(s, a~)], and the actor's step.
  value_ = critic_values_[0];
  for (int n = 1; n < n_critics; ++n) value_ += critic_values_[n];
  stats.actor_loss = (alpha * policy_log_prob().array() - value_.array()).mean();
  actor_step(workers, alpha);
  finish_update(stats);
  return stats;
}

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
