// DDPG (Lillicrap et al. 2016) in stable-baselines3's form (see ddpg.h).
#include "rl/agents/ddpg.h"

#include "rl/nn/serialize.h"

#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace fragaria::rl::agents {

namespace {

std::uint64_t split_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 11);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

template <class M>
void ensure_shape(M& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

}  // namespace

DdpgAgent::DdpgAgent(std::string variant, int obs_dim, int act_dim, const ActionBox& box,
                     const AgentConfig& config, std::uint64_t seed)
    : variant_(std::move(variant)),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      box_(box),
      config_(config),
      init_rng_(split_seed(seed, 0)),
      explore_rng_(split_seed(seed, 1)),
      actor_(obs_dim, act_dim, config.common, config.gfwn, init_rng_),
      actor_opt_(config.ddpg.learning_rate),
      critic_opt_(config.ddpg.learning_rate) {
  if (config.ddpg.noise == "none")
    noise_ = Noise::kNone;
  else if (config.ddpg.noise == "gaussian")
    noise_ = Noise::kGaussian;
  else if (config.ddpg.noise == "ou")
    noise_ = Noise::kOrnsteinUhlenbeck;
  else
    throw std::invalid_argument("ddpg.noise = \"" + config.ddpg.noise +
                                "\": expected none, gaussian or ou");
  rebind_actor();
  target_actor_ = actor_;
  target_actor_params_ = target_actor_.params();
  critics_ = CriticEnsemble(obs_dim, act_dim, 1, 1, config.common, init_rng_);
  target_critics_ = critics_;
  critic_params_ = critics_.params();
  target_params_ = target_critics_.params();
  critic_opt_.bind(critic_params_);
  grad_outputs_.assign(1, Matrix());
  noise_state_.setZero(act_dim);
}

void DdpgAgent::rebind_actor() {
  actor_params_ = actor_.params();
  actor_opt_.bind(actor_params_);
  policy_ = actor_;
  policy_params_ = policy_.params();
  policy_stale_ = true;
}

void DdpgAgent::act(std::span<const float> obs, std::span<float> action, bool deterministic) {
  if (policy_stale_) {
    nn::copy_parameters(actor_params_, policy_params_);
    policy_stale_ = false;
  }
  ensure_shape(obs1_, 1, obs_dim_);
  for (int i = 0; i < obs_dim_; ++i) obs1_(0, i) = obs[i];
  const Matrix& a = policy_.forward(obs1_);
  ensure_shape(noise1_, 1, act_dim_);
  noise1_ = a;
  if (!deterministic && noise_ != Noise::kNone) {
    // Noise is added in the normalised action space and clipped to [-1, 1] (stable-baselines3).
    const float sigma = static_cast<float>(config_.ddpg.noise_sigma);
    Matrix& sample = sample1_;
    ensure_shape(sample, 1, act_dim_);
    fill_standard_normal(sample, explore_rng_);
    if (noise_ == Noise::kGaussian) {
      noise1_ += sigma * sample;
    } else {
      const float theta = static_cast<float>(config_.ddpg.ou_theta);
      const float dt = static_cast<float>(config_.ddpg.ou_dt);
      for (int j = 0; j < act_dim_; ++j) {
        noise_state_(j) += -theta * noise_state_(j) * dt + sigma * std::sqrt(dt) * sample(0, j);
        noise1_(0, j) += noise_state_(j);
      }
    }
  }
  box_.to_env(noise1_.data(), action.data(), act_dim_);
}

void DdpgAgent::random_action(std::span<float> action) {
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  for (int j = 0; j < act_dim_; ++j)
    action[j] = box_.center(j) + uniform(explore_rng_) * box_.half_range(j);
}

UpdateStats DdpgAgent::update(const ReplayBuffer& buffer, std::int64_t) {
  UpdateStats stats;
  const int batch = config_.common.batch_size;
  const float gamma = static_cast<float>(config_.common.gamma);
  buffer.sample(batch, batch_);
  box_.normalise(batch_.actions, actions_);

  // y = r + gamma (1 - done) Q'(s', mu'(s')); critic loss mean_b (Q - y)^2.
  ensure_shape(next_actions_, batch, act_dim_);
  next_actions_ = target_actor_.forward(batch_.next_obs);
  target_critics_.forward(batch_.next_obs, next_actions_);
  ensure_shape(target_, batch, 1);
  target_ = batch_.rewards.array() +
            gamma * (1.0f - batch_.terminated.array()) * target_critics_.output(0).array();
  critics_.forward(batch_.obs, actions_);
  Matrix& grad = grad_outputs_[0];
  ensure_shape(grad, batch, 1);
  grad = critics_.output(0) - target_;
  stats.critic_loss = static_cast<double>(grad.squaredNorm()) / batch;
  grad *= 2.0f / static_cast<float>(batch);
  critics_.backward(grad_outputs_);
  critic_opt_.step();

  // Actor: maximise Q(s, mu(s)).
  ensure_shape(pi_actions_, batch, act_dim_);
  pi_actions_ = actor_.forward(batch_.obs);
  critics_.forward(batch_.obs, pi_actions_);
  stats.actor_loss = -static_cast<double>(critics_.output(0).mean());
  grad.setConstant(-1.0f / static_cast<float>(batch));
  critics_.backward_to_actions(grad_outputs_, grad_actions_);
  actor_.backward(grad_actions_);
  actor_opt_.step();
  policy_stale_ = true;

  nn::polyak_update(critic_params_, target_params_, config_.common.tau);
  nn::polyak_update(actor_params_, target_actor_params_, config_.common.tau);
  ++updates_;
  stats.finite = std::isfinite(stats.critic_loss) && std::isfinite(stats.actor_loss);
  return stats;
}

bool DdpgAgent::parameters_finite() const {
  return nn::all_finite(actor_params_) && nn::all_finite(target_actor_params_) &&
         nn::all_finite(critic_params_) && nn::all_finite(target_params_);
}

void DdpgAgent::write(nn::BinaryWriter& out) const {
  out.string("variant", variant_);
  out.i64("obs_dim", obs_dim_);
  out.i64("act_dim", act_dim_);
  out.i64("gfwn_groups", actor_.trunk().gfwn_groups());
  out.params("actor.", actor_params_);
  out.params("target_actor.", target_actor_params_);
  out.params("critic.", critic_params_);
  out.params("target.", target_params_);
  actor_opt_.save(out, "actor_opt.");
  critic_opt_.save(out, "critic_opt.");
  out.floats("noise_state", noise_state_.data(), 1, act_dim_);
  out.rng("init_rng", init_rng_);
  out.rng("explore_rng", explore_rng_);
  out.i64("updates", updates_);
}

void DdpgAgent::read(nn::BinaryReader& in) {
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
  if (groups != actor_.trunk().gfwn_groups())
    throw std::invalid_argument("agent file has GFWN groups " + std::to_string(groups) +
                                ", this agent " + std::to_string(actor_.trunk().gfwn_groups()));
  in.params("actor.", actor_params_);
  in.params("target_actor.", target_actor_params_);
  in.params("critic.", critic_params_);
  in.params("target.", target_params_);
  actor_opt_.load(in, "actor_opt.");
  critic_opt_.load(in, "critic_opt.");
  config_.ddpg.learning_rate = actor_opt_.learning_rate();
  in.floats("noise_state", noise_state_.data(), 1, act_dim_);
  in.rng("init_rng", init_rng_);
  in.rng("explore_rng", explore_rng_);
  updates_ = in.i64("updates");
  policy_stale_ = true;
}

void DdpgAgent::save(std::ostream& out) const {
  nn::BinaryWriter writer(out, "agent");
  write(writer);
  if (!out) throw std::runtime_error("writing the agent failed");
}

void DdpgAgent::load(std::istream& in) {
  // A scratch agent reads the stream first: a damaged or mismatched file leaves this one
  // untouched.
  auto scratch = make_agent(variant_, obs_dim_, act_dim_, box_.low, box_.high, config_, 0);
  nn::read_record_checked(
      in, "agent", [&](nn::BinaryReader& r) { dynamic_cast<DdpgAgent&>(*scratch).read(r); },
      [&](nn::BinaryReader& r) { read(r); });
}

void DdpgAgent::load_networks_from(const Agent& other_agent) {
  const auto* other = dynamic_cast<const DdpgAgent*>(&other_agent);
  if (other == nullptr || other->obs_dim_ != obs_dim_ || other->act_dim_ != act_dim_ ||
      other->actor_params_.size() != actor_params_.size())
    throw std::invalid_argument("cannot transfer networks from a '" +
                                std::string(other_agent.variant()) + "' agent to a '" + variant_ +
                                "' agent of other shapes");
  nn::copy_parameters(other->actor_params_, actor_params_);
  nn::copy_parameters(other->target_actor_params_, target_actor_params_);
  nn::copy_parameters(other->critic_params_, critic_params_);
  nn::copy_parameters(other->target_params_, target_params_);
  policy_stale_ = true;
}

void DdpgAgent::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("set_threads: expected 1 or more, not " +
                                               std::to_string(threads));
}

LiveEffect DdpgAgent::apply_live(const AgentConfig& config) {
  AgentConfig next = config;
  apply_variant_flags(variant_, next);
  require_unchanged("agent.batch_size", config_.common.batch_size, next.common.batch_size);
  require_unchanged("agent.gamma", config_.common.gamma, next.common.gamma);
  require_unchanged("agent.hidden_layers", config_.common.hidden_layers,
                    next.common.hidden_layers);
  require_unchanged("agent.hidden_units", config_.common.hidden_units, next.common.hidden_units);
  require_unchanged("ddpg.noise", config_.ddpg.noise, next.ddpg.noise);
  require_unchanged("ddpg.ou_theta", config_.ddpg.ou_theta, next.ddpg.ou_theta);
  require_unchanged("ddpg.ou_dt", config_.ddpg.ou_dt, next.ddpg.ou_dt);
  if (next.ddpg.learning_rate != config_.ddpg.learning_rate) {
    actor_opt_.set_learning_rate(next.ddpg.learning_rate);
    critic_opt_.set_learning_rate(next.ddpg.learning_rate);
  }
  // tau and the noise sigma are read from config_ at every update and action.
  config_ = next;
  return {};
}

std::int64_t DdpgAgent::macs_per_update() const {
  const std::int64_t batch = config_.common.batch_size;
  const std::int64_t actor = actor_.macs_per_sample(), critic = critics_.macs_per_sample();
  // Target actor and critic forward; critic forward + backward (2x); actor forward and
  // backward (2x); critic forward on the policy's actions and backward to the actions.
  return batch * (actor + critic + 3 * critic + 3 * actor + 2 * critic);
}

}  // namespace fragaria::rl::agents
