// The shared part of TQC and SAC (see soft_agent.h).
#include "rl/agents/soft_agent.h"

#include "rl/agents/losses.h"
#include "rl/nn/serialize.h"

#include <cmath>
#include <iterator>
#include <span>
#include <sstream>
#include <stdexcept>

namespace fragaria::rl::agents {

namespace {

// SplitMix64: derives independent generator seeds from the one agent seed.
std::uint64_t split_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

template <class M>
void ensure_shape(M& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

// Box-Muller: values i and i + 1 (if below n) of data from two 64-bit draws.
inline void box_muller(std::uint64_t draw_1, std::uint64_t draw_2, float* data, Eigen::Index i,
                       Eigen::Index n) {
  constexpr double kTwoPi = 6.283185307179586476925;
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(draw_1 >> 11) + 1.0) * kScale;  // (0, 1]
  const double u2 = static_cast<double>(draw_2 >> 11) * kScale;          // [0, 1)
  const double r = std::sqrt(-2.0 * std::log(u1));
  data[i] = static_cast<float>(r * std::cos(kTwoPi * u2));
  if (i + 1 < n) data[i + 1] = static_cast<float>(r * std::sin(kTwoPi * u2));
}

}  // namespace

void fill_standard_normal(Matrix& m, std::mt19937_64& rng) {
  const Eigen::Index n = m.size();
  for (Eigen::Index i = 0; i < n; i += 2) {
    const std::uint64_t draw_1 = rng();
    const std::uint64_t draw_2 = rng();
    box_muller(draw_1, draw_2, m.data(), i, n);
  }
}

void draw_standard_normal(Eigen::Index n, std::mt19937_64& rng, std::vector<std::uint64_t>& draws) {
  for (Eigen::Index i = 0; i < n; i += 2) {
    draws.push_back(rng());
    draws.push_back(rng());
  }
}

void standard_normal_from(const std::uint64_t* draws, Matrix& m) {
  const Eigen::Index n = m.size();
  for (Eigen::Index i = 0; i < n; i += 2, draws += 2)
    box_muller(draws[0], draws[1], m.data(), i, n);
}

ActionBox::ActionBox(const Eigen::VectorXf& low_, const Eigen::VectorXf& high_)
    : low(low_), high(high_), center((high_ + low_) / 2), half_range((high_ - low_) / 2) {}

void ActionBox::normalise(const Matrix& env_actions, Matrix& out) const {
  ensure_shape(out, env_actions.rows(), env_actions.cols());
  normalise(env_actions, out, {0, env_actions.rows()});
}

void ActionBox::normalise(const Matrix& env_actions, Matrix& out, Rows rows) const {
  for (Eigen::Index j = 0; j < env_actions.cols(); ++j)
    out.col(j).segment(rows.begin, rows.size()) =
        (env_actions.col(j).segment(rows.begin, rows.size()).array() - center(j)) / half_range(j);
}

void ActionBox::to_env(const float* normalised, float* env, int dims) const {
  for (int j = 0; j < dims; ++j) {
    const float a = std::clamp(normalised[j], -1.0f, 1.0f);
    env[j] = center(j) + a * half_range(j);
  }
}

SoftAgentBase::SoftAgentBase(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                             const AgentConfig& config, std::uint64_t seed,
                             bool auto_target_entropy, double target_entropy, double initial_alpha)
    : variant_(std::move(variant)),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      box_(box),
      config_(config),
      init_rng_(split_seed(seed, 0)),
      explore_rng_(split_seed(seed, 1)),
      update_rng_(split_seed(seed, 2)),
      threads_(num_threads()),
      actor_(obs_dim, act_dim, config.common, config.gfwn, init_rng_),
      policy_(actor_),
      actor_opt_(config.common.learning_rate),
      critic_opt_(config.common.learning_rate),
      alpha_opt_(config.common.learning_rate),
      target_entropy_(auto_target_entropy ? -static_cast<double>(act_dim) : target_entropy) {
  log_alpha_.setConstant(1, 1, static_cast<float>(std::log(initial_alpha)));
  grad_log_alpha_.setZero(1, 1);
  rebind_actor();
  alpha_opt_.bind({{"log_alpha", &log_alpha_, &grad_log_alpha_}});
}

void SoftAgentBase::rebind_actor() {
  actor_.set_gradient_slots(2);
  actor_params_ = actor_.params();
  actor_slot_gradients_ = {actor_.gradient_slot(1)};
  actor_opt_.bind(actor_params_);
  policy_ = actor_;
  policy_params_ = policy_.params();
  policy_stale_ = true;
}

void SoftAgentBase::init_critics(int n_critics, int outputs) {
  critics_ = CriticEnsemble(obs_dim_, act_dim_, n_critics, outputs, config_.common, init_rng_);
  target_critics_ = critics_;  // the targets start as copies (stable-baselines3)
  critic_params_ = critics_.params();
  target_params_ = target_critics_.params();
  critic_opt_.bind(critic_params_);
  grad_outputs_.assign(n_critics, Matrix());
  critic_losses_.assign(n_critics, 0.0);
  critic_spreads_.assign(n_critics, 0.0);
  critic_values_.assign(n_critics, Matrix());
}

void SoftAgentBase::act(std::span<const float> obs, std::span<float> action, bool deterministic) {
  if (policy_stale_) {
    nn::copy_parameters(actor_params_, policy_params_);
    policy_stale_ = false;
  }
  ensure_shape(obs1_, 1, obs_dim_);
  for (int i = 0; i < obs_dim_; ++i) obs1_(0, i) = obs[i];
  policy_.forward(obs1_);
  if (deterministic) {
    ensure_shape(action1_, 1, act_dim_);
    action1_ = policy_.mean().array().tanh();
  } else {
    ensure_shape(eps1_, 1, act_dim_);
    fill_standard_normal(eps1_, explore_rng_);
    squashed_gaussian_forward(policy_.mean(), policy_.raw_log_std(), eps1_, action1_, log_prob1_);
  }
  box_.to_env(action1_.data(), action.data(), act_dim_);
}

void SoftAgentBase::random_action(std::span<float> action) {
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  for (int j = 0; j < act_dim_; ++j) {
    const float a = uniform(explore_rng_);
    action[j] = box_.center(j) + a * box_.half_range(j);
  }
}

void SoftAgentBase::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("set_threads: expected 1 or more, not " +
                                               std::to_string(threads));
  if (threads == threads_) return;
  threads_ = threads;
  workers_.reset();  // the next update makes a team of the new size
  team_choice_ = nn::TeamChoice(threads > 1);
}

void SoftAgentBase::sample(const ReplayBuffer& buffer, nn::Workers& workers) {
  const int batch = config_.common.batch_size;
  // The draws, in order: the batch's rows (the buffer's generator), then the noise of a'
  // (for s') and of a~ (for s) from this agent's. The copying and the noise's arithmetic
  // are then two tasks: half of the rows each, and the noise of s' on one, of s on the other.
  buffer.pick(batch, picked_, batch_);
  noise_draws_.clear();
  draw_standard_normal(Eigen::Index{batch} * act_dim_, update_rng_, noise_draws_);
  const std::size_t draws_per_noise = noise_draws_.size();
  draw_standard_normal(Eigen::Index{batch} * act_dim_, update_rng_, noise_draws_);
  ensure_shape(actions_, batch, act_dim_);
  ensure_shape(stacked_obs_, 2 * batch, obs_dim_);
  ensure_shape(stacked_eps_, 2 * batch, act_dim_);
  for (Matrix& eps : eps_) ensure_shape(eps, batch, act_dim_);
  workers.run(2, [&](int part) {
    const Rows rows = nn::split_rows(batch, part, 2);
    buffer.gather(picked_, rows.begin, rows.end, batch_);
    box_.normalise(batch_.actions, actions_, rows);
    const Eigen::Index n = rows.size();
    stacked_obs_.middleRows(rows.begin, n) = batch_.next_obs.middleRows(rows.begin, n);
    stacked_obs_.middleRows(batch + rows.begin, n) = batch_.obs.middleRows(rows.begin, n);
    Matrix& eps = eps_[static_cast<std::size_t>(part)];
    standard_normal_from(noise_draws_.data() + static_cast<std::size_t>(part) * draws_per_noise,
                         eps);
    stacked_eps_.middleRows(part * batch, batch) = eps;
  });
}

void SoftAgentBase::forward_policy_and_critics(nn::Workers& workers) {
  const Eigen::Index batch = batch_rows();
  actor_.set_input(stacked_obs_);
  actor_.keep_for_backward(current_rows());  // s' (the target's rows) needs no gradient
  ensure_shape(policy_actions_, 2 * batch, act_dim_);
  ensure_shape(policy_log_prob_, 2 * batch, 1);
  critics_.set_inputs(batch_.obs, actions_);
  // The policy over 2B rows in four parts, each critic whole on one thread, so that its
  // weights stay in one core's cache (split by rows, both cores read both critics' weights
  // and the two halves took longer than the whole: docs/performance.md, "Two threads,
  // again").
  constexpr int kPolicyParts = 4;
  workers.run(kPolicyParts + critics_.size(), [&](int task) {
    if (task < kPolicyParts) {
      const Rows rows = nn::split_rows(2 * batch, task, kPolicyParts);
      actor_.forward_rows(rows);
      squashed_gaussian_forward(actor_.mean(), actor_.raw_log_std(), stacked_eps_,
                                policy_actions_, policy_log_prob_, rows);
    } else {
      critics_.forward_rows(task - kPolicyParts, {0, batch});
    }
  });
}

float SoftAgentBase::entropy_step(UpdateStats& stats) {
  const float log_alpha = log_alpha_(0, 0);
  const float alpha = std::exp(log_alpha);
  stats.alpha = alpha;
  const double mean_entropy_gap = policy_log_prob().mean() + target_entropy_;
  stats.alpha_loss = -static_cast<double>(log_alpha) * mean_entropy_gap;
  stats.entropy = -static_cast<double>(policy_log_prob().mean());
  grad_log_alpha_(0, 0) = static_cast<float>(-mean_entropy_gap);
  alpha_opt_.step();
  return alpha;
}

void SoftAgentBase::critic_step(int n) {
  critics_.backward(n, grad_outputs_[n]);
  const auto [first, last] = critics_.parameter_range(n);
  critic_opt_.step(first, last);
  const std::span<const ParamView> critic(critic_params_), target(target_params_);
  nn::polyak_update(critic.subspan(first, last - first), target.subspan(first, last - first),
                    config_.common.tau);
}

void SoftAgentBase::forward_critic_on_policy(int n) {
  critics_.use_inputs(n, 1);
  critics_.forward_rows(n, {0, batch_rows()});
}

void SoftAgentBase::actor_step(nn::Workers& workers, float alpha) {
  // J(pi) = E[alpha log pi(a~|s) - Q(s, a~)]: dJ/da~ from the critics (their output gradients
  // already carry the -1/B of the mean), dJ/dlog pi = alpha/B, then the squashing.
  const Eigen::Index batch = batch_rows();
  const Rows rows = current_rows();
  ensure_shape(grad_actions_, 2 * batch, act_dim_);
  ensure_shape(grad_log_prob_, 2 * batch, 1);
  ensure_shape(grad_mean_, 2 * batch, act_dim_);
  ensure_shape(grad_log_std_, 2 * batch, act_dim_);
  actor_.prepare_backward();
  // Over the rows of s in two parts: dJ/da~ summed over the critics, the squashing's backward
  // (from the forward's a~), then the actor's backward pass (gradient slots 0 and 1, added
  // in that order). Every step is row by row, so the parts do not depend on each other.
  const float grad_log_prob = alpha * (1.0f / static_cast<float>(batch));
  workers.run(2, [&](int part) {
    const Rows half = nn::split_rows(batch, part, 2);
    const Rows part_rows{rows.begin + half.begin, rows.begin + half.end};
    critics_.sum_action_gradients(grad_actions_.middleRows(part_rows.begin, half.size()), half);
    grad_log_prob_.middleRows(part_rows.begin, half.size()).setConstant(grad_log_prob);
    squashed_gaussian_backward(actor_.raw_log_std(), stacked_eps_, policy_actions_, grad_actions_,
                               grad_log_prob_, grad_mean_, grad_log_std_, part_rows);
    actor_.backward_rows(grad_mean_, grad_log_std_, part_rows, part);
  });
  // The optimiser's step in two halves of the parameters' elements, each adding slot 1 into
  // slot 0 chunk by chunk before stepping it (the same floats as add_gradient_slots() and
  // step() on one thread).
  actor_opt_.begin_step();
  workers.run(2, [&](int part) { actor_opt_.step_part(part, 2, actor_slot_gradients_); });
  policy_stale_ = true;
}

nn::Workers& SoftAgentBase::begin_update() {
  if (!workers_) workers_ = std::make_unique<nn::Workers>(threads_);
  nn::Workers& workers = *workers_;
  const bool team = !adaptive_threads_ || team_choice_.team();
  workers.set_helpers_active(team);
  if (!team && workers.threads() > 1) ++solo_updates_;
  update_start_ = std::chrono::steady_clock::now();
  return workers;
}

void SoftAgentBase::finish_update(UpdateStats& stats) {
  // The first update also sizes the workspaces: its time says nothing of the team's.
  if (adaptive_threads_ && updates_ > 0 && workers_ && workers_->threads() > 1)
    team_choice_.record(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - update_start_).count());
  ++updates_;
  stats.finite = std::isfinite(stats.critic_loss) && std::isfinite(stats.actor_loss) &&
                 std::isfinite(stats.alpha_loss) && std::isfinite(stats.dl2_term) &&
                 std::isfinite(static_cast<double>(log_alpha_(0, 0)));
}

bool SoftAgentBase::parameters_finite() const {
  return nn::all_finite(actor_params_) && nn::all_finite(critic_params_) &&
         nn::all_finite(target_params_) && std::isfinite(log_alpha_(0, 0));
}

double SoftAgentBase::alpha() const {
  return std::exp(static_cast<double>(log_alpha_(0, 0)));
}

void SoftAgentBase::write(nn::BinaryWriter& out) const {
  out.string("variant", variant_);
  out.i64("obs_dim", obs_dim_);
  out.i64("act_dim", act_dim_);
  out.i64("gfwn_groups", actor_.trunk().gfwn_groups());
  out.i64("gfwn_norm_groups", config_.gfwn.norm_groups);
  out.f64("dl2_lambda0", config_.dl2.lambda0);
  out.f64("dl2_horizon_steps", config_.dl2.horizon_steps);
  out.params("actor.", actor_params_);
  out.params("critic.", critic_params_);
  out.params("target.", target_params_);
  actor_opt_.save(out, "actor_opt.");
  critic_opt_.save(out, "critic_opt.");
  out.matrix("log_alpha", log_alpha_);
  alpha_opt_.save(out, "alpha_opt.");
  out.f64("target_entropy", target_entropy_);
  out.rng("init_rng", init_rng_);
  out.rng("explore_rng", explore_rng_);
  out.rng("update_rng", update_rng_);
  out.i64("updates", updates_);
}

void SoftAgentBase::read(nn::BinaryReader& in) {
  const std::string variant = in.string("variant");
  if (variant != variant_)
    throw std::invalid_argument("agent file holds variant '" + variant + "', expected '" +
                                variant_ + "'");
  const std::int64_t obs = in.i64("obs_dim"), act = in.i64("act_dim");
  if (obs != obs_dim_ || act != act_dim_)
    throw std::invalid_argument("agent file has obs_dim " + std::to_string(obs) + ", act_dim " +
                                std::to_string(act) + "; expected " + std::to_string(obs_dim_) +
                                ", " + std::to_string(act_dim_));
  const std::int64_t groups = in.i64("gfwn_groups");
  const std::int64_t norm_groups = in.i64("gfwn_norm_groups");
  if ((groups > 0) != actor_.trunk().has_gfwn())
    throw std::invalid_argument(std::string("agent file ") + (groups > 0 ? "has" : "has no") +
                                " GFWN layer, this agent " +
                                (actor_.trunk().has_gfwn() ? "has one" : "has none"));
  if (groups > 0) {
    GfwnParams stored = config_.gfwn;
    stored.groups = static_cast<int>(groups);
    stored.norm_groups = static_cast<int>(norm_groups);
    const int units = config_.common.hidden_units;
    if (!gfwn_fits(stored, units))
      throw std::invalid_argument("agent file has GFWN groups " + std::to_string(groups) +
                                  " and norm_groups " + std::to_string(norm_groups) +
                                  ", which do not fit " + std::to_string(units) + " units");
    reshape_gfwn(stored.groups, stored.effective_norm_groups());
    config_.gfwn = stored;
  }
  config_.dl2.lambda0 = in.f64("dl2_lambda0");
  config_.dl2.horizon_steps = in.f64("dl2_horizon_steps");
  in.params("actor.", actor_params_);
  in.params("critic.", critic_params_);
  in.params("target.", target_params_);
  actor_opt_.load(in, "actor_opt.");
  critic_opt_.load(in, "critic_opt.");
  in.matrix("log_alpha", log_alpha_);
  alpha_opt_.load(in, "alpha_opt.");
  config_.common.learning_rate = actor_opt_.learning_rate();
  target_entropy_ = in.f64("target_entropy");
  in.rng("init_rng", init_rng_);
  in.rng("explore_rng", explore_rng_);
  in.rng("update_rng", update_rng_);
  updates_ = in.i64("updates");
  policy_stale_ = true;
}

void SoftAgentBase::save(std::ostream& out) const {
  nn::BinaryWriter writer(out, "agent");
  write(writer);
  if (!out) throw std::runtime_error("writing the agent failed");
}

void SoftAgentBase::load(std::istream& in) {
  // A scratch agent reads the stream first: a damaged or mismatched file leaves this one
  // untouched.
  auto scratch = make_agent(variant_, obs_dim_, act_dim_, box_.low, box_.high, config_, 0);
  nn::read_record_checked(
      in, "agent", [&](nn::BinaryReader& r) { dynamic_cast<SoftAgentBase&>(*scratch).read(r); },
      [&](nn::BinaryReader& r) { read(r); });
}

void SoftAgentBase::load_networks_from(const Agent& other_agent) {
  const auto* other = dynamic_cast<const SoftAgentBase*>(&other_agent);
  if (other == nullptr || other->variant_ != variant_ || other->obs_dim_ != obs_dim_ ||
      other->act_dim_ != act_dim_)
    throw std::invalid_argument(
        "cannot transfer networks from a '" + std::string(other_agent.variant()) + "' agent (obs " +
        std::to_string(other_agent.obs_dim()) + ", act " + std::to_string(other_agent.act_dim()) +
        ") to a '" + variant_ + "' agent (obs " + std::to_string(obs_dim_) + ", act " +
        std::to_string(act_dim_) + ")");
  if (actor_.trunk().has_gfwn()) {
    reshape_gfwn(other->actor_.trunk().gfwn_groups(), other->actor_.trunk().gfwn_norm_groups());
    config_.gfwn.groups = other->config_.gfwn.groups;
    config_.gfwn.norm_groups = other->config_.gfwn.norm_groups;
  }
  auto check_and_copy = [](const std::vector<ParamView>& from, const std::vector<ParamView>& to) {
    if (from.size() != to.size())
      throw std::invalid_argument("cannot transfer networks: different layer counts");
    for (std::size_t i = 0; i < from.size(); ++i)
      if (from[i].value->rows() != to[i].value->rows() ||
          from[i].value->cols() != to[i].value->cols())
        throw std::invalid_argument("cannot transfer networks: '" + from[i].name +
                                    "' has another shape");
    nn::copy_parameters(from, to);
  };
  check_and_copy(other->actor_params_, actor_params_);
  check_and_copy(other->critic_params_, critic_params_);
  check_and_copy(other->target_params_, target_params_);
  log_alpha_ = other->log_alpha_;
  policy_stale_ = true;
}

LiveEffect SoftAgentBase::apply_live(const AgentConfig& config) {
  AgentConfig next = config;
  apply_variant_flags(variant_, next);
  const OffPolicyParams &now = config_.common, &to = next.common;
  require_unchanged("agent.batch_size", now.batch_size, to.batch_size);
  require_unchanged("agent.gamma", now.gamma, to.gamma);
  require_unchanged("agent.hidden_layers", now.hidden_layers, to.hidden_layers);
  require_unchanged("agent.hidden_units", now.hidden_units, to.hidden_units);
  require_same_algorithm(next);

  LiveEffect effect;
  if (actor_.trunk().has_gfwn()) {
    const GfwnParams& g = next.gfwn;
    const int units = to.hidden_units;
    if (!gfwn_fits(g, units))
      throw std::logic_error("apply_live: gfwn.groups = " + std::to_string(g.groups) +
                             " with gfwn.norm_groups = " + std::to_string(g.norm_groups) +
                             " does not fit agent.hidden_units = " + std::to_string(units));
    const int k_before = actor_.trunk().gfwn_groups();
    const int norm_before = actor_.trunk().gfwn_norm_groups();
    if (g.groups != k_before)
      effect.note = "GFWN layer re-initialised (K " + std::to_string(k_before) + " -> " +
                    std::to_string(g.groups) + ")";
    else if (g.effective_norm_groups() != norm_before)
      effect.note = "GFWN GroupNorm regrouped (" + std::to_string(norm_before) + " -> " +
                    std::to_string(g.effective_norm_groups()) +
                    " statistics per group), weights kept";
    reshape_gfwn(g.groups, g.effective_norm_groups());
  }
  if (to.learning_rate != now.learning_rate) {
    actor_opt_.set_learning_rate(to.learning_rate);
    critic_opt_.set_learning_rate(to.learning_rate);
    alpha_opt_.set_learning_rate(to.learning_rate);
  }
  if (configured_target_entropy(next) != configured_target_entropy(config_))
    target_entropy_ = configured_target_entropy(next);
  // tau and the DL2 schedule are read from config_ at every update.
  config_ = next;
  return effect;
}

void SoftAgentBase::reshape_gfwn(int groups, int norm_groups) {
  ActorTrunk& trunk = actor_.trunk();
  if (groups != trunk.gfwn_groups()) {
    trunk.rebuild_gfwn(groups, norm_groups, init_rng_);
    rebind_actor();
  } else if (norm_groups != trunk.gfwn_norm_groups()) {
    trunk.set_gfwn_norm_groups(norm_groups);
    policy_.trunk().set_gfwn_norm_groups(norm_groups);
  }
}

std::int64_t SoftAgentBase::macs_per_update() const {
  const std::int64_t batch = config_.common.batch_size;
  const std::int64_t actor = actor_.macs_per_sample();
  const std::int64_t critics = critics_.macs_per_sample();
  // Actor: forward on next_obs and on obs, backward with parameter gradients (2x, minus the
  // input gradient of the first layer, which is not computed). Critics: target forward,
  // forward, backward with parameter gradients (2x), forward on the policy's actions and
  // backward to the actions only (1x).
  return batch * (2 * actor + 2 * actor + critics + critics + 2 * critics + critics + critics);
}

}  // namespace fragaria::rl::agents
