// Central finite differences in double precision for the gradient-check tests.
#pragma once

#include "rl/nn/layers.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace fragaria::rl::test {

using nn::MatrixD;

inline MatrixD random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng,
                             double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  MatrixD m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

/// Checks `analytic` = d loss / d x entry by entry against (f(x + h) - f(x - h)) / 2h.
inline void expect_gradient(MatrixD& x, const std::function<double()>& loss,
                            const MatrixD& analytic, const char* what, double h = 1e-6,
                            double tolerance = 1e-6) {
  ASSERT_EQ(x.rows(), analytic.rows()) << what;
  ASSERT_EQ(x.cols(), analytic.cols()) << what;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double saved = x.data()[i];
    x.data()[i] = saved + h;
    const double up = loss();
    x.data()[i] = saved - h;
    const double down = loss();
    x.data()[i] = saved;
    const double numeric = (up - down) / (2 * h);
    const double error = std::abs(numeric - analytic.data()[i]) / std::max(1.0, std::abs(numeric));
    worst = std::max(worst, error);
    EXPECT_NEAR(analytic.data()[i], numeric, tolerance * std::max(1.0, std::abs(numeric)))
        << what << " entry " << i;
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_LT(worst, tolerance) << what;
}

}  // namespace fragaria::rl::test
