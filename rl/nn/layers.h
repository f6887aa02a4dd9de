// Network layers with hand-written forward and backward passes.
//
// Every activation is batch-major: a matrix with one row per sample and one column per
// feature (column-major storage, so a feature column of the batch is contiguous). Weights
// follow PyTorch's layout, W is (out x in), so y = x W^T + b.
//
// The layers are templates over the scalar so that the tests can check every backward pass
// against central finite differences in double precision; the agents use float. Both are
// instantiated in layers.cpp.
//
// Workspaces: each layer keeps the buffers its backward pass needs and resizes them only when
// the batch size changes, so repeated forward/backward calls at one batch size do not allocate.
//
// Parts of a batch: the *_rows functions compute a range of batch rows, so that several
// threads can share one pass (each row of a forward pass and of dL/dx depends only on the
// same row of the input; through Linear and Mlp it comes out the same however the batch is
// cut, through GFWN's fused passes, whose vectorised exp and rsqrt can round the last bit of
// a row by where it falls in its block of 128 rows, when the cuts fall on those blocks). Parameter
// gradients are sums over the rows: a part writes its rows' sums into its own gradient slot
// (slot 0 is the parameters' `grad`), and add_gradient_slots() adds slots 1, 2, ... into slot
// 0 in that order. In float, the products run in rl/nn/gemm.h with the bias, the ReLU and
// the ReLU's backward mask applied in the product's final step.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace fragaria::rl::nn {

template <class Scalar>
using MatrixT = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

/// The batch rows [begin, end).
struct Rows {
  Eigen::Index begin = 0, end = 0;
  Eigen::Index size() const { return end - begin; }
};
/// Part `part` of `parts` near-equal ranges of `rows` rows (the first ones one longer).
Rows split_rows(Eigen::Index rows, int part, int parts);
using Matrix = MatrixT<float>;
using MatrixD = MatrixT<double>;

/// A trainable tensor and its gradient, as seen by optimisers, Polyak averaging and the
/// binary format. `name` is unique within one network ("l0.weight", "gfwn.gamma", ...).
template <class Scalar>
struct ParamViewT {
  std::string name;
  MatrixT<Scalar>* value = nullptr;
  MatrixT<Scalar>* grad = nullptr;
};
using ParamView = ParamViewT<float>;

/// Fully connected layer y = x W^T + b with PyTorch's default initialisation: weights and
/// biases uniform in +-1/sqrt(fan_in).
template <class Scalar>
class LinearT {
 public:
  LinearT() = default;
  LinearT(int in_features, int out_features, std::mt19937_64& rng);

  int in_features() const { return static_cast<int>(weight.cols()); }
  int out_features() const { return static_cast<int>(weight.rows()); }

  /// y (batch x out) = x (batch x in) W^T + b.
  void forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y) const;
  /// The rows `rows` of y = x W^T + b, with ReLU when `relu`; y is already (batch x out).
  void forward_rows(const MatrixT<Scalar>& x, MatrixT<Scalar>& y, Rows rows, bool relu) const;
  /// Given dL/dy, writes dL/dW, dL/db into the gradients (overwriting them) when
  /// `param_grads`, and dL/dx into *dx when dx is not null.
  void backward(const MatrixT<Scalar>& x, const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx,
                bool param_grads);
  /// The same for the rows `rows`: their sums into gradient slot `slot`, their dL/dx rows into
  /// *dx (already batch x in), set to 0 where relu_input (the ReLU output this layer read, x
  /// itself) is not positive when relu_input is not null.
  void backward_rows(const MatrixT<Scalar>& x, const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx,
                     const MatrixT<Scalar>* relu_input, bool param_grads, Rows rows, int slot);
  /// Makes slots 1 .. slots - 1 (and the workspaces of concurrent parts).
  void set_gradient_slots(int slots);
  /// grad += slot 1 + slot 2 + ... (in this order).
  void add_gradient_slots();
  void collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out);
  /// Slot `slot`'s (>= 1) gradients, in collect()'s order: what add_gradient_slots adds.
  void collect_gradient_slot(int slot, std::vector<MatrixT<Scalar>*>& out);

  MatrixT<Scalar> weight, bias;            // (out x in), (1 x out)
  MatrixT<Scalar> grad_weight, grad_bias;  // same shapes

 private:
  MatrixT<Scalar>& slot_weight(int slot) { return slot == 0 ? grad_weight : slots_[slot - 1].weight; }
  MatrixT<Scalar>& slot_bias(int slot) { return slot == 0 ? grad_bias : slots_[slot - 1].bias; }
  struct Slot {
    MatrixT<Scalar> weight, bias;
  };
  std::vector<Slot> slots_;                   // gradient slots 1, 2, ...
  std::vector<MatrixT<Scalar>> transposed_;   // per slot: dy^T of the part's rows (out x rows)
};

/// In-place ReLU and its backward (dy masked where the forward output was not positive).
template <class Scalar>
void relu_inplace(MatrixT<Scalar>& x);
template <class Scalar>
void relu_backward_inplace(const MatrixT<Scalar>& relu_output, MatrixT<Scalar>& grad);

/// Row-wise softmax over columns (each row sums to one), numerically stabilised.
template <class Scalar>
void softmax_rows(const MatrixT<Scalar>& z, MatrixT<Scalar>& a);
/// dL/dz from dL/da for a = softmax_rows(z): dz = a * (da - sum(da * a)).
template <class Scalar>
void softmax_rows_backward(const MatrixT<Scalar>& a, const MatrixT<Scalar>& da,
                           MatrixT<Scalar>& dz);

/// PyTorch's GroupNorm on (batch x channels): per sample, the channels are cut into `groups`
/// contiguous groups, each normalised by its own mean and biased variance (eps 1e-5), then an
/// affine per channel (gamma starts at 1, beta at 0).
template <class Scalar>
class GroupNormT {
 public:
  GroupNormT() = default;
  GroupNormT(int channels, int groups);

  int channels() const { return static_cast<int>(gamma.cols()); }
  int groups() const { return groups_; }

  /// x, y: (batch x channels); y may not alias x.
  void forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y);
  /// Uses the statistics of the last forward; overwrites the parameter gradients when
  /// `param_grads`, writes dL/dx into *dx if not null.
  void backward(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads);
  void collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out);

  MatrixT<Scalar> gamma, beta;            // (1 x channels)
  MatrixT<Scalar> grad_gamma, grad_beta;  // (1 x channels)
  Scalar eps = Scalar(1e-5);

  // Saved by forward for backward: normalised values and 1/sigma per (sample, group).
  MatrixT<Scalar> normalised, inv_std;
  MatrixT<Scalar> d_normalised, stats_;

 private:
  int groups_ = 1;
};

/// Group-wise feature weighting (the paper's Section 2.4.2, Fig. 4, as the authors ran it):
/// the `features` inputs are cut into K groups of c = features/K channels. Each group x_k is
/// normalised by one GroupNorm(norm_groups, c) shared by all groups (n_k), two Linear(c -> c)
/// branches shared by all groups are softmaxed over the group's channels (w1_k, w2_k), and the
/// group's output is gamma * (w1_k * n_k + w2_k * n_k) with one learnable scalar gamma
/// (starting at 1). The groups are concatenated again. norm_groups = K reproduces the paper
/// (statistics over c/K channels; at K = 16 that is one channel and the output collapses to 0).
///
/// The layer is computed group by group: its GroupNorm and its softmax-and-weighting run as
/// single fused passes over blocks of rows, with one matrix product between them (and three
/// in the backward pass). Callers may split a batch into parts of rows (forward_rows,
/// backward_rows into gradient slots); the gradients of the shared parameters are summed over
/// the groups in group order and over the slots in slot order, so the result does not depend
/// on which thread computed a part. Same arithmetic as GroupNormT, LinearT and softmax_rows
/// composed.
template <class Scalar>
class GfwnT {
 public:
  GfwnT() = default;
  /// Throws std::invalid_argument unless groups divides features and norm_groups divides
  /// features/groups.
  GfwnT(int features, int groups, int norm_groups, std::mt19937_64& rng);

  int features() const { return features_; }
  int groups() const { return groups_; }
  int norm_groups() const { return norm_groups_; }
  int channels() const { return features_ / groups_; }
  /// Changes how many GroupNorm statistics each group has, keeping every weight. Throws
  /// std::invalid_argument unless norm_groups divides channels().
  void set_norm_groups(int norm_groups);

  /// x, y: (batch x features); y may not alias x. backward reads x again: it must stay alive
  /// and unchanged until then.
  void forward(const MatrixT<Scalar>& x, MatrixT<Scalar>& y);
  /// Uses the activations of the last forward. Overwrites the parameter gradients when
  /// `param_grads`; writes dL/dx into *dx if not null.
  void backward(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads);
  /// Sizes the activations and y for x's batch (before forward_rows); every row is kept for
  /// backward.
  void resize(const MatrixT<Scalar>& x, MatrixT<Scalar>& y);
  /// After resize: only `rows` will go through backward. The other rows' statistics are not
  /// stored and their softmaxes share group 0's place, so that a forward over rows that need
  /// no gradient (a target's s') writes 1/K of the memory. Throws std::invalid_argument
  /// unless `rows` lies within the batch.
  void keep_for_backward(Rows rows);
  void forward_rows(const MatrixT<Scalar>& x, MatrixT<Scalar>& y, Rows rows);
  /// The rows' parameter gradients into gradient slot `slot`, their dL/dx rows into *dx
  /// (already batch x features) when not null.
  void backward_rows(const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads, Rows rows,
                     int slot);
  /// A hint, no result: starts fetching into the L2 cache what backward_rows over `rows` reads
  /// first (group 0's softmaxes and input), written by the forward long before. Callers
  /// give it while the layer above runs its backward.
  void prefetch_for_backward(Rows rows) const { prefetch_group(0, nullptr, rows); }
  void set_gradient_slots(int slots);
  void add_gradient_slots();
  /// Parameters, in this order: norm.weight, norm.bias (1 x c), branches.weight (2c x c: rows
  /// 0..c-1 branch 1, c..2c-1 branch 2), branches.bias (1 x 2c), gamma (1 x 1).
  void collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out);
  /// Slot `slot`'s (>= 1) gradients, in collect()'s order: what add_gradient_slots adds.
  void collect_gradient_slot(int slot, std::vector<MatrixT<Scalar>*>& out);

  MatrixT<Scalar> gamma, grad_gamma;  // (1 x 1), the learnable scale

 private:
  // keep: rows of kept_ (softmaxes in group k's columns of weights_, statistics stored);
  // else softmaxes in group 0's columns and no statistics.
  void forward_group(int k, const MatrixT<Scalar>& x, MatrixT<Scalar>& y, Rows rows, bool keep);
  void backward_group(int k, const MatrixT<Scalar>& dy, MatrixT<Scalar>* dx, bool param_grads,
                      Rows rows, int slot);
  // Cache hints for group k's softmaxes, input and (if not null) dy rows.
  void prefetch_group(int k, const MatrixT<Scalar>* dy, Rows rows) const;

  int features_ = 0, groups_ = 1, norm_groups_ = 1;
  Rows kept_{0, 0};  // the rows whose activations backward may use
  Scalar eps_ = Scalar(1e-5);
  MatrixT<Scalar> norm_weight_, norm_bias_, grad_norm_weight_, grad_norm_bias_;  // (1 x c)
  LinearT<Scalar> branches_;  // both branches: Linear(c -> 2c)
  // Saved by forward for the kept rows, batch-major like the input: group k's branch outputs
  // in columns k*2c..k*2c+2c-1 of weights_ (z_k = n_k W^T + b, then in place their
  // softmaxes), its GroupNorm statistics in means_ and inv_std_.
  // GroupNorm's output is not kept: norm_out_ (batch x c) holds one group's at a time, and
  // backward computes it again from the input (which must stay alive and unchanged until
  // then), so that less is written and read back from memory.
  const MatrixT<Scalar>* input_ = nullptr;
  MatrixT<Scalar> norm_out_, means_, inv_std_, weights_;
  // Per gradient slot: the groups' parts of the small shared parameters' gradients (row k
  // for group k), summed in group order into the slot, dz_k^T of the part's rows, and the
  // part's scratch (its rows only, one group at a time): GroupNorm's normalised values and
  // output, dL/d(norm output), dL/dz.
  struct Slot {
    MatrixT<Scalar> branch_bias_parts, norm_weight_parts, norm_bias_parts, gamma_parts;
    MatrixT<Scalar> dz_transposed;
    MatrixT<Scalar> normalised, norm_out, d_norm_out, d_z;
    MatrixT<Scalar> norm_weight, norm_bias, branch_weight, branch_bias, gamma;  // slots >= 1
  };
  std::vector<Slot> slots_;
};

/// A stack of Linear layers with ReLU between them, optionally also after the last one.
/// forward keeps a pointer to its input and the activations until backward; the input must
/// stay alive and unchanged in between.
template <class Scalar>
class MlpT {
 public:
  MlpT() = default;
  /// sizes = {in, h1, ..., out}; with one entry the network is the identity.
  MlpT(const std::vector<int>& sizes, bool relu_on_output, std::mt19937_64& rng);

  int in_features() const { return in_features_; }
  int out_features() const;
  bool empty() const { return layers_.empty(); }

  const MatrixT<Scalar>& forward(const MatrixT<Scalar>& x);
  /// dL/d(output) -> parameter gradients (overwritten) when `param_grads`, dL/dx into *dx.
  void backward(const MatrixT<Scalar>& dout, MatrixT<Scalar>* dx, bool param_grads);
  /// Remembers x and sizes the activations for its batch (before forward_rows).
  void set_input(const MatrixT<Scalar>& x);
  void forward_rows(Rows rows);
  /// The output of the last forward (batch x out).
  const MatrixT<Scalar>& output() const;
  /// Sizes the gradient buffers for the batch of the last set_input (before backward_rows).
  void prepare_backward(MatrixT<Scalar>* dx);
  /// The rows' parameter gradients into gradient slot `slot`, their dL/dx rows into *dx.
  void backward_rows(const MatrixT<Scalar>& dout, MatrixT<Scalar>* dx, bool param_grads,
                     Rows rows, int slot);
  void set_gradient_slots(int slots);
  void add_gradient_slots();
  void collect(const std::string& prefix, std::vector<ParamViewT<Scalar>>& out);
  void collect_gradient_slot(int slot, std::vector<MatrixT<Scalar>*>& out);
  /// Multiply-adds of one forward pass per sample (a backward with parameter gradients costs
  /// twice that, without them once).
  std::int64_t macs_per_sample() const;

  std::vector<LinearT<Scalar>>& layers() { return layers_; }
  const std::vector<LinearT<Scalar>>& layers() const { return layers_; }

 private:
  int in_features_ = 0;
  bool relu_on_output_ = false;
  std::vector<LinearT<Scalar>> layers_;
  std::vector<MatrixT<Scalar>> outputs_;      // output of each layer (after its ReLU)
  std::vector<MatrixT<Scalar>> grad_inputs_;  // dL/d(input of layer j), j >= 1
  MatrixT<Scalar> grad_output_;
  const MatrixT<Scalar>* input_ = nullptr;
};

using Linear = LinearT<float>;
using GroupNorm = GroupNormT<float>;
using Gfwn = GfwnT<float>;
using Mlp = MlpT<float>;

}  // namespace fragaria::rl::nn
