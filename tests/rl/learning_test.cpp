// Proof that the learners learn: fixed seeds, fixed step budgets, fixed return thresholds on
// a 2-D point mass and on Gymnasium's Pendulum-v1 (see control_tasks.h).
#include "tests/rl/control_tasks.h"

#include "rl/agents/agent.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace fragaria::rl::test {
namespace {

using agents::AgentConfig;

// Small networks so that the whole file runs in well under two minutes.
AgentConfig small_config(std::string_view variant, int units, int batch, double lr) {
  AgentConfig c = agents::config_for_variant(variant);
  c.common.hidden_layers = 2;
  c.common.hidden_units = units;
  c.common.batch_size = batch;
  c.common.learning_rate = lr;
  c.common.learning_starts = 200;
  c.ddpg.learning_rate = lr;
  return c;
}

template <class Env>
double learn(std::string_view variant, const AgentConfig& config, std::int64_t steps,
             std::uint64_t seed) {
  agents::set_num_threads(1);
  auto agent = agents::make_agent(variant, Env::kObsDim, Env::kActDim, Env::low(), Env::high(),
                                  config, seed);
  agents::ReplayBuffer buffer(100000, Env::kObsDim, Env::kActDim, seed + 1);
  train<Env>(*agent, buffer, steps, seed + 2, 0, [](std::int64_t) {});
  EXPECT_TRUE(agent->parameters_finite());
  std::mt19937_64 eval_rng(seed + 3);
  const double result = evaluate<Env>(*agent, 10, eval_rng);
  std::printf("%s: mean return %.2f after %lld steps\n", std::string(variant).c_str(), result,
              static_cast<long long>(steps));
  return result;
}

TEST(PendulumDynamics, MatchesGymnasiumByHand) {
  Pendulum env;
  env.set_state(M_PI / 2, 1.0);
  std::array<float, 3> obs{};
  const float u = 1.5f;
  const StepResult r = env.step(&u, obs);
  // cost = (pi/2)^2 + 0.1 * 1 + 0.001 * 2.25
  EXPECT_NEAR(r.reward, -(M_PI * M_PI / 4 + 0.1 + 0.00225), 1e-6);
  // theta_dot' = 1 + (15 sin(pi/2) + 3 * 1.5) * 0.05 = 1.975; theta' = pi/2 + 0.09875.
  EXPECT_NEAR(env.theta_dot(), 1.975, 1e-12);
  EXPECT_NEAR(env.theta(), M_PI / 2 + 1.975 * 0.05, 1e-12);
  EXPECT_NEAR(obs[0], std::cos(M_PI / 2 + 0.09875), 1e-6);
  // Speed clipped at 8; torque clipped at 2; angle normalised into [-pi, pi) for the cost.
  env.set_state(3 * M_PI, 7.9);
  const float big = 10.0f;
  const StepResult r2 = env.step(&big, obs);
  EXPECT_NEAR(r2.reward, -(M_PI * M_PI + 0.1 * 7.9 * 7.9 + 0.004), 1e-5);
  EXPECT_DOUBLE_EQ(env.theta_dot(), 8.0);
  EXPECT_NEAR(Pendulum::angle_normalize(-M_PI / 2 - 2 * M_PI), -M_PI / 2, 1e-12);
  // 200 steps, then truncation (not termination).
  std::mt19937_64 rng(1);
  env.reset(rng);
  StepResult last;
  for (int i = 0; i < 200; ++i) last = env.step(&u, obs);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
}

TEST(Learning, PointMassTqc) {
  EXPECT_GT(learn<PointMass>("tqc", small_config("tqc", 64, 64, 1e-3), 3000, 1), -6.0);
}
TEST(Learning, PointMassDrfwTqc) {
  EXPECT_GT(learn<PointMass>("drfw-tqc", small_config("drfw-tqc", 64, 64, 1e-3), 3000, 2), -6.0);
}
TEST(Learning, PointMassSac) {
  EXPECT_GT(learn<PointMass>("sac", small_config("sac", 64, 64, 1e-3), 3000, 3), -6.0);
}
TEST(Learning, PointMassDdpgWithGaussianNoise) {
  AgentConfig c = small_config("ddpg", 64, 64, 1e-3);
  c.ddpg.noise = "gaussian";
  c.ddpg.noise_sigma = 0.3;
  EXPECT_GT(learn<PointMass>("ddpg", c, 3000, 4), -6.0);
}

TEST(Learning, PendulumTqc) {
  EXPECT_GT(learn<Pendulum>("tqc", small_config("tqc", 64, 128, 1e-3), 6000, 5), -250.0);
}
TEST(Learning, PendulumDrfwTqc) {
  EXPECT_GT(learn<Pendulum>("drfw-tqc", small_config("drfw-tqc", 64, 128, 1e-3), 6000, 6), -250.0);
}
TEST(Learning, PendulumSac) {
  EXPECT_GT(learn<Pendulum>("sac", small_config("sac", 64, 128, 1e-3), 6000, 7), -250.0);
}
TEST(Learning, PendulumDdpgWithOuNoise) {
  AgentConfig c = small_config("ddpg", 64, 128, 1e-3);
  c.ddpg.noise = "ou";
  c.ddpg.noise_sigma = 0.5;
  EXPECT_GT(learn<Pendulum>("ddpg", c, 6000, 8), -250.0);
}

}  // namespace
}  // namespace fragaria::rl::test
