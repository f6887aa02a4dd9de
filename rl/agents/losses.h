// The learners' losses as pure functions (templates over the scalar so that the tests check
// their gradients in double precision; float and double are instantiated in losses.cpp).
#pragma once

#include "rl/nn/layers.h"

#include <cstdint>
#include <type_traits>

namespace fragaria::rl::agents {

template <class Scalar>
using MatrixT = nn::MatrixT<Scalar>;
/// Gradient outputs do not take part in deducing Scalar (so nullptr can be passed).
template <class Scalar>
using GradPtr = std::type_identity_t<MatrixT<Scalar>>*;

/// Quantile Huber loss of one critic (Eqs. 13 to 15) as sb3-contrib computes it: the mean
/// over batch b, quantile m and target atom i of
///   |tau_m - 1(u < 0)| * L_kappa(u),  u = target(b, i) - current(b, m),  tau_m = (2m - 1)/2M.
/// current: (batch x M), target: (batch x G). Writes dLoss/dcurrent into *grad (scaled by
/// grad_scale) when grad is not null. The total TQC critic loss is the mean over critics.
template <class Scalar>
double quantile_huber_loss(const MatrixT<Scalar>& current, const MatrixT<Scalar>& target,
                           double kappa, GradPtr<Scalar> grad, double grad_scale = 1.0);

/// Dynamic L2 spread of one critic's quantiles (Eq. 16): the mean over the batch of
///   2 / (M (M - 1)) sum_{i<j} (theta_i - theta_j)^2,
/// computed in O(M) with sum_{i<j} (x_i - x_j)^2 = M sum x^2 - (sum x)^2. Adds
/// grad_scale * dTerm/dcurrent to *grad when grad is not null.
template <class Scalar>
double dl2_spread(const MatrixT<Scalar>& current, GradPtr<Scalar> grad, double grad_scale = 1.0);
/// The same by the loop over pairs, O(M^2): the reference for the test.
template <class Scalar>
double dl2_spread_pairwise(const MatrixT<Scalar>& current, GradPtr<Scalar> grad,
                           double grad_scale = 1.0);

/// Eq. 17: lambda(t) = max(0, lambda0 (1 - t / T)).
double dl2_lambda(double lambda0, double horizon_steps, std::int64_t env_step);

/// The squashed Gaussian policy head for one batch, given the pre-squash mean and the raw
/// log-std head output, and the standard normal noise eps (batch x A):
///   log_std = clamp(raw, -20, 2), u = mean + exp(log_std) eps, a = tanh(u),
///   log_prob = sum_j [N(u_j; mean_j, std_j) log-density - log(1 - a_j^2 + 1e-6)].
/// a: (batch x A), log_prob: (batch x 1).
template <class Scalar>
void squashed_gaussian_forward(const MatrixT<Scalar>& mean, const MatrixT<Scalar>& raw_log_std,
                               const MatrixT<Scalar>& eps, MatrixT<Scalar>& a,
                               MatrixT<Scalar>& log_prob);
/// The same for the rows `rows` only, a and log_prob already sized.
template <class Scalar>
void squashed_gaussian_forward(const MatrixT<Scalar>& mean, const MatrixT<Scalar>& raw_log_std,
                               const MatrixT<Scalar>& eps, MatrixT<Scalar>& a,
                               MatrixT<Scalar>& log_prob, nn::Rows rows);
/// Backward of squashed_gaussian_forward: given the forward's actions `a` for the same
/// inputs (a = tanh(u), so that u's squash is not computed again), dL/da and dL/dlog_prob,
/// writes dL/dmean and dL/draw_log_std (zero where the clamp is active).
template <class Scalar>
void squashed_gaussian_backward(const MatrixT<Scalar>& raw_log_std, const MatrixT<Scalar>& eps,
                                const MatrixT<Scalar>& a, const MatrixT<Scalar>& grad_a,
                                const MatrixT<Scalar>& grad_log_prob, MatrixT<Scalar>& grad_mean,
                                MatrixT<Scalar>& grad_raw_log_std);
/// The same for the rows `rows` only, the gradients already sized.
template <class Scalar>
void squashed_gaussian_backward(const MatrixT<Scalar>& raw_log_std, const MatrixT<Scalar>& eps,
                                const MatrixT<Scalar>& a, const MatrixT<Scalar>& grad_a,
                                const MatrixT<Scalar>& grad_log_prob, MatrixT<Scalar>& grad_mean,
                                MatrixT<Scalar>& grad_raw_log_std, nn::Rows rows);

}  // namespace fragaria::rl::agents
