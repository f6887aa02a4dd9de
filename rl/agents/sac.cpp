// Soft Actor-Critic (Haarnoja et al. 2018) as stable-baselines3 runs it: N Q-critics, the
// target from the minimum of the target critics, MSE loss summed over critics (with 1/2).
// The update reads top to bottom; the steps it shares with TQC are in soft_agent.cpp.
#include "rl/agents/sac.h"

namespace fragaria::rl::agents {

namespace {

// y = r + gamma (1 - done) (min_n Q'_n(s', a') - alpha log pi(a'|s')) for the rows `rows`.
void clipped_double_q_targets(const CriticEnsemble& target_critics, const Batch& batch,
                              const Eigen::Ref<const Matrix>& next_log_prob, float alpha,
                              float gamma, Rows rows, Matrix& target) {
  for (Eigen::Index b = rows.begin; b < rows.end; ++b) {
    float q = target_critics.output(0)(b, 0);
    for (int n = 1; n < target_critics.size(); ++n) q = std::min(q, target_critics.output(n)(b, 0));
    target(b, 0) = batch.rewards(b, 0) +
                   gamma * (1.0f - batch.terminated(b, 0)) * (q - alpha * next_log_prob(b, 0));
  }
}

}  // namespace

SacAgent::SacAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                   const AgentConfig& config, std::uint64_t seed)
    : SoftAgentBase(std::move(variant), obs_dim, act_dim, box, config, seed,
                    config.sac.auto_target_entropy, config.sac.target_entropy,
                    config.sac.initial_alpha) {
  init_critics(config.sac.n_critics, 1);
}

UpdateStats SacAgent::update(const ReplayBuffer& buffer, std::int64_t) {
  UpdateStats stats;
  nn::Workers& workers = begin_update();
  const int n_critics = critics_.size();
  const Eigen::Index rows = batch_rows();
  const float inv_batch = 1.0f / static_cast<float>(rows);
  sample(buffer, workers);

  // The policy's a' ~ pi(.|s') and a~ ~ pi(.|s), and the critics' Q_n(s, a).
  forward_policy_and_critics(workers);

  // The entropy coefficient's step (alpha from before it serves every loss below).
  const float alpha = entropy_step(stats);

  // The target from the target critics on (s', a').
  const float gamma = static_cast<float>(config_.common.gamma);
  if (target_.rows() != rows || target_.cols() != 1) target_.resize(rows, 1);
  target_critics_.set_inputs(batch_.next_obs, next_actions());
  // Each target critic whole on one thread (its weights stay in that core's cache); the
  // minimum over them is a few microseconds.
  workers.run(n_critics, [&](int n) { target_critics_.forward_rows(n, {0, rows}); });
  clipped_double_q_targets(target_critics_, batch_, next_log_prob(), alpha, gamma, {0, rows},
                           target_);

  // Per critic: L_n = 1/2 mean_b (Q_n - y)^2 (summed over critics), its step and its target's
  // average, then the updated critic on (s, a~).
  critics_.fill_inputs(batch_.obs, policy_actions(), 1);
  workers.run(n_critics, [&](int n) {
    Matrix& grad = grad_outputs_[n];
    if (grad.rows() != rows || grad.cols() != 1) grad.resize(rows, 1);
    grad = critics_.output(n) - target_;
    critic_losses_[n] = 0.5 * static_cast<double>(grad.squaredNorm()) / static_cast<double>(rows);
    grad *= inv_batch;
    critic_step(n);
    forward_critic_on_policy(n);
  });
  stats.critic_loss = 0.0;
  for (int n = 0; n < n_critics; ++n) stats.critic_loss += critic_losses_[n];

  // J(pi) = E[alpha log pi(a~|s) - min_n Q_n(s, a~)]: the gradient reaches the critic that is
  // the minimum (the first on ties).
  if (value_.rows() != rows || value_.cols() != 1) value_.resize(rows, 1);
  for (int n = 0; n < n_critics; ++n) grad_outputs_[n].setZero();
  for (Eigen::Index b = 0; b < rows; ++b) {
    int best = 0;
    for (int n = 1; n < n_critics; ++n)
      if (critics_.output(n)(b, 0) < critics_.output(best)(b, 0)) best = n;
    value_(b, 0) = critics_.output(best)(b, 0);
    grad_outputs_[best](b, 0) = -inv_batch;
  }
  stats.actor_loss = (alpha * policy_log_prob().array() - value_.array()).mean();
  workers.run(n_critics, [&](int n) { critics_.backward_to_actions(n, grad_outputs_[n]); });
  actor_step(workers, alpha);
  finish_update(stats);
  return stats;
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
