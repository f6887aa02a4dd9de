// TQC, optionally with GFWN in the actor and Dynamic L2 in the critic loss (internal to
// rl/agents; build agents with make_agent).
#pragma once

#include "rl/agents/soft_agent.h"

namespace fragaria::rl::agents {

class TqcAgent final : public SoftAgentBase {
 public:
  TqcAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
           const AgentConfig& config, std::uint64_t seed);

  UpdateStats update(const ReplayBuffer& buffer, std::int64_t env_step) override;

 private:
  double configured_target_entropy(const AgentConfig& config) const override;
  void require_same_algorithm(const AgentConfig& next) const override;

  static constexpr int kTargetParts = 2;
  int kept_ = 0;                            // G = N M - d N atoms in the target
  std::vector<float> pooled_[kTargetParts];  // one sample's N M target quantiles, per part
  Matrix target_;                           // (batch x G)
};

}  // namespace fragaria::rl::agents
