// Forward and backward passes of the network layers (see layers.h).
#include "rl/nn/layers.h"

#include <algorithm>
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
  // Bias first, then accumulate the product: Eigen's "=" would clear y and then add anyway,
  // so this saves one pass over y.
  y.rowwise() = bias.row(0);
  y.noalias() += x * weight.transpose();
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

// Row statistics are computed for blocks of kRowChunk rows in stack buffers, so the
// column-major inner loops stay contiguous (vectorised) and nothing is allocated.
constexpr Eigen::Index kRowChunk = 256;
// GFWN works on blocks of this many rows so that its fused passes stay in the L1 cache.
constexpr Eigen::Index kGfwnRowChunk = 128;

template <class Scalar>
void softmax_rows(const MatrixT<Scalar>& z, MatrixT<Scalar>& a) {
  using Column = Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>;
  resize_if_needed(a, z.rows(), z.cols());
  const Eigen::Index rows = z.rows(), cols = z.cols();
  alignas(64) Scalar max_buffer[kRowChunk], sum_buffer[kRowChunk];
  for (Eigen::Index r0 = 0; r0 < rows; r0 += kRowChunk) {
    const Eigen::Index n = std::min(kRowChunk, rows - r0);
    Column row_max(max_buffer, n), row_sum(sum_buffer, n);
    row_max = z.col(0).segment(r0, n);
    for (Eigen::Index c = 1; c < cols; ++c) row_max = row_max.cwiseMax(z.col(c).segment(r0, n));
    row_sum.setZero();
    for (Eigen::Index c = 0; c < cols; ++c) {
      a.col(c).segment(r0, n) = (z.col(c).segment(r0, n) - row_max).array().exp();
      row_sum += a.col(c).segment(r0, n);
    }
    row_sum = row_sum.cwiseInverse();
    for (Eigen::Index c = 0; c < cols; ++c) a.col(c).segment(r0, n).array() *= row_sum.array();
  }
}

template <class Scalar>
void softmax_rows_backward(const MatrixT<Scalar>& a, const MatrixT<Scalar>& da,
                           MatrixT<Scalar>& dz) {
  using Column = Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>;
  resize_if_needed(dz, a.rows(), a.cols());
  const Eigen::Index rows = a.rows(), cols = a.cols();
  alignas(64) Scalar dot_buffer[kRowChunk];
  for (Eigen::Index r0 = 0; r0 < rows; r0 += kRowChunk) {
    const Eigen::Index n = std::min(kRowChunk, rows - r0);
    Column dot(dot_buffer, n);
    dot.setZero();
    for (Eigen::Index c = 0; c < cols; ++c)
      dot.array() += a.col(c).segment(r0, n).array() * da.col(c).segment(r0, n).array();
    for (Eigen::Index c = 0; c < cols; ++c)
      dz.col(c).segment(r0, n) =
          a.col(c).segment(r0, n).array() * (da.col(c).segment(r0, n) - dot).array();
  }
}

// ---------------------------------------------------------------------------------------
// GroupNorm

template <class Scalar>
GroupNormT<Scalar>::GroupNormT(int channels, int groups) : groups_(groups) {
  if (groups <= 0 || channels % groups != 0)
    throw std::invalid_argument(
        "GroupNorm: groups = " + std::to_string(groups) +
        " must be positive and divide channels = " + std::to_string(channels));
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
    auto ng = normalised.middleCols(g * per_group, per_group);
    // mean, then the biased variance, both into inv_std's column to avoid temporaries.
    auto stat = inv_std.col(g);
    stat = xg.col(0);
    for (int c = 1; c < per_group; ++c) stat += xg.col(c);
    stat /= Scalar(per_group);
    for (int c = 0; c < per_group; ++c) ng.col(c) = xg.col(c) - stat;
    stat.setZero();
    for (int c = 0; c < per_group; ++c) stat.array() += ng.col(c).array().square();
    stat = (stat.array() / Scalar(per_group) + eps).rsqrt();
    for (int c = 0; c < per_group; ++c) ng.col(c).array() *= stat.array();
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
  resize_if_needed(stats_, batch, 2);
  resize_if_needed(*dx, batch, channels);
  d_normalised = dy.array().rowwise() * gamma.row(0).array();
  // dx = inv_std * (dn - mean(dn) - n * mean(dn * n)) within each (sample, group).
  for (int g = 0; g < groups_; ++g) {
    auto dn = d_normalised.middleCols(g * per_group, per_group);
    auto n = normalised.middleCols(g * per_group, per_group);
    auto mean_dn = stats_.col(0);
    auto mean_dn_n = stats_.col(1);
    mean_dn.setZero();
    mean_dn_n.setZero();
    for (int c = 0; c < per_group; ++c) {
      mean_dn += dn.col(c);
      mean_dn_n.array() += dn.col(c).array() * n.col(c).array();
    }
    mean_dn /= Scalar(per_group);
    mean_dn_n /= Scalar(per_group);
    auto dxg = dx->middleCols(g * per_group, per_group);
    for (int c = 0; c < per_group; ++c)
      dxg.col(c) = ((dn.col(c) - mean_dn).array() - n.col(c).array() * mean_dn_n.array()) *
                   inv_std.col(g).array();
  }
}

template <class Scalar>
void GroupNormT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  out.push_back({prefix + "weight", &gamma, &grad_gamma});
  out.push_back({prefix + "bias", &beta, &grad_beta});
}

// ---------------------------------------------------------------------------------------
// GFWN

template <class Scalar>
GfwnT<Scalar>::GfwnT(int features, int groups, int norm_groups, std::mt19937_64& rng)
    : features_(features), groups_(groups), norm_groups_(norm_groups) {
  if (groups <= 0 || features % groups != 0)
    throw std::invalid_argument("gfwn.groups = " + std::to_string(groups) +
                                ": expected a positive divisor of the " + std::to_string(features) +
                                " features");
  const int c = features / groups;
  if (norm_groups <= 0 || c % norm_groups != 0)
    throw std::invalid_argument("gfwn.norm_groups = " + std::to_string(norm_groups) +
                                ": expected a positive divisor of the " + std::to_string(c) +
                                " channels of a group");
  norm_weight_.setOnes(1, c);
  norm_bias_.setZero(1, c);
  grad_norm_weight_.setZero(1, c);
  grad_norm_bias_.setZero(1, c);
  // The two branches Linear(c -> c) are stored as one Linear(c -> 2c): rows 0..c-1 are
  // branch 1, rows c..2c-1 branch 2. Each is initialised as PyTorch initialises a
  // Linear(c, c) (same fan-in, same bound), and one product serves both.
  branches_ = LinearT<Scalar>(c, 2 * c, rng);
  gamma.setOnes(1, 1);
  grad_gamma.setZero(1, 1);
}

template <class Scalar>
void GfwnT<Scalar>::set_norm_groups(int norm_groups) {
  if (norm_groups <= 0 || channels() % norm_groups != 0)
    throw std::invalid_argument("gfwn.norm_groups = " + std::to_string(norm_groups) +
                                ": expected a positive divisor of the " +
                                std::to_string(channels()) + " channels of a group");
  norm_groups_ = norm_groups;
}

template <class Scalar>
int GfwnT<Scalar>::group_threads() const {
  return std::max(1, std::min(Eigen::nbThreads(), groups_));
}

template <class Scalar>
void GfwnT<Scalar>::forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) {
  const Eigen::Index batch = x.rows();
  resize_if_needed(normalised_, batch, features_);
  resize_if_needed(norm_out_, batch, features_);
  resize_if_needed(inv_std_, batch, groups_ * norm_groups_);
  resize_if_needed(weights_, batch, 2 * features_);
  resize_if_needed(y, batch, features_);
  // Groups are independent; inside the parallel region Eigen's products stay single-threaded.
  const int threads = group_threads();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int k = 0; k < groups_; ++k) forward_group(k, x, y);
}

// The row blocks of GFWN's fused passes. A full block has a size known at compile time, so
// that its per-row statistics stay in registers; the last, partial block uses the same code
// with a run-time size (and the same fixed-capacity storage, no allocation).
template <class Scalar, int N>
using RowStat = Eigen::Array<Scalar, N, 1, Eigen::ColMajor, kGfwnRowChunk, 1>;

template <class Body>
void for_row_blocks(Eigen::Index rows, Body&& body) {
  Eigen::Index r0 = 0;
  for (; r0 + kGfwnRowChunk <= rows; r0 += kGfwnRowChunk)
    body.template operator()<static_cast<int>(kGfwnRowChunk)>(r0, kGfwnRowChunk);
  if (r0 < rows) body.template operator()<Eigen::Dynamic>(r0, rows - r0);
}

template <class Scalar>
void GfwnT<Scalar>::forward_group(int k, const MatrixT<Scalar>& x, MatrixT<Scalar>& y) {
  const Eigen::Index batch = x.rows();
  const int c = channels(), per_norm = c / norm_groups_, col0 = k * c, zcol0 = 2 * k * c;
  const Scalar inv_per_norm = Scalar(1) / Scalar(per_norm);

  // GroupNorm of this group's channels.
  for_row_blocks(batch, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    for (int g = 0; g < norm_groups_; ++g) {
      const int first = col0 + g * per_norm;
      RowStat<Scalar, N> mean = rows(x, first).array();
      for (int j = 1; j < per_norm; ++j) mean += rows(x, first + j).array();
      mean *= inv_per_norm;
      RowStat<Scalar, N> var = RowStat<Scalar, N>::Zero(n);
      for (int j = 0; j < per_norm; ++j) var += (rows(x, first + j).array() - mean).square();
      const RowStat<Scalar, N> inv_std = (var * inv_per_norm + eps_).rsqrt();
      rows(inv_std_, k * norm_groups_ + g) = inv_std.matrix();
      for (int j = 0; j < per_norm; ++j) {
        const int channel = g * per_norm + j;
        const RowStat<Scalar, N> nj = (rows(x, first + j).array() - mean) * inv_std;
        rows(normalised_, first + j) = nj.matrix();
        rows(norm_out_, first + j) =
            (nj * norm_weight_(0, channel) + norm_bias_(0, channel)).matrix();
      }
    }
  });

  // Both branches in one product: z_k = n_k W^T + b.
  auto zk = weights_.middleCols(zcol0, 2 * c);  // softmaxed in place below
  zk.rowwise() = branches_.bias.row(0);
  zk.noalias() += norm_out_.middleCols(col0, c) * branches_.weight.transpose();

  // Softmax of each branch over the group's channels, then y = gamma (w1 + w2) n.
  const Scalar scale = gamma(0, 0);
  for_row_blocks(batch, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    RowStat<Scalar, N> inv_sum[2];
    for (int half = 0; half < 2; ++half) {
      const int first = zcol0 + half * c;
      RowStat<Scalar, N> row_max = rows(weights_, first).array();
      for (int j = 1; j < c; ++j) row_max = row_max.max(rows(weights_, first + j).array());
      RowStat<Scalar, N> sum = RowStat<Scalar, N>::Zero(n);
      for (int j = 0; j < c; ++j) {
        const RowStat<Scalar, N> e = (rows(weights_, first + j).array() - row_max).exp();
        rows(weights_, first + j) = e.matrix();  // in place: z_k becomes the weights
        sum += e;
      }
      inv_sum[half] = sum.inverse();
    }
    for (int j = 0; j < c; ++j) {
      const RowStat<Scalar, N> w1 = rows(weights_, zcol0 + j).array() * inv_sum[0];
      const RowStat<Scalar, N> w2 = rows(weights_, zcol0 + c + j).array() * inv_sum[1];
      rows(weights_, zcol0 + j) = w1.matrix();
      rows(weights_, zcol0 + c + j) = w2.matrix();
      rows(y, col0 + j) = (scale * (w1 + w2) * rows(norm_out_, col0 + j).array()).matrix();
    }
  });
}

template <class Scalar>
void GfwnT<Scalar>::backward(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads) {
  const Eigen::Index batch = dy.rows();
  const int c = channels();
  resize_if_needed(d_norm_out_, batch, features_);
  resize_if_needed(d_z_, batch, 2 * features_);
  if (dx != nullptr) resize_if_needed(*dx, batch, features_);
  if (param_grads) {
    grad_branch_weight_parts_.resize(groups_);
    for (auto& part : grad_branch_weight_parts_) resize_if_needed(part, 2 * c, c);
    resize_if_needed(grad_branch_bias_parts_, groups_, 2 * c);
    resize_if_needed(grad_norm_weight_parts_, groups_, c);
    resize_if_needed(grad_norm_bias_parts_, groups_, c);
    resize_if_needed(grad_gamma_parts_, groups_, 1);
  }
  const int threads = group_threads();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (int k = 0; k < groups_; ++k) backward_group(k, dy, dx, param_grads);
  if (!param_grads) return;
  // The shared parameters' gradients, summed in group order.
  branches_.grad_weight = grad_branch_weight_parts_[0];
  for (int k = 1; k < groups_; ++k) branches_.grad_weight += grad_branch_weight_parts_[k];
  branches_.grad_bias = grad_branch_bias_parts_.colwise().sum();
  grad_norm_weight_ = grad_norm_weight_parts_.colwise().sum();
  grad_norm_bias_ = grad_norm_bias_parts_.colwise().sum();
  grad_gamma(0, 0) = grad_gamma_parts_.sum();
}

template <class Scalar>
void GfwnT<Scalar>::backward_group(int k, const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx,
                                   bool param_grads) {
  const Eigen::Index batch = dy.rows();
  const int c = channels(), per_norm = c / norm_groups_, col0 = k * c, zcol0 = 2 * k * c;
  const Scalar scale = gamma(0, 0), inv_per_norm = Scalar(1) / Scalar(per_norm);

  // out = g (w1 + w2) n. dL/dg = sum(dy (w1 + w2) n); dL/dw1 = dL/dw2 = g dy n; the direct
  // part of dL/dn is g dy (w1 + w2). Then each softmax's backward: dz = w (dw - sum(dw w)).
  Scalar grad_scale = 0;
  for_row_blocks(batch, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    RowStat<Scalar, N> dot_1 = RowStat<Scalar, N>::Zero(n), dot_2 = RowStat<Scalar, N>::Zero(n);
    RowStat<Scalar, N> scale_part = RowStat<Scalar, N>::Zero(n);
    for (int j = 0; j < c; ++j) {
      const RowStat<Scalar, N> dyj = rows(dy, col0 + j).array();
      const RowStat<Scalar, N> nj = rows(norm_out_, col0 + j).array();
      const RowStat<Scalar, N> w = rows(weights_, zcol0 + j).array() +
                                   rows(weights_, zcol0 + c + j).array();
      const RowStat<Scalar, N> dw = scale * dyj * nj;
      dot_1 += dw * rows(weights_, zcol0 + j).array();
      dot_2 += dw * rows(weights_, zcol0 + c + j).array();
      rows(d_norm_out_, col0 + j) = (scale * dyj * w).matrix();
      scale_part += dyj * w * nj;
    }
    if (param_grads) grad_scale += scale_part.sum();
    for (int j = 0; j < c; ++j) {
      const RowStat<Scalar, N> dw =
          scale * rows(dy, col0 + j).array() * rows(norm_out_, col0 + j).array();
      rows(d_z_, zcol0 + j) = (rows(weights_, zcol0 + j).array() * (dw - dot_1)).matrix();
      rows(d_z_, zcol0 + c + j) = (rows(weights_, zcol0 + c + j).array() * (dw - dot_2)).matrix();
    }
  });

  // Through the branches: dW_k = dz_k^T n_k, db_k = colsum dz_k, dn_k += dz_k W.
  const auto dzk = d_z_.middleCols(zcol0, 2 * c);
  const auto nk = norm_out_.middleCols(col0, c);
  auto dnk = d_norm_out_.middleCols(col0, c);
  if (param_grads) {
    grad_gamma_parts_(k, 0) = grad_scale;
    grad_branch_weight_parts_[k].noalias() = dzk.transpose() * nk;
    grad_branch_bias_parts_.row(k) = dzk.colwise().sum();
  }
  dnk.noalias() += dzk * branches_.weight;

  if (param_grads) {
    grad_norm_weight_parts_.row(k) =
        (dnk.array() * normalised_.middleCols(col0, c).array()).colwise().sum();
    grad_norm_bias_parts_.row(k) = dnk.colwise().sum();
  }
  if (dx == nullptr) return;
  // GroupNorm backward: dx = inv_std (dn^ - mean(dn^) - n^ mean(dn^ n^)), dn^ = dn * weight,
  // within each (sample, statistic).
  for_row_blocks(batch, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    for (int g = 0; g < norm_groups_; ++g) {
      const int first = col0 + g * per_norm;
      RowStat<Scalar, N> mean_dn = RowStat<Scalar, N>::Zero(n);
      RowStat<Scalar, N> mean_dn_n = RowStat<Scalar, N>::Zero(n);
      for (int j = 0; j < per_norm; ++j) {
        const RowStat<Scalar, N> dn =
            rows(d_norm_out_, first + j).array() * norm_weight_(0, g * per_norm + j);
        mean_dn += dn;
        mean_dn_n += dn * rows(normalised_, first + j).array();
      }
      mean_dn *= inv_per_norm;
      mean_dn_n *= inv_per_norm;
      const RowStat<Scalar, N> inv_std = rows(inv_std_, k * norm_groups_ + g).array();
      for (int j = 0; j < per_norm; ++j) {
        const RowStat<Scalar, N> dn =
            rows(d_norm_out_, first + j).array() * norm_weight_(0, g * per_norm + j);
        rows(*dx, first + j) =
            ((dn - mean_dn - rows(normalised_, first + j).array() * mean_dn_n) * inv_std)
                .matrix();
      }
    }
  });
}

template <class Scalar>
void GfwnT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  out.push_back({prefix + "norm.weight", &norm_weight_, &grad_norm_weight_});
  out.push_back({prefix + "norm.bias", &norm_bias_, &grad_norm_bias_});
  branches_.collect(prefix + "branches.", out);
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
  grad_inputs_.resize(layers_.size());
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
  // One gradient buffer per layer input, so that no buffer changes shape between calls.
  const MatrixT<Scalar>* grad = &dout;
  if (relu_on_output_) {
    resize_if_needed(grad_output_, dout.rows(), dout.cols());
    grad_output_ = dout;
    relu_backward_inplace(outputs_.back(), grad_output_);
    grad = &grad_output_;
  }
  for (std::size_t j = layers_.size(); j-- > 0;) {
    const MatrixT<Scalar>& layer_input = j == 0 ? *input_ : outputs_[j - 1];
    MatrixT<Scalar>* layer_dx = j == 0 ? dx : &grad_inputs_[j];
    layers_[j].backward(layer_input, *grad, layer_dx, param_grads);
    if (j > 0) {
      relu_backward_inplace(outputs_[j - 1], grad_inputs_[j]);  // every inner layer has ReLU
      grad = &grad_inputs_[j];
    }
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

#define FRAGARIA_INSTANTIATE(S)                                           \
  template class LinearT<S>;                                              \
  template class GroupNormT<S>;                                           \
  template class GfwnT<S>;                                                \
  template class MlpT<S>;                                                 \
  template void relu_inplace<S>(MatrixT<S>&);                             \
  template void relu_backward_inplace<S>(const MatrixT<S>&, MatrixT<S>&); \
  template void softmax_rows<S>(const MatrixT<S>&, MatrixT<S>&);          \
  template void softmax_rows_backward<S>(const MatrixT<S>&, const MatrixT<S>&, MatrixT<S>&);
FRAGARIA_INSTANTIATE(float)
FRAGARIA_INSTANTIATE(double)
#undef FRAGARIA_INSTANTIATE

}  // namespace fragaria::rl::nn
