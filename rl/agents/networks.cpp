// Actor and critic networks (see networks.h).
#include "rl/agents/networks.h"

#include <algorithm>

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

void ActorTrunk::set_input(const Matrix& obs) {
  first_.set_input(obs);
  if (gfwn_) {
    gfwn_->resize(first_.output(), gfwn_out_);
    second_.set_input(gfwn_out_);
  } else {
    second_.set_input(first_.output());
  }
}

void ActorTrunk::keep_for_backward(Rows rows) {
  if (gfwn_) gfwn_->keep_for_backward(rows);
}

void ActorTrunk::forward_rows(Rows rows) {
  first_.forward_rows(rows);
  if (gfwn_) gfwn_->forward_rows(first_.output(), gfwn_out_, rows);
  second_.forward_rows(rows);
}

const Matrix& ActorTrunk::forward(const Matrix& obs) {
  set_input(obs);
  forward_rows({0, obs.rows()});
  return forward_output();
}

void ActorTrunk::prepare_backward() {
  second_.prepare_backward(&grad_mid_);
  if (gfwn_ && (grad_gfwn_in_.rows() != grad_mid_.rows() || grad_gfwn_in_.cols() != grad_mid_.cols()))
    grad_gfwn_in_.resize(grad_mid_.rows(), grad_mid_.cols());
  first_.prepare_backward(nullptr);
}

void ActorTrunk::backward_rows(const Matrix& grad_features, Rows rows, int slot) {
  if (gfwn_) gfwn_->prefetch_for_backward(rows);
  second_.backward_rows(grad_features, &grad_mid_, true, rows, slot);
  if (gfwn_) {
    gfwn_->backward_rows(grad_mid_, &grad_gfwn_in_, true, rows, slot);
    first_.backward_rows(grad_gfwn_in_, nullptr, true, rows, slot);
  } else {
    first_.backward_rows(grad_mid_, nullptr, true, rows, slot);
  }
}

void ActorTrunk::backward(const Matrix& grad_features) {
  prepare_backward();
  backward_rows(grad_features, {0, grad_features.rows()}, 0);
}

void ActorTrunk::set_gradient_slots(int slots) {
  first_.set_gradient_slots(slots);
  if (gfwn_) gfwn_->set_gradient_slots(slots);
  second_.set_gradient_slots(slots);
}

void ActorTrunk::add_gradient_slots() {
  first_.add_gradient_slots();
  if (gfwn_) gfwn_->add_gradient_slots();
  second_.add_gradient_slots();
}

void ActorTrunk::collect(std::vector<ParamView>& out) {
  first_.collect("trunk1.", out);
  if (gfwn_) gfwn_->collect("gfwn.", out);
  second_.collect("trunk2.", out);
}

void ActorTrunk::collect_gradient_slot(int slot, std::vector<Matrix*>& out) {
  first_.collect_gradient_slot(slot, out);
  if (gfwn_) gfwn_->collect_gradient_slot(slot, out);
  second_.collect_gradient_slot(slot, out);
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

void GaussianActor::set_input(const Matrix& obs) {
  trunk_.set_input(obs);
  if (mean_.rows() != obs.rows() || mean_.cols() != mean_head_.out_features()) {
    mean_.resize(obs.rows(), mean_head_.out_features());
    log_std_.resize(obs.rows(), log_std_head_.out_features());
  }
}

void GaussianActor::forward_rows(Rows rows) {
  trunk_.forward_rows(rows);
  const Matrix& features = trunk_.forward_output();
  mean_head_.forward_rows(features, mean_, rows, false);
  log_std_head_.forward_rows(features, log_std_, rows, false);
}

void GaussianActor::forward(const Matrix& obs) {
  set_input(obs);
  forward_rows({0, obs.rows()});
}

void GaussianActor::prepare_backward() {
  trunk_.prepare_backward();
  const Matrix& features = trunk_.forward_output();
  if (grad_features_.rows() != features.rows() || grad_features_.cols() != features.cols()) {
    grad_features_.resize(features.rows(), features.cols());
    grad_part_.resize(features.rows(), features.cols());
  }
}

void GaussianActor::backward_rows(const Matrix& grad_mean, const Matrix& grad_log_std, Rows rows,
                                  int slot) {
  // The heads read the trunk's output, which is still the last forward's.
  const Matrix& features = trunk_.forward_output();
  mean_head_.backward_rows(features, grad_mean, &grad_features_, nullptr, true, rows, slot);
  log_std_head_.backward_rows(features, grad_log_std, &grad_part_, nullptr, true, rows, slot);
  grad_features_.middleRows(rows.begin, rows.size()) += grad_part_.middleRows(rows.begin, rows.size());
  trunk_.backward_rows(grad_features_, rows, slot);
}

void GaussianActor::backward(const Matrix& grad_mean, const Matrix& grad_log_std) {
  prepare_backward();
  backward_rows(grad_mean, grad_log_std, {0, grad_mean.rows()}, 0);
}

void GaussianActor::set_gradient_slots(int slots) {
  trunk_.set_gradient_slots(slots);
  mean_head_.set_gradient_slots(slots);
  log_std_head_.set_gradient_slots(slots);
}

void GaussianActor::add_gradient_slots() {
  trunk_.add_gradient_slots();
  mean_head_.add_gradient_slots();
  log_std_head_.add_gradient_slots();
}

std::vector<ParamView> GaussianActor::params() {
  std::vector<ParamView> out;
  trunk_.collect(out);
  mean_head_.collect("mu.", out);
  log_std_head_.collect("log_std.", out);
  return out;
}

std::vector<Matrix*> GaussianActor::gradient_slot(int slot) {
  std::vector<Matrix*> out;
  trunk_.collect_gradient_slot(slot, out);
  mean_head_.collect_gradient_slot(slot, out);
  log_std_head_.collect_gradient_slot(slot, out);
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
  grad_inputs_.resize(critics_.size());
}

void CriticEnsemble::fill_inputs(const Eigen::Ref<const Matrix>& obs,
                                 const Eigen::Ref<const Matrix>& actions, int slot) {
  Matrix& input = inputs_[slot];
  if (input.rows() != obs.rows() || input.cols() != obs_dim_ + act_dim_)
    input.resize(obs.rows(), obs_dim_ + act_dim_);
  input.leftCols(obs_dim_) = obs;
  input.rightCols(act_dim_) = actions;
}

void CriticEnsemble::set_inputs(const Eigen::Ref<const Matrix>& obs,
                                const Eigen::Ref<const Matrix>& actions) {
  fill_inputs(obs, actions, 0);
  for (auto& critic : critics_) critic.set_input(inputs_[0]);
}

void CriticEnsemble::forward(const Matrix& obs, const Matrix& actions) {
  set_inputs(obs, actions);
  for (int n = 0; n < size(); ++n) forward_rows(n, {0, obs.rows()});
}

void CriticEnsemble::backward(int n, const Matrix& grad_output) {
  critics_[n].backward(grad_output, nullptr, true);
}

void CriticEnsemble::backward(const std::vector<Matrix>& grad_outputs) {
  for (int n = 0; n < size(); ++n) backward(n, grad_outputs[n]);
}

void CriticEnsemble::backward_to_actions(int n, const Matrix& grad_output) {
  critics_[n].backward(grad_output, &grad_inputs_[n], false);
}

void CriticEnsemble::sum_action_gradients(Eigen::Ref<Matrix> grad_actions) const {
  sum_action_gradients(grad_actions, {0, grad_inputs_[0].rows()});
}

void CriticEnsemble::sum_action_gradients(Eigen::Ref<Matrix> grad_actions, Rows rows) const {
  // Summed in critic order, whatever the thread count or the rows.
  for (int n = 0; n < size(); ++n) {
    const auto part = grad_inputs_[n].rightCols(act_dim_).middleRows(rows.begin, rows.size());
    if (n == 0)
      grad_actions = part;
    else
      grad_actions += part;
  }
}

void CriticEnsemble::backward_to_actions(const std::vector<Matrix>& grad_outputs,
                                         Matrix& grad_actions) {
  for (int n = 0; n < size(); ++n) backward_to_actions(n, grad_outputs[n]);
  if (grad_actions.rows() != grad_inputs_[0].rows() || grad_actions.cols() != act_dim_)
    grad_actions.resize(grad_inputs_[0].rows(), act_dim_);
  sum_action_gradients(grad_actions);
}

std::pair<std::size_t, std::size_t> CriticEnsemble::parameter_range(int n) const {
  const std::size_t per_critic = 2 * critics_.front().layers().size();
  return {per_critic * static_cast<std::size_t>(n), per_critic * static_cast<std::size_t>(n + 1)};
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
