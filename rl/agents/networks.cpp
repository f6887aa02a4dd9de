// Actor and critic networks (see networks.h).
#include "rl/agents/networks.h"

#include <algorithm>

#include <Eigen/Core>

namespace fragaria::rl::agents {

namespace {

std::vector<int> layer_sizes(int in, int count, int units) {
  std::vector<int> sizes{in};
  for (int i = 0; i < count; ++i) sizes.push_back(units);
  return sizes;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// ActorTrunk

ActorTrunk::ActorTrunk(int obs_dim, const OffPolicyParams& common, const GfwnParams& gfwn,
                       std::mt19937_64& rng)
    : features_(common.hidden_units) {
  // The paper puts GFWN after the second hidden layer (Fig. 4).
  const int before = std::min(2, common.hidden_layers);
  first_ = nn::Mlp(layer_sizes(obs_dim, before, common.hidden_units), true, rng);
  if (gfwn.enabled)
    gfwn_ = std::make_unique<nn::Gfwn>(common.hidden_units, gfwn.groups,
                                       gfwn.effective_norm_groups(), rng);
  second_ = nn::Mlp(
      layer_sizes(first_.out_features(), common.hidden_layers - before, common.hidden_units), true,
      rng);
  features_ = second_.out_features();
}

ActorTrunk::ActorTrunk(const ActorTrunk& other)
    : features_(other.features_),
      first_(other.first_),
      second_(other.second_),
      gfwn_(other.gfwn_ ? std::make_unique<nn::Gfwn>(*other.gfwn_) : nullptr) {}

ActorTrunk& ActorTrunk::operator=(const ActorTrunk& other) {
  if (this != &other) {
    features_ = other.features_;
    first_ = other.first_;
    second_ = other.second_;
    gfwn_ = other.gfwn_ ? std::make_unique<nn::Gfwn>(*other.gfwn_) : nullptr;
  }
  return *this;
}

const Matrix& ActorTrunk::forward(const Matrix& obs) {
  const Matrix& mid = first_.forward(obs);
  if (!gfwn_) {
    output_ = &second_.forward(mid);
  } else {
    gfwn_->forward(mid, gfwn_out_);
    output_ = &second_.forward(gfwn_out_);
  }
  return *output_;
}

void ActorTrunk::backward(const Matrix& grad_features) {
  second_.backward(grad_features, &grad_mid_, true);
  if (gfwn_) {
    gfwn_->backward(grad_mid_, &grad_gfwn_in_, true);
    first_.backward(grad_gfwn_in_, nullptr, true);
  } else {
    first_.backward(grad_mid_, nullptr, true);
  }
}

void ActorTrunk::collect(std::vector<ParamView>& out) {
  first_.collect("trunk1.", out);
  if (gfwn_) gfwn_->collect("gfwn.", out);
  second_.collect("trunk2.", out);
}

void ActorTrunk::rebuild_gfwn(int groups, int norm_groups, std::mt19937_64& rng) {
  gfwn_ = std::make_unique<nn::Gfwn>(first_.out_features(), groups, norm_groups, rng);
}

std::int64_t ActorTrunk::gfwn_macs_per_sample() const {
  if (!gfwn_) return 0;
  const std::int64_t c = gfwn_->features() / gfwn_->groups();
  return 2 * gfwn_->groups() * c * c;
}

std::int64_t ActorTrunk::macs_per_sample() const {
  return first_.macs_per_sample() + second_.macs_per_sample() + gfwn_macs_per_sample();
}

// ---------------------------------------------------------------------------------------
// GaussianActor

GaussianActor::GaussianActor(int obs_dim, int act_dim, const OffPolicyParams& common,
                             const GfwnParams& gfwn, std::mt19937_64& rng)
    : trunk_(obs_dim, common, gfwn, rng),
      mean_head_(trunk_.features(), act_dim, rng),
      log_std_head_(trunk_.features(), act_dim, rng) {}

void GaussianActor::forward(const Matrix& obs) {
  const Matrix& features = trunk_.forward(obs);
  mean_head_.forward(features, mean_);
  log_std_head_.forward(features, log_std_);
}

void GaussianActor::backward(const Matrix& grad_mean, const Matrix& grad_log_std) {
  // The heads read the trunk's output, which is still the last forward's.
  const Matrix& features = trunk_.forward_output();
  mean_head_.backward(features, grad_mean, &grad_features_, true);
  log_std_head_.backward(features, grad_log_std, &grad_part_, true);
  grad_features_ += grad_part_;
  trunk_.backward(grad_features_);
}

std::vector<ParamView> GaussianActor::params() {
  std::vector<ParamView> out;
  trunk_.collect(out);
  mean_head_.collect("mu.", out);
  log_std_head_.collect("log_std.", out);
  return out;
}

std::int64_t GaussianActor::macs_per_sample() const {
  return trunk_.macs_per_sample() +
         2 * static_cast<std::int64_t>(trunk_.features()) * mean_head_.out_features();
}

// ---------------------------------------------------------------------------------------
// DeterministicActor

DeterministicActor::DeterministicActor(int obs_dim, int act_dim, const OffPolicyParams& common,
                                       const GfwnParams& gfwn, std::mt19937_64& rng)
    : trunk_(obs_dim, common, gfwn, rng), head_(trunk_.features(), act_dim, rng) {}

const Matrix& DeterministicActor::forward(const Matrix& obs) {
  head_.forward(trunk_.forward(obs), pre_);
  action_ = pre_.array().tanh();
  return action_;
}

void DeterministicActor::backward(const Matrix& grad_action) {
  grad_pre_ = grad_action.array() * (1.0f - action_.array().square());
  head_.backward(trunk_.forward_output(), grad_pre_, &grad_features_, true);
  trunk_.backward(grad_features_);
}

std::vector<ParamView> DeterministicActor::params() {
  std::vector<ParamView> out;
  trunk_.collect(out);
  head_.collect("mu.", out);
  return out;
}

std::int64_t DeterministicActor::macs_per_sample() const {
  return trunk_.macs_per_sample() +
         static_cast<std::int64_t>(trunk_.features()) * head_.out_features();
}

// ---------------------------------------------------------------------------------------
// CriticEnsemble

CriticEnsemble::CriticEnsemble(int obs_dim, int act_dim, int n_critics, int outputs,
                               const OffPolicyParams& common, std::mt19937_64& rng)
    : obs_dim_(obs_dim), act_dim_(act_dim) {
  std::vector<int> sizes =
      layer_sizes(obs_dim + act_dim, common.hidden_layers, common.hidden_units);
  sizes.push_back(outputs);
  for (int n = 0; n < n_critics; ++n) critics_.emplace_back(sizes, false, rng);
  outputs_.assign(critics_.size(), nullptr);
  grad_inputs_.resize(critics_.size());
}

void CriticEnsemble::forward(const Matrix& obs, const Matrix& actions) {
  if (input_.rows() != obs.rows() || input_.cols() != obs_dim_ + act_dim_)
    input_.resize(obs.rows(), obs_dim_ + act_dim_);
  input_.leftCols(obs_dim_) = obs;
  input_.rightCols(act_dim_) = actions;
  const int count = size(), threads = worker_threads();
  // The critics are independent: with two threads each runs on its own core (Eigen's products
  // inside an OpenMP region stay single-threaded), which scales better than splitting every
  // product. Each critic's arithmetic is the same as on one thread.
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
  for (int n = 0; n < count; ++n) outputs_[n] = &critics_[n].forward(input_);
}

int CriticEnsemble::worker_threads() const {
  return std::max(1, std::min(Eigen::nbThreads(), size()));
}

void CriticEnsemble::backward(const std::vector<Matrix>& grad_outputs) {
  const int count = size(), threads = worker_threads();
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
  for (int n = 0; n < count; ++n) critics_[n].backward(grad_outputs[n], nullptr, true);
}

void CriticEnsemble::backward_to_actions(const std::vector<Matrix>& grad_outputs,
                                         Matrix& grad_actions) {
  const int count = size(), threads = worker_threads();
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
  for (int n = 0; n < count; ++n) critics_[n].backward(grad_outputs[n], &grad_inputs_[n], false);
  // Summed in critic order, whatever the thread count.
  for (int n = 0; n < count; ++n) {
    if (n == 0)
      grad_actions = grad_inputs_[n].rightCols(act_dim_);
    else
      grad_actions += grad_inputs_[n].rightCols(act_dim_);
  }
}

std::vector<ParamView> CriticEnsemble::params() {
  std::vector<ParamView> out;
  for (std::size_t n = 0; n < critics_.size(); ++n)
    critics_[n].collect("critic" + std::to_string(n) + ".", out);
  return out;
}

std::int64_t CriticEnsemble::macs_per_sample() const {
  std::int64_t macs = 0;
  for (const auto& c : critics_) macs += c.macs_per_sample();
  return macs;
}

}  // namespace fragaria::rl::agents
