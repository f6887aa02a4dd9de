// Small continuous-control tasks for the learning tests and bench/rl/pendulum_learning:
// a 2-D point mass that must reach the origin, and Gymnasium's Pendulum-v1 reproduced exactly.
// Each task: reset(rng) -> observation; step(action) -> {observation, reward, terminated,
// truncated}.
#pragma once

#include "rl/agents/agent.h"
#include "rl/agents/replay_buffer.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace fragaria::rl::test {

struct StepResult {
  float reward = 0;
  bool terminated = false, truncated = false;
};

/// Gymnasium Pendulum-v1 (gymnasium/envs/classic_control/pendulum.py): g = 10, m = l = 1,
/// dt = 0.05, max speed 8, max torque 2, 200 steps then truncation; the reward uses the state
/// before the step; reset theta ~ U[-pi, pi], theta_dot ~ U[-1, 1].
class Pendulum {
 public:
  static constexpr int kObsDim = 3, kActDim = 1, kMaxSteps = 200;
  static Eigen::VectorXf low() { return Eigen::VectorXf::Constant(1, -2.0f); }
  static Eigen::VectorXf high() { return Eigen::VectorXf::Constant(1, 2.0f); }

  static double angle_normalize(double x) {
    // Python's ((x + pi) % (2 pi)) - pi, whose remainder has the sign of the divisor.
    const double two_pi = 2.0 * M_PI;
    double r = std::fmod(x + M_PI, two_pi);
    if (r < 0) r += two_pi;
    return r - M_PI;
  }

  std::array<float, 3> reset(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> theta(-M_PI, M_PI), speed(-1.0, 1.0);
    theta_ = theta(rng);
    theta_dot_ = speed(rng);
    steps_ = 0;
    return observation();
  }
  /// Sets the state directly (tests of the dynamics).
  void set_state(double theta, double theta_dot) {
    theta_ = theta;
    theta_dot_ = theta_dot;
    steps_ = 0;
  }
  StepResult step(const float* action, std::array<float, 3>& obs) {
    constexpr double g = 10.0, m = 1.0, l = 1.0, dt = 0.05;
    const double u = std::clamp(static_cast<double>(action[0]), -2.0, 2.0);
    const double th = angle_normalize(theta_);
    const double cost = th * th + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u;
    double new_theta_dot =
        theta_dot_ + (3.0 * g / (2.0 * l) * std::sin(theta_) + 3.0 / (m * l * l) * u) * dt;
    new_theta_dot = std::clamp(new_theta_dot, -8.0, 8.0);
    theta_ = theta_ + new_theta_dot * dt;
    theta_dot_ = new_theta_dot;
    ++steps_;
    obs = observation();
    return {static_cast<float>(-cost), false, steps_ >= kMaxSteps};
  }
  double theta() const { return theta_; }
  double theta_dot() const { return theta_dot_; }

 private:
  std::array<float, 3> observation() const {
    return {static_cast<float>(std::cos(theta_)), static_cast<float>(std::sin(theta_)),
            static_cast<float>(theta_dot_)};
  }
  double theta_ = 0, theta_dot_ = 0;
  int steps_ = 0;
};

/// A point in the plane moved by velocity commands a in [-1, 1]^2 (0.1 per step per unit),
/// starting uniformly in [-1, 1]^2; reward -|p| per step (goal at the origin); 30 steps then
/// truncation. A random policy returns about -23, a good one about -4.
class PointMass {
 public:
  static constexpr int kObsDim = 2, kActDim = 2, kMaxSteps = 30;
  static Eigen::VectorXf low() { return Eigen::VectorXf::Constant(2, -1.0f); }
  static Eigen::VectorXf high() { return Eigen::VectorXf::Constant(2, 1.0f); }

  std::array<float, 2> reset(std::mt19937_64& rng) {
    std::uniform_real_distribution<float> start(-1.0f, 1.0f);
    x_ = start(rng);
    y_ = start(rng);
    steps_ = 0;
    return {x_, y_};
  }
  StepResult step(const float* action, std::array<float, 2>& obs) {
    x_ = std::clamp(x_ + 0.1f * std::clamp(action[0], -1.0f, 1.0f), -2.0f, 2.0f);
    y_ = std::clamp(y_ + 0.1f * std::clamp(action[1], -1.0f, 1.0f), -2.0f, 2.0f);
    ++steps_;
    obs = {x_, y_};
    return {-std::sqrt(x_ * x_ + y_ * y_), false, steps_ >= kMaxSteps};
  }

 private:
  float x_ = 0, y_ = 0;
  int steps_ = 0;
};

/// Mean return of `episodes` deterministic episodes on fresh resets from `rng`.
template <class Env>
double evaluate(agents::Agent& agent, int episodes, std::mt19937_64& rng) {
  Env env;
  double total = 0.0;
  std::array<float, Env::kActDim> action{};
  for (int e = 0; e < episodes; ++e) {
    auto obs = env.reset(rng);
    for (;;) {
      agent.act(obs, action, true);
      const StepResult r = env.step(action.data(), obs);
      total += r.reward;
      if (r.terminated || r.truncated) break;
    }
  }
  return total / episodes;
}

/// stable-baselines3's off-policy loop: random actions for the first learning_starts steps,
/// then one update round every train_freq steps. Calls on_eval(step) every eval_every steps.
template <class Env, class OnEval>
void train(agents::Agent& agent, agents::ReplayBuffer& buffer, std::int64_t total_steps,
           std::uint64_t env_seed, std::int64_t eval_every, OnEval&& on_eval) {
  Env env;
  std::mt19937_64 rng(env_seed);
  auto obs = env.reset(rng);
  decltype(obs) next_obs{};
  std::array<float, Env::kActDim> action{};
  const auto& common = agent.config().common;
  for (std::int64_t t = 1; t <= total_steps; ++t) {
    if (t <= common.learning_starts)
      agent.random_action(action);
    else
      agent.act(obs, action, false);
    const StepResult r = env.step(action.data(), next_obs);
    buffer.add(obs, action, r.reward, next_obs, r.terminated);
    if (r.terminated || r.truncated) {
      obs = env.reset(rng);
      agent.on_episode_end();
    } else {
      obs = next_obs;
    }
    if (t > common.learning_starts && t % common.train_freq == 0)
      for (int g = 0; g < common.gradient_steps; ++g) agent.update(buffer, t);
    if (eval_every > 0 && t % eval_every == 0) on_eval(t);
  }
}

}  // namespace fragaria::rl::test
