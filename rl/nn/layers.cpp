// Forward and backward passes of the network layers (see layers.h).
#include "rl/nn/layers.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fragaria::rl::nn {

namespace {

template <class Scalar>
void resize_if_needed(MatrixT<Scalar>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Linear

template <class Scalar>
LinearT<Scalar>::LinearT(int in_features, int out_features, std::mt19937_64& rng) {
  // PyTorch: kaiming_uniform_(a = sqrt(5)) for W and U(-1/sqrt(fan_in), 1/sqrt(fan_in)) for
  // b; both come to the same bound 1/sqrt(fan_in).
  const double bound = 1.0 / std::sqrt(static_cast<double>(in_features));
  std::uniform_real_distribution<double> uniform(-bound, bound);
  weight.resize(out_features, in_features);
  bias.resize(1, out_features);
  for (Eigen::Index r = 0; r < weight.rows(); ++r)
    for (Eigen::Index c = 0; c < weight.cols(); ++c)
      weight(r, c) = static_cast<Scalar>(uniform(rng));
  for (Eigen::Index c = 0; c < bias.cols(); ++c) bias(0, c) = static_cast<Scalar>(uniform(rng));
  grad_weight.setZero(out_features, in_features);
  grad_bias.setZero(1, out_features);
}

template <class Scalar>
void LinearT<Scalar>::forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) const {
  resize_if_needed(y, x.rows(), weight.rows());
  y.noalias() = x * weight.transpose();
  y.rowwise() += bias.row(0);
}

template <class Scalar>
void LinearT<Scalar>::backward(const MatrixT<Scalar>& x, const MatrixT<Scalar>& dy,
                               MatrixT<Scalar>* dx, bool param_grads) {
  if (param_grads) {
    grad_weight.noalias() = dy.transpose() * x;
    grad_bias = dy.colwise().sum();
  }
  if (dx != nullptr) {
    resize_if_needed(*dx, dy.rows(), weight.cols());
    dx->noalias() = dy * weight;
  }
}

template <class Scalar>
void LinearT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  out.push_back({prefix + "weight", &weight, &grad_weight});
  out.push_back({prefix + "bias", &bias, &grad_bias});
}

// ---------------------------------------------------------------------------------------
// ReLU and softmax

template <class Scalar>
void relu_inplace(MatrixT<Scalar>& x) {
  x = x.cwiseMax(Scalar(0));
}

template <class Scalar>
void relu_backward_inplace(const MatrixT<Scalar>& relu_output, MatrixT<Scalar>& grad) {
  grad = (relu_output.array() > Scalar(0)).select(grad, Scalar(0));
}

template <class Scalar>
void softmax_rows(const MatrixT<Scalar>& z, MatrixT<Scalar>& a) {
  resize_if_needed(a, z.rows(), z.cols());
  const Eigen::Index rows = z.rows(), cols = z.cols();
  // Column-major: work column by column so every inner loop is contiguous and vectorises.
  // The row maxima and sums live in the first column of scratch space kept in `a` itself.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> row_max = z.col(0);
  for (Eigen::Index c = 1; c < cols; ++c) row_max = row_max.cwiseMax(z.col(c));
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> row_sum = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(rows);
  for (Eigen::Index c = 0; c < cols; ++c) {
    a.col(c) = (z.col(c) - row_max).array().exp();
    row_sum += a.col(c);
  }
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> inv_sum = row_sum.cwiseInverse();
  for (Eigen::Index c = 0; c < cols; ++c) a.col(c).array() *= inv_sum.array();
}

template <class Scalar>
void softmax_rows_backward(const MatrixT<Scalar>& a, const MatrixT<Scalar>& da,
                           MatrixT<Scalar>& dz) {
  resize_if_needed(dz, a.rows(), a.cols());
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> dot = (a.array() * da.array()).rowwise().sum();
  dz = a.array() * (da.array().colwise() - dot.array());
}

// ---------------------------------------------------------------------------------------
// GroupNorm

template <class Scalar>
GroupNormT<Scalar>::GroupNormT(int channels, int groups) : groups_(groups) {
  if (groups <= 0 || channels % groups != 0)
    throw std::invalid_argument("GroupNorm: groups = " + std::to_string(groups) +
                                " must be positive and divide channels = " +
                                std::to_string(channels));
  gamma.setOnes(1, channels);
  beta.setZero(1, channels);
  grad_gamma.setZero(1, channels);
  grad_beta.setZero(1, channels);
}

template <class Scalar>
void GroupNormT<Scalar>::forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) {
  const Eigen::Index batch = x.rows(), channels = x.cols();
  const int per_group = static_cast<int>(channels / groups_);
  resize_if_needed(normalised, batch, channels);
  resize_if_needed(inv_std, batch, groups_);
  resize_if_needed(y, batch, channels);
  for (int g = 0; g < groups_; ++g) {
    auto xg = x.middleCols(g * per_group, per_group);
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> mean = xg.rowwise().sum() / Scalar(per_group);
    auto ng = normalised.middleCols(g * per_group, per_group);
    ng = xg.colwise() - mean;
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> var =
        ng.array().square().rowwise().sum() / Scalar(per_group);
    inv_std.col(g) = (var.array() + eps).rsqrt();
    ng.array().colwise() *= inv_std.col(g).array();
  }
  y = (normalised.array().rowwise() * gamma.row(0).array()).rowwise() + beta.row(0).array();
}

template <class Scalar>
void GroupNormT<Scalar>::backward(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx,
                                  bool param_grads) {
  if (param_grads) {
    grad_gamma = (dy.array() * normalised.array()).colwise().sum();
    grad_beta = dy.colwise().sum();
  }
  if (dx == nullptr) return;
  const Eigen::Index batch = dy.rows(), channels = dy.cols();
  const int per_group = static_cast<int>(channels / groups_);
  resize_if_needed(d_normalised, batch, channels);
  resize_if_needed(*dx, batch, channels);
  d_normalised = dy.array().rowwise() * gamma.row(0).array();
  // dx = inv_std * (dn - mean(dn) - n * mean(dn * n)) within each (sample, group).
  for (int g = 0; g < groups_; ++g) {
    auto dn = d_normalised.middleCols(g * per_group, per_group);
    auto n = normalised.middleCols(g * per_group, per_group);
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> mean_dn = dn.rowwise().sum() / Scalar(per_group);
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> mean_dn_n =
        (dn.array() * n.array()).rowwise().sum() / Scalar(per_group);
    auto dxg = dx->middleCols(g * per_group, per_group);
    dxg = ((dn.array().colwise() - mean_dn.array()) - n.array().colwise() * mean_dn_n.array())
              .colwise() *
          inv_std.col(g).array();
  }
}

template <class Scalar>
void GroupNormT<Scalar>::collect(const std::string& prefix,
                                 std::vector<ParamViewT<Scalar>>& out) {
  out.push_back({prefix + "weight", &gamma, &grad_gamma});
  out.push_back({prefix + "bias", &beta, &grad_beta});
}

// ---------------------------------------------------------------------------------------
// GFWN

template <class Scalar>
GfwnT<Scalar>::GfwnT(int features, int groups, int norm_groups, std::mt19937_64& rng)
    : features_(features), groups_(groups) {
  if (groups <= 0 || features % groups != 0)
    throw std::invalid_argument("gfwn.groups = " + std::to_string(groups) +
                                ": expected a positive divisor of the " +
                                std::to_string(features) + " features");
  const int channels = features / groups;
  if (norm_groups <= 0 || channels % norm_groups != 0)
    throw std::invalid_argument("gfwn.norm_groups = " + std::to_string(norm_groups) +
                                ": expected a positive divisor of the " +
                                std::to_string(channels) + " channels of a group");
  norm_ = GroupNormT<Scalar>(channels, norm_groups);
  branch1_ = LinearT<Scalar>(channels, channels, rng);
  branch2_ = LinearT<Scalar>(channels, channels, rng);
  gamma.setOnes(1, 1);
  grad_gamma.setZero(1, 1);
}

template <class Scalar>
void GfwnT<Scalar>::forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) {
  const Eigen::Index batch = x.rows();
  const int c = features_ / groups_;
  resize_if_needed(stacked_, batch * groups_, c);
  for (int k = 0; k < groups_; ++k) stacked_.middleRows(k * batch, batch) = x.middleCols(k * c, c);
  norm_.forward(stacked_, n_);
  branch1_.forward(n_, z1_);
  branch2_.forward(n_, z2_);
  softmax_rows(z1_, a1_);
  softmax_rows(z2_, a2_);
  resize_if_needed(sum_a_, batch * groups_, c);
  sum_a_ = a1_ + a2_;
  resize_if_needed(y, batch, features_);
  const Scalar g = gamma(0, 0);
  for (int k = 0; k < groups_; ++k)
    y.middleCols(k * c, c) = g * (sum_a_.middleRows(k * batch, batch).array() *
                                  n_.middleRows(k * batch, batch).array());
}

template <class Scalar>
void GfwnT<Scalar>::backward(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads) {
  const Eigen::Index batch = dy.rows();
  const int c = features_ / groups_;
  resize_if_needed(d_stacked_, batch * groups_, c);
  for (int k = 0; k < groups_; ++k) d_stacked_.middleRows(k * batch, batch) = dy.middleCols(k * c, c);
  const Scalar g = gamma(0, 0);
  // out = g (a1 + a2) n: d g = sum(dy (a1 + a2) n); d a1 = d a2 = g dy n.
  if (param_grads)
    grad_gamma(0, 0) = (d_stacked_.array() * sum_a_.array() * n_.array()).sum();
  resize_if_needed(d_n_, batch * groups_, c);
  d_n_ = g * (d_stacked_.array() * sum_a_.array());
  resize_if_needed(d_a_, batch * groups_, c);
  d_a_ = g * (d_stacked_.array() * n_.array());
  softmax_rows_backward(a1_, d_a_, d_z_);
  branch1_.backward(n_, d_z_, &d_n_branch_, param_grads);
  d_n_ += d_n_branch_;
  softmax_rows_backward(a2_, d_a_, d_z_);
  branch2_.backward(n_, d_z_, &d_n_branch_, param_grads);
  d_n_ += d_n_branch_;
  norm_.backward(d_n_, dx != nullptr ? &d_x_stacked_ : nullptr, param_grads);
  if (dx == nullptr) return;
  resize_if_needed(*dx, batch, features_);
  for (int k = 0; k < groups_; ++k) dx->middleCols(k * c, c) = d_x_stacked_.middleRows(k * batch, batch);
}

template <class Scalar>
void GfwnT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  norm_.collect(prefix + "norm.", out);
  branch1_.collect(prefix + "fc1.", out);
  branch2_.collect(prefix + "fc2.", out);
  out.push_back({prefix + "gamma", &gamma, &grad_gamma});
}

// ---------------------------------------------------------------------------------------
// MLP

template <class Scalar>
MlpT<Scalar>::MlpT(const std::vector<int>& sizes, bool relu_on_output, std::mt19937_64& rng)
    : in_features_(sizes.empty() ? 0 : sizes.front()), relu_on_output_(relu_on_output) {
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i)
    layers_.emplace_back(sizes[i], sizes[i + 1], rng);
  outputs_.resize(layers_.size());
}

template <class Scalar>
int MlpT<Scalar>::out_features() const {
  return layers_.empty() ? in_features_ : layers_.back().out_features();
}

template <class Scalar>
const MatrixT<Scalar>& MlpT<Scalar>::forward(const MatrixT<Scalar>& x) {
  input_ = &x;
  if (layers_.empty()) return x;
  const MatrixT<Scalar>* current = &x;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    layers_[i].forward(*current, outputs_[i]);
    if (i + 1 < layers_.size() || relu_on_output_) relu_inplace(outputs_[i]);
    current = &outputs_[i];
  }
  return outputs_.back();
}

template <class Scalar>
void MlpT<Scalar>::backward(const MatrixT<Scalar>& dout, MatrixT<Scalar>* dx, bool param_grads) {
  if (layers_.empty()) {
    if (dx != nullptr) *dx = dout;
    return;
  }
  // Two gradient buffers used alternately, layer by layer from the output.
  MatrixT<Scalar>* grad = &grad_a_;
  MatrixT<Scalar>* next = &grad_b_;
  resize_if_needed(*grad, dout.rows(), dout.cols());
  *grad = dout;
  for (std::size_t j = layers_.size(); j-- > 0;) {
    if (j + 1 < layers_.size() || relu_on_output_) relu_backward_inplace(outputs_[j], *grad);
    const MatrixT<Scalar>& layer_input = j == 0 ? *input_ : outputs_[j - 1];
    MatrixT<Scalar>* layer_dx = j == 0 ? dx : next;
    layers_[j].backward(layer_input, *grad, layer_dx, param_grads);
    std::swap(grad, next);
  }
}

template <class Scalar>
void MlpT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  for (std::size_t i = 0; i < layers_.size(); ++i)
    layers_[i].collect(prefix + "l" + std::to_string(i) + ".", out);
}

template <class Scalar>
std::int64_t MlpT<Scalar>::macs_per_sample() const {
  std::int64_t macs = 0;
  for (const auto& layer : layers_)
    macs += static_cast<std::int64_t>(layer.in_features()) * layer.out_features();
  return macs;
}

// ---------------------------------------------------------------------------------------

#define FRAGARIA_INSTANTIATE(S)                                                          \
  template class LinearT<S>;                                                             \
  template class GroupNormT<S>;                                                          \
  template class GfwnT<S>;                                                               \
  template class MlpT<S>;                                                                \
  template void relu_inplace<S>(MatrixT<S>&);                                            \
  template void relu_backward_inplace<S>(const MatrixT<S>&, MatrixT<S>&);                \
  template void softmax_rows<S>(const MatrixT<S>&, MatrixT<S>&);                         \
  template void softmax_rows_backward<S>(const MatrixT<S>&, const MatrixT<S>&, MatrixT<S>&);
FRAGARIA_INSTANTIATE(float)
FRAGARIA_INSTANTIATE(double)
#undef FRAGARIA_INSTANTIATE

}  // namespace fragaria::rl::nn
