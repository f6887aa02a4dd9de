// Soft Actor-Critic with clipped double-Q (internal to rl/agents; use make_agent).
#pragma once

#include "rl/agents/soft_agent.h"

namespace fragaria::rl::agents {

class SacAgent final : public SoftAgentBase {
 public:
  SacAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
           const AgentConfig& config, std::uint64_t seed);

  UpdateStats update(const ReplayBuffer& buffer, std::int64_t env_step) override;

 private:
  double configured_target_entropy(const AgentConfig& config) const override;
  void require_same_algorithm(const AgentConfig& next) const override;

  Matrix target_;  // (batch x 1)
};

}  // namespace fragaria::rl::agents
