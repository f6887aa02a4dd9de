// DDPG as stable-baselines3 runs it (TD3 with one critic, no policy delay, no target policy
// smoothing), with optional Gaussian or Ornstein-Uhlenbeck exploration noise (internal to
// rl/agents; use make_agent).
#pragma once

#include "rl/agents/agent.h"
#include "rl/agents/networks.h"
#include "rl/agents/soft_agent.h"
#include "rl/nn/optim.h"

#include <random>
#include <string>
#include <vector>

namespace fragaria::rl::agents {

class DdpgAgent final : public Agent {
 public:
  DdpgAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
            const AgentConfig& config, std::uint64_t seed);

  std::string_view variant() const override { return variant_; }
  int obs_dim() const override { return obs_dim_; }
  int act_dim() const override { return act_dim_; }
  const AgentConfig& config() const override { return config_; }
  void act(std::span<const float> obs, std::span<float> action, bool deterministic) override;
  void random_action(std::span<float> action) override;
  void on_episode_end() override { noise_state_.setZero(); }
  UpdateStats update(const ReplayBuffer& buffer, std::int64_t env_step) override;
  std::int64_t update_count() const override { return updates_; }
  bool parameters_finite() const override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;
  void load_networks_from(const Agent& other) override;
  LiveEffect apply_live(const AgentConfig& config) override;
  void set_threads(int threads) override;
  double alpha() const override { return 0.0; }
  std::int64_t macs_per_update() const override;

 private:
  enum class Noise { kNone, kGaussian, kOrnsteinUhlenbeck };
  void write(nn::BinaryWriter& out) const;
  void read(nn::BinaryReader& in);
  void rebind_actor();

  std::string variant_;
  int obs_dim_, act_dim_;
  ActionBox box_;
  AgentConfig config_;
  Noise noise_ = Noise::kNone;
  std::mt19937_64 init_rng_, explore_rng_;

  DeterministicActor actor_, target_actor_, policy_;
  std::vector<ParamView> actor_params_, target_actor_params_, policy_params_;
  bool policy_stale_ = true;
  CriticEnsemble critics_, target_critics_;
  std::vector<ParamView> critic_params_, target_params_;
  nn::Adam actor_opt_, critic_opt_;
  std::int64_t updates_ = 0;
  Eigen::VectorXf noise_state_;

  Batch batch_;
  Matrix actions_, next_actions_, pi_actions_, target_, grad_actions_, obs1_, noise1_, sample1_;
  std::vector<Matrix> grad_outputs_;
};

}  // namespace fragaria::rl::agents
