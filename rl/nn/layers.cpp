// Forward and backward passes of the network layers (see layers.h).
#include "rl/nn/layers.h"

#include "rl/nn/gemm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace fragaria::rl::nn {

namespace {

template <class Scalar>
void resize_if_needed(MatrixT<Scalar>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

template <class Scalar>
constexpr bool kFloat = std::is_same_v<Scalar, float>;

// A hint to fetch rows `range` of columns first..first+cols-1 of m into the L2 cache.
template <class Scalar>
void prefetch_block(const MatrixT<Scalar>& m, Rows range, int first, int cols) {
  constexpr Eigen::Index kLine = 64 / sizeof(Scalar);
  for (int j = first; j < first + cols; ++j) {
    const Scalar* column = m.data() + j * m.rows();
    for (Eigen::Index i = range.begin; i < range.end; i += kLine)
      __builtin_prefetch(column + i, 0, 2);
  }
}

}  // namespace

Rows split_rows(Eigen::Index rows, int part, int parts) {
  const Eigen::Index base = rows / parts, extra = rows % parts;
  const Eigen::Index begin = part * base + std::min<Eigen::Index>(part, extra);
  return {begin, begin + base + (part < extra ? 1 : 0)};
}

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
  transposed_.resize(1);
}

template <class Scalar>
void LinearT<Scalar>::forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) const {
  resize_if_needed(y, x.rows(), weight.rows());
  forward_rows(x, y, {0, x.rows()}, false);
}

template <class Scalar>
void LinearT<Scalar>::forward_rows(const MatrixT<Scalar>& x, MatrixT<Scalar>& y, Rows rows,
                                   bool relu) const {
  const Eigen::Index n = rows.size();
  if (n <= 0) return;
  if constexpr (kFloat<Scalar>) {
    gemm(n, weight.rows(), weight.cols(), x.data() + rows.begin, x.rows(),
         {weight.data(), weight.rows(), 1}, y.data() + rows.begin, y.rows(),
         relu ? add_bias_relu(bias.data()) : add_bias(bias.data()));
  } else {
    auto part = y.middleRows(rows.begin, n);
    part.noalias() = x.middleRows(rows.begin, n) * weight.transpose();
    part.rowwise() += bias.row(0);
    if (relu) part = part.cwiseMax(Scalar(0));
  }
}

template <class Scalar>
void LinearT<Scalar>::backward(const MatrixT<Scalar>& x, const MatrixT<Scalar>& dy,
                               MatrixT<Scalar>* dx, bool param_grads) {
  if (dx != nullptr) resize_if_needed(*dx, dy.rows(), weight.cols());
  backward_rows(x, dy, dx, nullptr, param_grads, {0, dy.rows()}, 0);
}

template <class Scalar>
void LinearT<Scalar>::backward_rows(const MatrixT<Scalar>& x, const MatrixT<Scalar>& dy,
                                    MatrixT<Scalar>* dx, const MatrixT<Scalar>* relu_input,
                                    bool param_grads, Rows rows, int slot) {
  const Eigen::Index n = rows.size(), out = weight.rows(), in = weight.cols();
  if constexpr (kFloat<Scalar>) {
    if (param_grads) {
      // dW = dy^T x over the rows, with dy^T made once (its row sums are db).
      MatrixT<Scalar>& t = transposed_[static_cast<std::size_t>(slot)];
      resize_if_needed(t, out, n);
      transpose_with_column_sums(n, out, dy.data() + rows.begin, dy.rows(), t.data(), out,
                                 slot_bias(slot).data());
      gemm(out, in, n, t.data(), out, {x.data() + rows.begin, 1, x.rows()},
           slot_weight(slot).data(), out, store());
    }
    if (dx != nullptr && n > 0)
      gemm(n, in, out, dy.data() + rows.begin, dy.rows(), {weight.data(), 1, out},
           dx->data() + rows.begin, dx->rows(),
           relu_input != nullptr ? relu_mask(relu_input->data() + rows.begin, relu_input->rows())
                                 : store());
  } else {
    const auto dy_part = dy.middleRows(rows.begin, n);
    if (param_grads) {
      slot_weight(slot).noalias() = dy_part.transpose() * x.middleRows(rows.begin, n);
      slot_bias(slot) = dy_part.colwise().sum();
    }
    if (dx != nullptr) {
      auto dx_part = dx->middleRows(rows.begin, n);
      dx_part.noalias() = dy_part * weight;
      if (relu_input != nullptr)
        dx_part = (relu_input->middleRows(rows.begin, n).array() > Scalar(0))
                      .select(dx_part, Scalar(0));
    }
  }
}

template <class Scalar>
void LinearT<Scalar>::set_gradient_slots(int slots) {
  slots_.resize(static_cast<std::size_t>(std::max(0, slots - 1)));
  for (auto& s : slots_) {
    resize_if_needed(s.weight, weight.rows(), weight.cols());
    resize_if_needed(s.bias, 1, weight.rows());
  }
  transposed_.resize(static_cast<std::size_t>(std::max(1, slots)));
}

template <class Scalar>
void LinearT<Scalar>::add_gradient_slots() {
  for (const auto& s : slots_) {
    grad_weight += s.weight;
    grad_bias += s.bias;
  }
}

template <class Scalar>
void LinearT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  out.push_back({prefix + "weight", &weight, &grad_weight});
  out.push_back({prefix + "bias", &bias, &grad_bias});
}

template <class Scalar>
void LinearT<Scalar>::collect_gradient_slot(int slot, std::vector<MatrixT<Scalar>*>& out) {
  Slot& s = slots_.at(static_cast<std::size_t>(slot - 1));
  out.push_back(&s.weight);
  out.push_back(&s.bias);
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
  set_gradient_slots(1);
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
void GfwnT<Scalar>::resize(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) {
  const Eigen::Index batch = x.rows();
  resize_if_needed(norm_out_, batch, channels());
  resize_if_needed(means_, batch, groups_ * norm_groups_);
  resize_if_needed(inv_std_, batch, groups_ * norm_groups_);
  resize_if_needed(weights_, batch, 2 * features_);
  resize_if_needed(y, batch, features_);
  input_ = &x;
  kept_ = {0, batch};
}

template <class Scalar>
void GfwnT<Scalar>::keep_for_backward(Rows rows) {
  if (rows.begin < 0 || rows.end < rows.begin || rows.end > weights_.rows())
    throw std::invalid_argument("GFWN: rows " + std::to_string(rows.begin) + ".." +
                                std::to_string(rows.end) + " to keep are not within the batch of " +
                                std::to_string(weights_.rows()));
  kept_ = rows;
}

template <class Scalar>
void GfwnT<Scalar>::forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) {
  resize(x, y);
  forward_rows(x, y, {0, x.rows()});
}

template <class Scalar>
void GfwnT<Scalar>::forward_rows(const MatrixT<Scalar>& x, MatrixT<Scalar>& y, Rows range) {
  // The range's rows before, inside and after the kept ones.
  const Eigen::Index cut_1 = std::clamp(kept_.begin, range.begin, range.end);
  const Eigen::Index cut_2 = std::clamp(kept_.end, cut_1, range.end);
  for (int k = 0; k < groups_; ++k) {
    forward_group(k, x, y, {range.begin, cut_1}, false);
    forward_group(k, x, y, {cut_1, cut_2}, true);
    forward_group(k, x, y, {cut_2, range.end}, false);
  }
}

// The row blocks of GFWN's fused passes. A full block has a size known at compile time, so
// that its per-row statistics stay in registers; the last, partial block uses the same code
// with a run-time size (and the same fixed-capacity storage, no allocation).
template <class Scalar, int N>
using RowStat = Eigen::Array<Scalar, N, 1, Eigen::ColMajor, kGfwnRowChunk, 1>;

template <class Body>
void for_row_blocks(Rows range, Body&& body) {
  Eigen::Index r0 = range.begin;
  for (; r0 + kGfwnRowChunk <= range.end; r0 += kGfwnRowChunk)
    body.template operator()<static_cast<int>(kGfwnRowChunk)>(r0, kGfwnRowChunk);
  if (r0 < range.end) body.template operator()<Eigen::Dynamic>(r0, range.end - r0);
}

// GroupNorm's output for one channel of a row block: n = (x - mean) inv_std, and the
// affine n w + b. One function for the forward pass and for backward's recomputation, so
// that both give the same floats.
template <class Array, class Scalar>
Array group_norm_affine(const Array& normalised, Scalar weight, Scalar bias) {
  return normalised * weight + bias;
}

template <class Scalar>
void GfwnT<Scalar>::forward_group(int k, const MatrixT<Scalar>& x, MatrixT<Scalar>& y,
                                  Rows range, bool keep) {
  if (range.size() <= 0) return;
  // col0: the group's columns of x and y; zcol0: where its branch outputs and softmaxes go
  // (group 0's place for rows not kept, whose statistics are not stored). GroupNorm's output
  // goes to norm_out_ (batch x c), shared by the groups: backward computes it again from x.
  const int c = channels(), per_norm = c / norm_groups_, col0 = k * c;
  const int zcol0 = 2 * (keep ? k : 0) * c;
  const Scalar inv_per_norm = Scalar(1) / Scalar(per_norm);

  // GroupNorm of this group's channels.
  for_row_blocks(range, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    for (int g = 0; g < norm_groups_; ++g) {
      const int first = col0 + g * per_norm;
      RowStat<Scalar, N> mean = rows(x, first).array();
      for (int j = 1; j < per_norm; ++j) mean += rows(x, first + j).array();
      mean *= inv_per_norm;
      RowStat<Scalar, N> var = RowStat<Scalar, N>::Zero(n);
      for (int j = 0; j < per_norm; ++j) var += (rows(x, first + j).array() - mean).square();
      const RowStat<Scalar, N> inv_std = (var * inv_per_norm + eps_).rsqrt();
      if (keep) {
        rows(means_, k * norm_groups_ + g) = mean.matrix();
        rows(inv_std_, k * norm_groups_ + g) = inv_std.matrix();
      }
      for (int j = 0; j < per_norm; ++j) {
        const int channel = g * per_norm + j;
        const RowStat<Scalar, N> nj = (rows(x, first + j).array() - mean) * inv_std;
        rows(norm_out_, channel) =
            group_norm_affine(nj, norm_weight_(0, channel), norm_bias_(0, channel)).matrix();
      }
    }
  });

  // Both branches in one product: z_k = n_k W^T + b (softmaxed in place below).
  const Eigen::Index batch = x.rows(), n = range.size();
  if constexpr (kFloat<Scalar>) {
    gemm(n, 2 * c, c, norm_out_.data() + range.begin, batch, {branches_.weight.data(), 2 * c, 1},
         weights_.data() + range.begin + zcol0 * batch, batch, add_bias(branches_.bias.data()));
  } else {
    auto zk = weights_.block(range.begin, zcol0, n, 2 * c);
    zk.rowwise() = branches_.bias.row(0);
    zk.noalias() += norm_out_.block(range.begin, 0, n, c) * branches_.weight.transpose();
  }

  // Softmax of each branch over the group's channels, then y = gamma (w1 + w2) n.
  const Scalar scale = gamma(0, 0);
  for_row_blocks(range, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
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
      if (keep) {
        rows(weights_, zcol0 + j) = w1.matrix();
        rows(weights_, zcol0 + c + j) = w2.matrix();
      }
      rows(y, col0 + j) = (scale * (w1 + w2) * rows(norm_out_, j).array()).matrix();
    }
  });
}

template <class Scalar>
void GfwnT<Scalar>::set_gradient_slots(int slots) {
  const int c = channels();
  slots_.resize(static_cast<std::size_t>(std::max(1, slots)));
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    resize_if_needed(s.branch_bias_parts, 2 * c, groups_);
    resize_if_needed(s.norm_weight_parts, c, groups_);
    resize_if_needed(s.norm_bias_parts, c, groups_);
    resize_if_needed(s.gamma_parts, groups_, 1);
    if (i == 0) continue;
    resize_if_needed(s.norm_weight, 1, c);
    resize_if_needed(s.norm_bias, 1, c);
    resize_if_needed(s.branch_weight, 2 * c, c);
    resize_if_needed(s.branch_bias, 1, 2 * c);
    resize_if_needed(s.gamma, 1, 1);
  }
}

template <class Scalar>
void GfwnT<Scalar>::add_gradient_slots() {
  for (std::size_t i = 1; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    grad_norm_weight_ += s.norm_weight;
    grad_norm_bias_ += s.norm_bias;
    branches_.grad_weight += s.branch_weight;
    branches_.grad_bias += s.branch_bias;
    grad_gamma += s.gamma;
  }
}

template <class Scalar>
void GfwnT<Scalar>::backward(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads) {
  if (dx != nullptr) resize_if_needed(*dx, dy.rows(), features_);
  if (slots_.empty()) set_gradient_slots(1);
  backward_rows(dy, dx, param_grads, {0, dy.rows()}, 0);
}

template <class Scalar>
void GfwnT<Scalar>::prefetch_group(int k, const MatrixT<Scalar>* dy, Rows rows) const {
  if (input_ == nullptr || rows.begin < kept_.begin || rows.end > kept_.end) return;
  const int c = channels();
  prefetch_block(weights_, rows, 2 * k * c, 2 * c);
  prefetch_block(*input_, rows, k * c, c);
  if (dy != nullptr) prefetch_block(*dy, rows, k * c, c);
}

template <class Scalar>
void GfwnT<Scalar>::backward_rows(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx,
                                  bool param_grads, Rows range, int slot) {
  if (range.size() > 0 && (range.begin < kept_.begin || range.end > kept_.end))
    throw std::logic_error("GFWN: backward over rows " + std::to_string(range.begin) + ".." +
                           std::to_string(range.end) + ", but only rows " +
                           std::to_string(kept_.begin) + ".." + std::to_string(kept_.end) +
                           " were kept");
  for (int k = 0; k < groups_; ++k) {
    // What the next group reads first (its softmaxes, dy and x), written long before this
    // backward, is fetched into the L2 cache while this group's products run.
    if (k + 1 < groups_) prefetch_group(k + 1, &dy, range);
    backward_group(k, dy, dx, param_grads, range, slot);
  }
  if (!param_grads) return;
  // The shared parameters' gradients of these rows, summed in group order (the branches'
  // weight gradient is summed by its products).
  Slot& s = slots_[static_cast<std::size_t>(slot)];
  MatrixT<Scalar>& b = slot == 0 ? branches_.grad_bias : s.branch_bias;
  MatrixT<Scalar>& nw = slot == 0 ? grad_norm_weight_ : s.norm_weight;
  MatrixT<Scalar>& nb = slot == 0 ? grad_norm_bias_ : s.norm_bias;
  MatrixT<Scalar>& g = slot == 0 ? grad_gamma : s.gamma;
  b = s.branch_bias_parts.col(0).transpose();
  nw = s.norm_weight_parts.col(0).transpose();
  nb = s.norm_bias_parts.col(0).transpose();
  g(0, 0) = s.gamma_parts(0, 0);
  for (int k = 1; k < groups_; ++k) {
    b += s.branch_bias_parts.col(k).transpose();
    nw += s.norm_weight_parts.col(k).transpose();
    nb += s.norm_bias_parts.col(k).transpose();
    g(0, 0) += s.gamma_parts(k, 0);
  }
}

template <class Scalar>
void GfwnT<Scalar>::backward_group(int k, const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx,
                                   bool param_grads, Rows range, int slot) {
  const Eigen::Index n = range.size();
  const int c = channels(), per_norm = c / norm_groups_, col0 = k * c, zcol0 = 2 * k * c;
  const Scalar scale = gamma(0, 0), inv_per_norm = Scalar(1) / Scalar(per_norm);
  const MatrixT<Scalar>& x = *input_;
  Slot& s = slots_[static_cast<std::size_t>(slot)];
  // The slot's scratch holds this group's rows of the range (row 0 = range.begin), the same
  // for every group, so that it stays in the cache.
  resize_if_needed(s.normalised, n, c);
  resize_if_needed(s.norm_out, n, c);
  resize_if_needed(s.d_norm_out, n, c);
  resize_if_needed(s.d_z, n, 2 * c);

  // GroupNorm's output again, from x and the forward's statistics (the same floats).
  for_row_blocks(range, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    auto local = [&](auto& m, int col) {
      return m.col(col).template segment<N>(r0 - range.begin, n);
    };
    for (int g = 0; g < norm_groups_; ++g) {
      const RowStat<Scalar, N> mean = rows(means_, k * norm_groups_ + g).array();
      const RowStat<Scalar, N> inv_std = rows(inv_std_, k * norm_groups_ + g).array();
      for (int j = 0; j < per_norm; ++j) {
        const int channel = g * per_norm + j;
        const RowStat<Scalar, N> nj = (rows(x, col0 + channel).array() - mean) * inv_std;
        local(s.normalised, channel) = nj.matrix();
        local(s.norm_out, channel) =
            group_norm_affine(nj, norm_weight_(0, channel), norm_bias_(0, channel)).matrix();
      }
    }
  });

  // out = g (w1 + w2) n. dL/dg = sum(dy (w1 + w2) n); dL/dw1 = dL/dw2 = g dy n; the direct
  // part of dL/dn is g dy (w1 + w2). Then each softmax's backward: dz = w (dw - sum(dw w)).
  Scalar grad_scale = 0;
  for_row_blocks(range, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    auto local = [&](auto& m, int col) {
      return m.col(col).template segment<N>(r0 - range.begin, n);
    };
    RowStat<Scalar, N> dot_1 = RowStat<Scalar, N>::Zero(n), dot_2 = RowStat<Scalar, N>::Zero(n);
    RowStat<Scalar, N> scale_part = RowStat<Scalar, N>::Zero(n);
    for (int j = 0; j < c; ++j) {
      const RowStat<Scalar, N> dyj = rows(dy, col0 + j).array();
      const RowStat<Scalar, N> nj = local(s.norm_out, j).array();
      const RowStat<Scalar, N> w = rows(weights_, zcol0 + j).array() +
                                   rows(weights_, zcol0 + c + j).array();
      const RowStat<Scalar, N> dw = scale * dyj * nj;
      dot_1 += dw * rows(weights_, zcol0 + j).array();
      dot_2 += dw * rows(weights_, zcol0 + c + j).array();
      local(s.d_norm_out, j) = (scale * dyj * w).matrix();
      scale_part += dyj * w * nj;
    }
    if (param_grads) grad_scale += scale_part.sum();
    for (int j = 0; j < c; ++j) {
      const RowStat<Scalar, N> dw = scale * rows(dy, col0 + j).array() * local(s.norm_out, j).array();
      local(s.d_z, j) = (rows(weights_, zcol0 + j).array() * (dw - dot_1)).matrix();
      local(s.d_z, c + j) = (rows(weights_, zcol0 + c + j).array() * (dw - dot_2)).matrix();
    }
  });

  // Through the branches: dW_k = dz_k^T n_k, db_k = colsum dz_k, dn_k += dz_k W. dW is the
  // sum over the groups in group order: dW_0, then dW + dW_k.
  auto dnk = s.d_norm_out.block(0, 0, n, c);
  MatrixT<Scalar>& grad_weight = slot == 0 ? branches_.grad_weight : s.branch_weight;
  if (param_grads) s.gamma_parts(k, 0) = grad_scale;
  if constexpr (kFloat<Scalar>) {
    if (param_grads) {
      resize_if_needed(s.dz_transposed, 2 * c, n);
      transpose_with_column_sums(n, 2 * c, s.d_z.data(), n, s.dz_transposed.data(), 2 * c,
                                 s.branch_bias_parts.col(k).data());
      gemm(2 * c, c, n, s.dz_transposed.data(), 2 * c, {s.norm_out.data(), 1, n},
           grad_weight.data(), 2 * c, k == 0 ? store() : accumulate());
    }
    if (n > 0)
      gemm(n, c, 2 * c, s.d_z.data(), n, {branches_.weight.data(), 1, 2 * c}, s.d_norm_out.data(),
           n, accumulate());
  } else {
    const auto dzk = s.d_z.block(0, 0, n, 2 * c);
    if (param_grads) {
      if (k == 0)
        grad_weight.noalias() = dzk.transpose() * s.norm_out.block(0, 0, n, c);
      else
        grad_weight.noalias() += dzk.transpose() * s.norm_out.block(0, 0, n, c);
      s.branch_bias_parts.col(k) = dzk.colwise().sum().transpose();
    }
    dnk.noalias() += dzk * branches_.weight;
  }

  if (param_grads) {
    s.norm_weight_parts.col(k) =
        (dnk.array() * s.normalised.block(0, 0, n, c).array()).colwise().sum().transpose();
    s.norm_bias_parts.col(k) = dnk.colwise().sum().transpose();
  }
  if (dx == nullptr) return;
  // GroupNorm backward: dx = inv_std (dn^ - mean(dn^) - n^ mean(dn^ n^)), dn^ = dn * weight,
  // within each (sample, statistic).
  for_row_blocks(range, [&]<int N>(Eigen::Index r0, Eigen::Index n) {
    auto rows = [&](auto& m, int col) { return m.col(col).template segment<N>(r0, n); };
    auto local = [&](auto& m, int col) {
      return m.col(col).template segment<N>(r0 - range.begin, n);
    };
    for (int g = 0; g < norm_groups_; ++g) {
      const int first = g * per_norm;
      RowStat<Scalar, N> mean_dn = RowStat<Scalar, N>::Zero(n);
      RowStat<Scalar, N> mean_dn_n = RowStat<Scalar, N>::Zero(n);
      for (int j = 0; j < per_norm; ++j) {
        const RowStat<Scalar, N> dn = local(s.d_norm_out, first + j).array() * norm_weight_(0, first + j);
        mean_dn += dn;
        mean_dn_n += dn * local(s.normalised, first + j).array();
      }
      mean_dn *= inv_per_norm;
      mean_dn_n *= inv_per_norm;
      const RowStat<Scalar, N> inv_std = rows(inv_std_, k * norm_groups_ + g).array();
      for (int j = 0; j < per_norm; ++j) {
        const RowStat<Scalar, N> dn = local(s.d_norm_out, first + j).array() * norm_weight_(0, first + j);
        rows(*dx, col0 + first + j) =
            ((dn - mean_dn - local(s.normalised, first + j).array() * mean_dn_n) * inv_std)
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

template <class Scalar>
void GfwnT<Scalar>::collect_gradient_slot(int slot, std::vector<MatrixT<Scalar>*>& out) {
  Slot& s = slots_.at(static_cast<std::size_t>(slot));
  out.insert(out.end(), {&s.norm_weight, &s.norm_bias, &s.branch_weight, &s.branch_bias, &s.gamma});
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
void MlpT<Scalar>::set_input(const MatrixT<Scalar>& x) {
  input_ = &x;
  for (std::size_t i = 0; i < layers_.size(); ++i)
    resize_if_needed(outputs_[i], x.rows(), layers_[i].out_features());
}

template <class Scalar>
void MlpT<Scalar>::forward_rows(Rows rows) {
  const MatrixT<Scalar>* current = input_;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    layers_[i].forward_rows(*current, outputs_[i], rows, i + 1 < layers_.size() || relu_on_output_);
    current = &outputs_[i];
  }
}

template <class Scalar>
const MatrixT<Scalar>& MlpT<Scalar>::output() const {
  return layers_.empty() ? *input_ : outputs_.back();
}

template <class Scalar>
const MatrixT<Scalar>& MlpT<Scalar>::forward(const MatrixT<Scalar>& x) {
  set_input(x);
  forward_rows({0, x.rows()});
  return output();
}

template <class Scalar>
void MlpT<Scalar>::prepare_backward(MatrixT<Scalar>* dx) {
  const Eigen::Index batch = input_->rows();
  for (std::size_t j = 1; j < layers_.size(); ++j)
    resize_if_needed(grad_inputs_[j], batch, layers_[j].in_features());
  if (relu_on_output_) resize_if_needed(grad_output_, batch, out_features());
  if (dx != nullptr) resize_if_needed(*dx, batch, in_features_);
}

template <class Scalar>
void MlpT<Scalar>::backward(const MatrixT<Scalar>& dout, MatrixT<Scalar>* dx, bool param_grads) {
  prepare_backward(dx);
  backward_rows(dout, dx, param_grads, {0, dout.rows()}, 0);
}

template <class Scalar>
void MlpT<Scalar>::backward_rows(const MatrixT<Scalar>& dout, MatrixT<Scalar>* dx,
                                 bool param_grads, Rows rows, int slot) {
  const Eigen::Index n = rows.size();
  if (layers_.empty()) {
    if (dx != nullptr) dx->middleRows(rows.begin, n) = dout.middleRows(rows.begin, n);
    return;
  }
  const MatrixT<Scalar>* grad = &dout;
  if (relu_on_output_) {
    grad_output_.middleRows(rows.begin, n) =
        (outputs_.back().middleRows(rows.begin, n).array() > Scalar(0))
            .select(dout.middleRows(rows.begin, n), Scalar(0));
    grad = &grad_output_;
  }
  // Each inner layer's input went through a ReLU: its mask is applied as dL/dx is computed.
  for (std::size_t j = layers_.size(); j-- > 0;) {
    const MatrixT<Scalar>& layer_input = j == 0 ? *input_ : outputs_[j - 1];
    MatrixT<Scalar>* layer_dx = j == 0 ? dx : &grad_inputs_[j];
    layers_[j].backward_rows(layer_input, *grad, layer_dx, j == 0 ? nullptr : &layer_input,
                             param_grads, rows, slot);
    if (j > 0) grad = &grad_inputs_[j];
  }
}

template <class Scalar>
void MlpT<Scalar>::set_gradient_slots(int slots) {
  for (auto& layer : layers_) layer.set_gradient_slots(slots);
}

template <class Scalar>
void MlpT<Scalar>::add_gradient_slots() {
  for (auto& layer : layers_) layer.add_gradient_slots();
}

template <class Scalar>
void MlpT<Scalar>::collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out) {
  for (std::size_t i = 0; i < layers_.size(); ++i)
    layers_[i].collect(prefix + "l" + std::to_string(i) + ".", out);
}

template <class Scalar>
void MlpT<Scalar>::collect_gradient_slot(int slot, std::vector<MatrixT<Scalar>*>& out) {
  for (auto& layer : layers_) layer.collect_gradient_slot(slot, out);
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
