// The learners' losses: hand-computed values, finite-difference gradients (double), and the
// O(M) Dynamic L2 spread against the loop over pairs.
#include "rl/agents/losses.h"

#include "tests/rl/gradient_check.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fragaria::rl::agents {
namespace {

using nn::MatrixD;
using test::expect_gradient;
using test::random_matrix;

TEST(QuantileHuber, ValueByHand) {
  // One sample, M = 2 quantiles (tau = 1/4, 3/4), G = 2 atoms.
  MatrixD current(1, 2), target(1, 2);
  current << 0.0, 1.0;
  target << 0.5, 3.0;
  // Pairs u = y_i - theta_m:
  //  m=1 (tau 1/4): u = 0.5 -> 1/4 * 0.125; u = 3 -> 1/4 * (3 - 0.5) = 0.625
  //  m=2 (tau 3/4): u = -0.5 -> (1 - 3/4) * 0.125 = 0.03125; u = 2 -> 3/4 * 1.5 = 1.125
  const double expected = (0.25 * 0.125 + 0.625 + 0.03125 + 1.125) / 4.0;
  EXPECT_NEAR(quantile_huber_loss(current, target, 1.0, nullptr), expected, 1e-15);
}

TEST(QuantileHuber, GradientCheck) {
  std::mt19937_64 rng(21);
  MatrixD current = random_matrix(6, 5, rng, 2.0);
  const MatrixD target = random_matrix(6, 8, rng, 2.0);
  MatrixD grad;
  quantile_huber_loss(current, target, 1.0, &grad, 1.0);
  expect_gradient(
      current, [&] { return quantile_huber_loss(current, target, 1.0, nullptr); }, grad,
      "quantile Huber", 1e-7, 1e-6);
}

TEST(QuantileHuber, FloatMatchesDouble) {
  std::mt19937_64 rng(22);
  const MatrixD current = random_matrix(256, 25, rng, 3.0);
  const MatrixD target = random_matrix(256, 46, rng, 3.0);
  nn::Matrix grad_f;
  MatrixD grad_d;
  const double d = quantile_huber_loss(current, target, 1.0, &grad_d);
  const double f =
      quantile_huber_loss<float>(current.cast<float>(), target.cast<float>(), 1.0, &grad_f);
  EXPECT_NEAR(f, d, 1e-5 * std::abs(d));
  EXPECT_LT((grad_f.cast<double>() - grad_d).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Dl2, ValueByHand) {
  // M = 3 quantiles 0, 1, 3: pairs (0-1)^2 + (0-3)^2 + (1-3)^2 = 1 + 9 + 4 = 14 over 3 pairs.
  MatrixD q(2, 3);
  q << 0.0, 1.0, 3.0,  //
      5.0, 5.0, 5.0;   // no spread
  EXPECT_NEAR(dl2_spread(q, nullptr), (14.0 / 3.0 + 0.0) / 2.0, 1e-14);
}

TEST(Dl2, LinearTimeFormulaEqualsPairwiseLoopInValueAndGradient) {
  std::mt19937_64 rng(23);
  const MatrixD q = random_matrix(64, 25, rng, 10.0);
  MatrixD grad_fast = MatrixD::Zero(64, 25), grad_pairs = MatrixD::Zero(64, 25);
  const double fast = dl2_spread(q, &grad_fast, 0.37);
  const double pairs = dl2_spread_pairwise(q, &grad_pairs, 0.37);
  EXPECT_NEAR(fast, pairs, 1e-12 * pairs);
  EXPECT_LT((grad_fast - grad_pairs).cwiseAbs().maxCoeff(), 1e-12);
  // And in float at the agents' sizes, with large, close quantiles (returns near -1000).
  nn::Matrix qf = (q.array() * 0.01 - 1000.0).matrix().cast<float>();
  nn::Matrix gf = nn::Matrix::Zero(64, 25);
  const double fast_f = dl2_spread<float>(qf, &gf, 1.0);
  const double pairs_f = dl2_spread_pairwise<float>(qf, nullptr, 1.0);
  EXPECT_NEAR(fast_f, pairs_f, 1e-3 * pairs_f);
}

TEST(Dl2, GradientCheck) {
  std::mt19937_64 rng(24);
  MatrixD q = random_matrix(4, 7, rng);
  MatrixD grad = MatrixD::Zero(4, 7);
  dl2_spread(q, &grad, 1.0);
  expect_gradient(
      q, [&] { return dl2_spread(q, nullptr); }, grad, "DL2");
}

TEST(Dl2, LambdaSchedule) {
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 100000, 0), 1e-3);
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 100000, 25000), 0.75e-3);
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 100000, 100000), 0.0);
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 100000, 250000), 0.0);  // clipped at 0 (Eq. 17)
}

TEST(SquashedGaussian, LogProbMatchesClosedForm) {
  MatrixD mean(1, 2), raw(1, 2), eps(1, 2), a, lp;
  mean << 0.3, -1.0;
  raw << -0.5, 5.0;  // the second is clamped to 2
  eps << 0.8, -0.2;
  squashed_gaussian_forward(mean, raw, eps, a, lp);
  double expected = 0.0;
  const double ls[2] = {-0.5, 2.0};
  for (int j = 0; j < 2; ++j) {
    const double u = mean(0, j) + std::exp(ls[j]) * eps(0, j);
    EXPECT_NEAR(a(0, j), std::tanh(u), 1e-15);
    const double normal =
        -0.5 * std::pow((u - mean(0, j)) / std::exp(ls[j]), 2) - ls[j] - 0.5 * std::log(2 * M_PI);
    expected += normal - std::log(1 - std::tanh(u) * std::tanh(u) + 1e-6);
  }
  EXPECT_NEAR(lp(0, 0), expected, 1e-12);
}

TEST(SquashedGaussian, GradientCheck) {
  std::mt19937_64 rng(25);
  MatrixD mean = random_matrix(5, 3, rng);
  MatrixD raw = random_matrix(5, 3, rng);
  raw(0, 0) = -25.0;  // clamped: zero gradient
  raw(1, 1) = 3.0;
  const MatrixD eps = random_matrix(5, 3, rng);
  const MatrixD ra = random_matrix(5, 3, rng), rl = random_matrix(5, 1, rng);
  MatrixD a, lp, gm, gl;
  auto loss = [&] {
    squashed_gaussian_forward(mean, raw, eps, a, lp);
    return (a.array() * ra.array()).sum() + (lp.array() * rl.array()).sum();
  };
  loss();  // a from the forward
  squashed_gaussian_backward(raw, eps, a, ra, rl, gm, gl);
  EXPECT_EQ(gl(0, 0), 0.0);
  EXPECT_EQ(gl(1, 1), 0.0);
  expect_gradient(mean, loss, gm, "d mean", 1e-6, 1e-5);
  expect_gradient(raw, loss, gl, "d log std", 1e-6, 1e-5);
}

}  // namespace
}  // namespace fragaria::rl::agents
