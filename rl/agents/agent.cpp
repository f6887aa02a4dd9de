// Configuration checks, the agent factory and the thread setting.
#include "rl/agents/agent.h"

#include "rl/agents/ddpg.h"
#include "rl/agents/sac.h"
#include "rl/agents/tqc.h"

#include <Eigen/Core>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fragaria::rl::agents {

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& value,
                      const std::string& expected) {
  throw std::invalid_argument(key + " = " + value + ": expected " + expected);
}

std::string str(double v) {
  std::string s = std::to_string(v);
  return s;
}

}  // namespace

void validate(const AgentConfig& c, int act_dim) {
  const auto& a = c.common;
  if (a.batch_size <= 0)
    bad("agent.batch_size", std::to_string(a.batch_size), "a positive integer");
  if (!(a.gamma > 0 && a.gamma <= 1)) bad("agent.gamma", str(a.gamma), "a number in (0, 1]");
  if (!(a.learning_rate > 0)) bad("agent.learning_rate", str(a.learning_rate), "a positive number");
  if (a.buffer_size <= 0)
    bad("agent.buffer_size", std::to_string(a.buffer_size), "a positive integer");
  if (a.learning_starts < 0)
    bad("agent.learning_starts", std::to_string(a.learning_starts), "0 or more");
  if (!(a.tau > 0 && a.tau <= 1)) bad("agent.tau", str(a.tau), "a number in (0, 1]");
  if (a.train_freq <= 0)
    bad("agent.train_freq", std::to_string(a.train_freq), "a positive integer");
  if (a.gradient_steps < 0)
    bad("agent.gradient_steps", std::to_string(a.gradient_steps), "0 or more");
  if (a.hidden_layers < 1)
    bad("agent.hidden_layers", std::to_string(a.hidden_layers), "at least 1");
  if (a.hidden_units < 1) bad("agent.hidden_units", std::to_string(a.hidden_units), "at least 1");
  const auto& t = c.tqc;
  if (t.n_critics < 1) bad("tqc.n_critics", std::to_string(t.n_critics), "at least 1");
  if (t.n_quantiles < 2) bad("tqc.n_quantiles", std::to_string(t.n_quantiles), "at least 2");
  if (t.drop_per_critic < 0 || t.drop_per_critic >= t.n_quantiles)
    bad("tqc.drop_per_critic", std::to_string(t.drop_per_critic),
        "0 <= d < n_quantiles = " + std::to_string(t.n_quantiles));
  if (!(t.initial_alpha > 0)) bad("tqc.initial_alpha", str(t.initial_alpha), "a positive number");
  if (!(t.huber_kappa > 0)) bad("tqc.huber_kappa", str(t.huber_kappa), "a positive number");
  const auto& g = c.gfwn;
  if (g.groups <= 0 || a.hidden_units % g.groups != 0)
    bad("gfwn.groups", std::to_string(g.groups),
        "a positive divisor of agent.hidden_units = " + std::to_string(a.hidden_units));
  if (g.norm_groups < 0 || (g.norm_groups > 0 && (a.hidden_units / g.groups) % g.norm_groups != 0))
    bad("gfwn.norm_groups", std::to_string(g.norm_groups),
        "0 (= groups) or a divisor of hidden_units / groups = " +
            std::to_string(a.hidden_units / g.groups));
  if (g.enabled && (a.hidden_units / g.groups) % g.effective_norm_groups() != 0)
    bad("gfwn.groups", std::to_string(g.groups),
        "K with K^2 dividing agent.hidden_units when norm_groups = 0");
  if (!(c.dl2.lambda0 >= 0)) bad("dl2.lambda0", str(c.dl2.lambda0), "0 or more");
  if (!(c.dl2.horizon_steps > 0))
    bad("dl2.horizon_steps", str(c.dl2.horizon_steps), "a positive number");
  if (c.sac.n_critics < 1) bad("sac.n_critics", std::to_string(c.sac.n_critics), "at least 1");
  if (!(c.sac.initial_alpha > 0))
    bad("sac.initial_alpha", str(c.sac.initial_alpha), "a positive number");
  if (!(c.ddpg.learning_rate > 0))
    bad("ddpg.learning_rate", str(c.ddpg.learning_rate), "a positive number");
  if (c.ddpg.noise != "none" && c.ddpg.noise != "gaussian" && c.ddpg.noise != "ou")
    bad("ddpg.noise", "\"" + c.ddpg.noise + "\"", "none, gaussian or ou");
  if (!(c.ddpg.noise_sigma >= 0)) bad("ddpg.noise_sigma", str(c.ddpg.noise_sigma), "0 or more");
  if (act_dim < 1) bad("act_dim", std::to_string(act_dim), "at least 1");
}

std::unique_ptr<Agent> make_agent(std::string_view variant, int obs_dim, int act_dim,
                                  const Eigen::VectorXf& action_low,
                                  const Eigen::VectorXf& action_high, const AgentConfig& config,
                                  std::uint64_t seed) {
  AgentConfig c = config;
  apply_variant_flags(variant, c);
  validate(c, act_dim);
  if (obs_dim < 1) bad("obs_dim", std::to_string(obs_dim), "at least 1");
  if (action_low.size() != act_dim || action_high.size() != act_dim)
    throw std::invalid_argument("action bounds have " + std::to_string(action_low.size()) +
                                " and " + std::to_string(action_high.size()) +
                                " values, expected act_dim = " + std::to_string(act_dim));
  for (int j = 0; j < act_dim; ++j)
    if (!(action_high(j) > action_low(j)) || !std::isfinite(action_low(j)) ||
        !std::isfinite(action_high(j)))
      throw std::invalid_argument("action bound " + std::to_string(j) + ": [" + str(action_low(j)) +
                                  ", " + str(action_high(j)) +
                                  "] is not a finite interval with low < high");
  const ActionBox box(action_low, action_high);
  const std::string name(variant);
  if (variant == "sac") return std::make_unique<SacAgent>(name, obs_dim, act_dim, box, c, seed);
  if (variant == "ddpg") return std::make_unique<DdpgAgent>(name, obs_dim, act_dim, box, c, seed);
  return std::make_unique<TqcAgent>(name, obs_dim, act_dim, box, c, seed);
}

namespace {
std::atomic<int> g_threads{1};
}  // namespace

void set_num_threads(int threads) {
  if (threads < 1)
    throw std::invalid_argument("threads = " + std::to_string(threads) + ": expected at least 1");
  g_threads.store(threads);
}

int num_threads() {
  return g_threads.load();
}

}  // namespace fragaria::rl::agents
