// Pure loss functions of the learners (see losses.h).
#include "rl/agents/losses.h"

#include <algorithm>
#include <cmath>

namespace fragaria::rl::agents {

template <class Scalar>
double quantile_huber_loss(const MatrixT<Scalar>& current, const MatrixT<Scalar>& target,
                           double kappa, GradPtr<Scalar> grad, double grad_scale) {
  const Eigen::Index batch = current.rows(), quantiles = current.cols(), atoms = target.cols();
  const double norm = 1.0 / (static_cast<double>(batch) * quantiles * atoms);
  const Scalar k = static_cast<Scalar>(kappa);
  const Scalar half_k = Scalar(0.5) * k;
  const Scalar g_scale = static_cast<Scalar>(grad_scale * norm);
  if (grad != nullptr && (grad->rows() != batch || grad->cols() != quantiles))
    grad->resize(batch, quantiles);
  double total = 0.0;
  // Loop order: quantile m, a chunk of the batch, then atom i and the samples of the chunk
  // (contiguous, vectorised). Chunk accumulators live on the stack: nothing is allocated.
  constexpr Eigen::Index kChunk = 64;
  for (Eigen::Index m = 0; m < quantiles; ++m) {
    const Scalar tau = static_cast<Scalar>((2.0 * m + 1.0) / (2.0 * quantiles));  // Eq. 13
    const Scalar* theta = current.col(m).data();
    for (Eigen::Index b0 = 0; b0 < batch; b0 += kChunk) {
      const Eigen::Index n = std::min(kChunk, batch - b0);
      Scalar loss_sum[kChunk] = {}, grad_sum[kChunk] = {};
      for (Eigen::Index i = 0; i < atoms; ++i) {
        const Scalar* y = target.col(i).data() + b0;
        for (Eigen::Index b = 0; b < n; ++b) {
          const Scalar u = y[b] - theta[b0 + b];  // pairwise delta
          const Scalar abs_u = std::abs(u);
          // Eq. 15: Huber loss with threshold kappa; Eq. 14: asymmetric quantile weight.
          const bool quadratic = abs_u <= k;
          const Scalar huber = quadratic ? Scalar(0.5) * u * u : k * (abs_u - half_k);
          const Scalar weight = u < Scalar(0) ? Scalar(1) - tau : tau;
          loss_sum[b] += weight * huber;
          // dL/dtheta = -weight * dHuber/du.
          const Scalar dhuber = quadratic ? u : std::copysign(k, u);
          grad_sum[b] -= weight * dhuber;
        }
      }
      for (Eigen::Index b = 0; b < n; ++b) {
        total += static_cast<double>(loss_sum[b]);
        if (grad != nullptr) (*grad)(b0 + b, m) = grad_sum[b] * g_scale;
      }
    }
  }
  return total * norm;
}

template <class Scalar>
double dl2_spread(const MatrixT<Scalar>& current, GradPtr<Scalar> grad, double grad_scale) {
  const Eigen::Index batch = current.rows(), quantiles = current.cols();
  const double pairs = 0.5 * static_cast<double>(quantiles) * (quantiles - 1);
  double total = 0.0;
  // Per sample: sum_{i<j} (x_i - x_j)^2 = M sum x^2 - (sum x)^2, one pass over the row.
  // Shift by the first quantile: the identity holds for shifted values and the shift keeps
  // float precision when the quantiles are large and close together.
  for (Eigen::Index b = 0; b < batch; ++b) {
    const Scalar shift = current(b, 0);
    double sum = 0.0, sum_sq = 0.0;
    for (Eigen::Index m = 0; m < quantiles; ++m) {
      const double x = static_cast<double>(current(b, m) - shift);
      sum += x;
      sum_sq += x * x;
    }
    total += static_cast<double>(quantiles) * sum_sq - sum * sum;
    if (grad != nullptr) {
      // d/dx_k = 2 (M x_k - sum x), scaled by 1/(pairs * batch).
      const double scale = grad_scale / (pairs * static_cast<double>(batch));
      for (Eigen::Index m = 0; m < quantiles; ++m) {
        const double x = static_cast<double>(current(b, m) - shift);
        (*grad)(b, m) += static_cast<Scalar>(scale * 2.0 * (quantiles * x - sum));
      }
    }
  }
  return total / (pairs * static_cast<double>(batch));
}

template <class Scalar>
double dl2_spread_pairwise(const MatrixT<Scalar>& current, GradPtr<Scalar> grad,
                           double grad_scale) {
  const Eigen::Index batch = current.rows(), quantiles = current.cols();
  const double pairs = 0.5 * static_cast<double>(quantiles) * (quantiles - 1);
  const double scale = 1.0 / (pairs * static_cast<double>(batch));
  double total = 0.0;
  for (Eigen::Index b = 0; b < batch; ++b)
    for (Eigen::Index i = 0; i < quantiles; ++i)
      for (Eigen::Index j = i + 1; j < quantiles; ++j) {
        const double d = static_cast<double>(current(b, i)) - static_cast<double>(current(b, j));
        total += d * d;
        if (grad != nullptr) {
          (*grad)(b, i) += static_cast<Scalar>(grad_scale * scale * 2.0 * d);
          (*grad)(b, j) -= static_cast<Scalar>(grad_scale * scale * 2.0 * d);
        }
      }
  return total * scale;
}

double dl2_lambda(double lambda0, double horizon_steps, std::int64_t env_step) {
  if (horizon_steps <= 0) return 0.0;
  return std::max(0.0, lambda0 * (1.0 - static_cast<double>(env_step) / horizon_steps));
}

namespace {
constexpr double kLogStdMin = -20.0, kLogStdMax = 2.0;
constexpr double kSquashEps = 1e-6;  // stable-baselines3's epsilon in log(1 - tanh^2 + eps)
constexpr double kHalfLog2Pi = 0.91893853320467274178;
}  // namespace

template <class Scalar>
void squashed_gaussian_forward(const MatrixT<Scalar>& mean, const MatrixT<Scalar>& raw_log_std,
                               const MatrixT<Scalar>& eps, MatrixT<Scalar>& a,
                               MatrixT<Scalar>& log_prob) {
  const Eigen::Index batch = mean.rows(), dims = mean.cols();
  if (a.rows() != batch || a.cols() != dims) a.resize(batch, dims);
  if (log_prob.rows() != batch || log_prob.cols() != 1) log_prob.resize(batch, 1);
  squashed_gaussian_forward(mean, raw_log_std, eps, a, log_prob, nn::Rows{0, batch});
}

template <class Scalar>
void squashed_gaussian_forward(const MatrixT<Scalar>& mean, const MatrixT<Scalar>& raw_log_std,
                               const MatrixT<Scalar>& eps, MatrixT<Scalar>& a,
                               MatrixT<Scalar>& log_prob, nn::Rows rows) {
  const Eigen::Index dims = mean.cols();
  log_prob.middleRows(rows.begin, rows.size()).setZero();
  for (Eigen::Index j = 0; j < dims; ++j)
    for (Eigen::Index b = rows.begin; b < rows.end; ++b) {
      const Scalar log_std = std::clamp(raw_log_std(b, j), Scalar(kLogStdMin), Scalar(kLogStdMax));
      const Scalar e = eps(b, j);
      const Scalar u = mean(b, j) + std::exp(log_std) * e;
      const Scalar t = std::tanh(u);
      a(b, j) = t;
      // Normal log-density at u = mean + std eps is -eps^2/2 - log std - log sqrt(2 pi).
      log_prob(b, 0) += -Scalar(0.5) * e * e - log_std - Scalar(kHalfLog2Pi) -
                        std::log(Scalar(1) - t * t + Scalar(kSquashEps));
    }
}

template <class Scalar>
void squashed_gaussian_backward(const MatrixT<Scalar>& raw_log_std, const MatrixT<Scalar>& eps,
                                const MatrixT<Scalar>& a, const MatrixT<Scalar>& grad_a,
                                const MatrixT<Scalar>& grad_log_prob, MatrixT<Scalar>& grad_mean,
                                MatrixT<Scalar>& grad_raw_log_std) {
  const Eigen::Index batch = a.rows(), dims = a.cols();
  if (grad_mean.rows() != batch || grad_mean.cols() != dims) grad_mean.resize(batch, dims);
  if (grad_raw_log_std.rows() != batch || grad_raw_log_std.cols() != dims)
    grad_raw_log_std.resize(batch, dims);
  squashed_gaussian_backward(raw_log_std, eps, a, grad_a, grad_log_prob, grad_mean,
                             grad_raw_log_std, nn::Rows{0, batch});
}

template <class Scalar>
void squashed_gaussian_backward(const MatrixT<Scalar>& raw_log_std, const MatrixT<Scalar>& eps,
                                const MatrixT<Scalar>& a, const MatrixT<Scalar>& grad_a,
                                const MatrixT<Scalar>& grad_log_prob, MatrixT<Scalar>& grad_mean,
                                MatrixT<Scalar>& grad_raw_log_std, nn::Rows rows) {
  const Eigen::Index dims = a.cols();
  for (Eigen::Index j = 0; j < dims; ++j)
    for (Eigen::Index b = rows.begin; b < rows.end; ++b) {
      const Scalar raw = raw_log_std(b, j);
      const Scalar log_std = std::clamp(raw, Scalar(kLogStdMin), Scalar(kLogStdMax));
      const Scalar std_dev = std::exp(log_std);
      const Scalar e = eps(b, j);
      const Scalar t = a(b, j);
      const Scalar one_minus_t2 = Scalar(1) - t * t;
      const Scalar glp = grad_log_prob(b, 0);
      // The Gaussian term's dependence on u cancels along the reparameterised path, leaving
      // -log std; the squash correction gives d/du[-log(1 - t^2 + eps)] = 2t(1-t^2)/(1-t^2+eps).
      const Scalar grad_u = grad_a(b, j) * one_minus_t2 + glp * Scalar(2) * t * one_minus_t2 /
                                                              (one_minus_t2 + Scalar(kSquashEps));
      grad_mean(b, j) = grad_u;
      const bool clamped = raw < Scalar(kLogStdMin) || raw > Scalar(kLogStdMax);
      grad_raw_log_std(b, j) = clamped ? Scalar(0) : grad_u * std_dev * e - glp;
    }
}

#define FRAGARIA_INSTANTIATE(S)                                                            \
  template double quantile_huber_loss<S>(const MatrixT<S>&, const MatrixT<S>&, double,     \
                                         MatrixT<S>*, double);                             \
  template double dl2_spread<S>(const MatrixT<S>&, MatrixT<S>*, double);                   \
  template double dl2_spread_pairwise<S>(const MatrixT<S>&, MatrixT<S>*, double);          \
  template void squashed_gaussian_forward<S>(const MatrixT<S>&, const MatrixT<S>&,         \
                                             const MatrixT<S>&, MatrixT<S>&, MatrixT<S>&); \
  template void squashed_gaussian_backward<S>(const MatrixT<S>&, const MatrixT<S>&,        \
                                              const MatrixT<S>&, const MatrixT<S>&,        \
                                              const MatrixT<S>&, MatrixT<S>&, MatrixT<S>&); \
  template void squashed_gaussian_forward<S>(const MatrixT<S>&, const MatrixT<S>&,         \
                                             const MatrixT<S>&, MatrixT<S>&, MatrixT<S>&,  \
                                             nn::Rows);                                    \
  template void squashed_gaussian_backward<S>(const MatrixT<S>&, const MatrixT<S>&,        \
                                              const MatrixT<S>&, const MatrixT<S>&,        \
                                              const MatrixT<S>&, MatrixT<S>&, MatrixT<S>&, \
                                              nn::Rows);
FRAGARIA_INSTANTIATE(float)
FRAGARIA_INSTANTIATE(double)
#undef FRAGARIA_INSTANTIATE

}  // namespace fragaria::rl::agents
