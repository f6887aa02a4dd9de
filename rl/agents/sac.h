// Soft Actor-Critic with clipped double-Q (internal to rl/agents; use make_agent).
#pragma once

#include "rl/agents/soft_agent.h"

namespace fragaria::rl::agents {

class SacAgent final : public SoftAgentBase {
 public:
  SacAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
           const AgentConfig& config, std::uint64_t seed);

 private:
  void critic_update(const Batch& batch, const Matrix& actions, const Matrix& next_actions,
                     const Matrix& next_log_prob, float alpha, std::int64_t env_step,
                     UpdateStats& stats) override;
  void actor_value(Matrix& value, std::vector<Matrix>& grad_outputs) override;
  std::int64_t critic_output_count() const override { return config_.sac.n_critics; }
  double configured_target_entropy(const AgentConfig& config) const override;
  void require_same_algorithm(const AgentConfig& next) const override;

  Matrix target_;  // (batch x 1)
};

}  // namespace fragaria::rl::agents
