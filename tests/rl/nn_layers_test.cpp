// Gradient checks (central differences, double) and known values for the network layers.
#include "rl/nn/layers.h"

#include "tests/rl/gradient_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fragaria::rl::nn {
namespace {

using test::expect_gradient;
using test::random_matrix;

// Loss = sum(R * y) with a fixed random R, so dL/dy = R.
double weighted_sum(const MatrixD& y, const MatrixD& r) {
  return (y.array() * r.array()).sum();
}

TEST(Linear, PytorchInitialisationBounds) {
  std::mt19937_64 rng(1);
  Linear layer(16, 300, rng);
  const double bound = 1.0 / std::sqrt(16.0);  // 0.25
  EXPECT_LE(layer.weight.cwiseAbs().maxCoeff(), bound);
  EXPECT_LE(layer.bias.cwiseAbs().maxCoeff(), bound);
  // Uniform on [-b, b]: the largest of 4800 draws comes within 1% of b, the mean near 0
  // and the variance near b^2 / 3.
  EXPECT_GT(layer.weight.cwiseAbs().maxCoeff(), 0.99 * bound);
  EXPECT_NEAR(layer.weight.mean(), 0.0, 0.01);
  const double var = (layer.weight.array() - layer.weight.mean()).square().mean();
  EXPECT_NEAR(var, bound * bound / 3.0, 0.002);
}

TEST(Linear, ForwardByHand) {
  std::mt19937_64 rng(2);
  LinearT<double> layer(2, 1, rng);
  layer.weight << 2.0, -1.0;
  layer.bias << 0.5;
  MatrixD x(2, 2);
  x << 1.0, 3.0,  //
      -2.0, 0.0;
  MatrixD y;
  layer.forward(x, y);
  EXPECT_DOUBLE_EQ(y(0, 0), 2.0 - 3.0 + 0.5);
  EXPECT_DOUBLE_EQ(y(1, 0), -4.0 + 0.5);
}

TEST(Linear, GradientCheck) {
  std::mt19937_64 rng(3);
  LinearT<double> layer(5, 4, rng);
  MatrixD x = random_matrix(3, 5, rng);
  const MatrixD r = random_matrix(3, 4, rng);
  MatrixD y, dx;
  auto loss = [&] {
    layer.forward(x, y);
    return weighted_sum(y, r);
  };
  loss();
  layer.backward(x, r, &dx, true);
  const MatrixD gw = layer.grad_weight, gb = layer.grad_bias;
  expect_gradient(x, loss, dx, "Linear dx");
  expect_gradient(layer.weight, loss, gw, "Linear dW");
  expect_gradient(layer.bias, loss, gb, "Linear db");
}

TEST(Relu, ForwardAndBackward) {
  MatrixD x(1, 4);
  x << -1.0, 0.0, 2.0, 0.5;
  relu_inplace(x);
  EXPECT_EQ(x(0, 0), 0.0);
  EXPECT_EQ(x(0, 2), 2.0);
  MatrixD g(1, 4);
  g << 1.0, 1.0, 1.0, -3.0;
  relu_backward_inplace(x, g);
  EXPECT_EQ(g(0, 0), 0.0);
  EXPECT_EQ(g(0, 1), 0.0);  // the subgradient at 0 is taken as 0, as PyTorch does
  EXPECT_EQ(g(0, 2), 1.0);
  EXPECT_EQ(g(0, 3), -3.0);
}

TEST(Softmax, ValuesByHand) {
  MatrixD z(1, 3);
  z << 0.0, std::log(2.0), std::log(5.0);  // exp: 1, 2, 5
  MatrixD a;
  softmax_rows(z, a);
  EXPECT_NEAR(a(0, 0), 1.0 / 8, 1e-15);
  EXPECT_NEAR(a(0, 1), 2.0 / 8, 1e-15);
  EXPECT_NEAR(a(0, 2), 5.0 / 8, 1e-15);
  MatrixD big(1, 2);
  big << 1000.0, 1000.0;  // stabilised: no overflow
  softmax_rows(big, a);
  EXPECT_DOUBLE_EQ(a(0, 0), 0.5);
}

TEST(Softmax, GradientCheck) {
  std::mt19937_64 rng(4);
  MatrixD z = random_matrix(4, 6, rng);
  const MatrixD r = random_matrix(4, 6, rng);
  MatrixD a, dz;
  auto loss = [&] {
    softmax_rows(z, a);
    return weighted_sum(a, r);
  };
  loss();
  softmax_rows_backward(a, r, dz);
  expect_gradient(z, loss, dz, "softmax dz");
}

TEST(GroupNorm, NormalisesEachGroup) {
  GroupNormT<double> norm(4, 2);
  MatrixD x(1, 4);
  x << 1.0, 3.0, 10.0, 10.0;
  MatrixD y;
  norm.forward(x, y);
  // Group 1: mean 2, variance 1 -> -1/sqrt(1 + 1e-5), +1/sqrt(1 + 1e-5).
  EXPECT_NEAR(y(0, 0), -1.0 / std::sqrt(1.0 + 1e-5), 1e-12);
  EXPECT_NEAR(y(0, 1), 1.0 / std::sqrt(1.0 + 1e-5), 1e-12);
  // Group 2 is constant: normalised to 0.
  EXPECT_EQ(y(0, 2), 0.0);
  EXPECT_EQ(y(0, 3), 0.0);
  EXPECT_THROW(GroupNormT<double>(6, 4), std::invalid_argument);
}

TEST(GroupNorm, GradientCheck) {
  std::mt19937_64 rng(5);
  GroupNormT<double> norm(6, 3);
  norm.gamma = random_matrix(1, 6, rng);
  norm.beta = random_matrix(1, 6, rng);
  MatrixD x = random_matrix(4, 6, rng);
  const MatrixD r = random_matrix(4, 6, rng);
  MatrixD y, dx;
  auto loss = [&] {
    norm.forward(x, y);
    return weighted_sum(y, r);
  };
  loss();
  norm.backward(r, &dx, true);
  const MatrixD gg = norm.grad_gamma, gb = norm.grad_beta;
  expect_gradient(x, loss, dx, "GroupNorm dx", 1e-6, 1e-5);
  expect_gradient(norm.gamma, loss, gg, "GroupNorm dgamma");
  expect_gradient(norm.beta, loss, gb, "GroupNorm dbeta");
}

TEST(Gfwn, GradientCheckEveryParameterAndInput) {
  std::mt19937_64 rng(6);
  // 16 features, K = 2 groups of 8 channels, GroupNorm with 2 groups inside each group.
  GfwnT<double> gfwn(16, 2, 2, rng);
  gfwn.gamma(0, 0) = 0.7;
  MatrixD x = random_matrix(3, 16, rng);
  const MatrixD r = random_matrix(3, 16, rng);
  MatrixD y, dx;
  auto loss = [&] {
    gfwn.forward(x, y);
    return weighted_sum(y, r);
  };
  std::vector<ParamViewT<double>> params;
  gfwn.collect("gfwn.", params);
  ASSERT_EQ(params.size(), 5u);  // norm weight, bias; both branches' W (16 x 8), b; gamma
  EXPECT_EQ(params[2].value->rows(), 16);
  EXPECT_EQ(params[2].value->cols(), 8);
  // Perturb the GroupNorm affine so that its gradient is not the trivial one.
  *params[0].value = random_matrix(1, 8, rng);
  *params[1].value = random_matrix(1, 8, rng, 0.1);
  loss();
  gfwn.backward(r, &dx, true);
  expect_gradient(x, loss, dx, "GFWN dx", 1e-6, 1e-5);
  for (auto& p : params) {
    const MatrixD analytic = *p.grad;
    expect_gradient(*p.value, loss, analytic, p.name.c_str(), 1e-6, 1e-5);
  }
}

// GFWN written out from its parts (GroupNorm, one Linear(c -> 2c), two row softmaxes) on the
// groups stacked into one (K batch x c) matrix, forward and backward: an independent route to
// the same numbers as the fused layer.
struct ComposedGfwn {
  GroupNormT<double> norm;
  LinearT<double> branches;
  double gamma = 1.0;
  int groups = 1;
  MatrixD stacked, n, z, a1, a2;

  ComposedGfwn(std::vector<ParamViewT<double>>& p, int k, int norm_groups)
      : norm(static_cast<int>(p[0].value->cols()), norm_groups), groups(k) {
    norm.gamma = *p[0].value;
    norm.beta = *p[1].value;
    branches.weight = *p[2].value;
    branches.bias = *p[3].value;
    gamma = (*p[4].value)(0, 0);
  }

  MatrixD forward(const MatrixD& x) {
    const Eigen::Index b = x.rows();
    const int c = static_cast<int>(x.cols()) / groups;
    stacked.resize(b * groups, c);
    for (int k = 0; k < groups; ++k) stacked.middleRows(k * b, b) = x.middleCols(k * c, c);
    norm.forward(stacked, n);
    branches.forward(n, z);
    softmax_rows<double>(z.leftCols(c), a1);
    softmax_rows<double>(z.rightCols(c), a2);
    const MatrixD out = gamma * ((a1 + a2).array() * n.array()).matrix();
    MatrixD y(b, x.cols());
    for (int k = 0; k < groups; ++k) y.middleCols(k * c, c) = out.middleRows(k * b, b);
    return y;
  }

  // dL/dx and the gradients, in the order of GfwnT::collect.
  std::vector<MatrixD> backward(const MatrixD& dy) {
    const Eigen::Index b = dy.rows();
    const int c = static_cast<int>(dy.cols()) / groups;
    MatrixD d(b * groups, c);
    for (int k = 0; k < groups; ++k) d.middleRows(k * b, b) = dy.middleCols(k * c, c);
    const MatrixD da = gamma * (d.array() * n.array()).matrix();
    MatrixD dz(b * groups, 2 * c), part;
    softmax_rows_backward<double>(a1, da, part);
    dz.leftCols(c) = part;
    softmax_rows_backward<double>(a2, da, part);
    dz.rightCols(c) = part;
    MatrixD dn_branch, dstacked;
    branches.backward(n, dz, &dn_branch, true);
    const MatrixD dn = gamma * (d.array() * (a1 + a2).array()).matrix() + dn_branch;
    norm.backward(dn, &dstacked, true);
    MatrixD dx(b, dy.cols());
    for (int k = 0; k < groups; ++k) dx.middleCols(k * c, c) = dstacked.middleRows(k * b, b);
    MatrixD dgamma(1, 1);
    dgamma(0, 0) = (d.array() * (a1 + a2).array() * n.array()).sum();
    return {dx, norm.grad_gamma, norm.grad_beta, branches.grad_weight, branches.grad_bias,
            dgamma};
  }
};

TEST(Gfwn, FusedLayerEqualsItsPartsComposed) {
  // 300 rows: two full row blocks of the fused passes and a partial one. K = 4 groups of 16
  // channels, GroupNorm with 2 statistics per group, random affine and gamma.
  {
    std::mt19937_64 rng(21);
    GfwnT<double> gfwn(64, 4, 2, rng);
    std::vector<ParamViewT<double>> params;
    gfwn.collect("", params);
    *params[0].value = random_matrix(1, 16, rng);
    *params[1].value = random_matrix(1, 16, rng, 0.3);
    gfwn.gamma(0, 0) = 0.8;
    ComposedGfwn reference(params, 4, 2);
    const MatrixD x = random_matrix(300, 64, rng, 2.0);
    const MatrixD dy = random_matrix(300, 64, rng);
    MatrixD y, dx;
    gfwn.forward(x, y);
    const MatrixD y_ref = reference.forward(x);
    EXPECT_LT((y - y_ref).cwiseAbs().maxCoeff(), 1e-12);
    gfwn.backward(dy, &dx, true);
    const std::vector<MatrixD> grads = reference.backward(dy);
    EXPECT_LT((dx - grads[0]).cwiseAbs().maxCoeff(), 1e-12);
    for (std::size_t i = 0; i < params.size(); ++i)
      EXPECT_LT((*params[i].grad - grads[i + 1]).cwiseAbs().maxCoeff(), 1e-10) << params[i].name;
  }
}

// The float layers (products in rl/nn/gemm.h, fused epilogues) against the same layers in
// double (Eigen's products), and a batch cut in parts against the whole: forward rows and
// dL/dx bit for bit, parameter gradients (sums of the parts' slots) to float rounding.
template <class Layer>
std::vector<ParamViewT<float>> float_params(Layer& layer) {
  std::vector<ParamViewT<float>> out;
  layer.collect("", out);
  return out;
}

TEST(Mlp, FloatMatchesDoubleAndPartsMatchTheWholeBatch) {
  std::mt19937_64 rng(24);
  // 70 rows: two full tiles of 32 and a partial one; 13 outputs: a full tile of 12 and one.
  MlpT<double> reference({17, 40, 33, 13}, true, rng);
  Mlp mlp({17, 40, 33, 13}, true, rng);
  std::vector<ParamViewT<double>> pd;
  reference.collect("", pd);
  auto pf = float_params(mlp);
  for (std::size_t i = 0; i < pd.size(); ++i) *pf[i].value = pd[i].value->cast<float>();
  const MatrixD x = random_matrix(70, 17, rng), dy = random_matrix(70, 13, rng);
  const Matrix xf = x.cast<float>(), dyf = dy.cast<float>();
  MatrixD dx;
  const MatrixD y = reference.forward(x);
  reference.backward(dy, &dx, true);
  Matrix dxf;
  const Matrix yf = mlp.forward(xf);
  mlp.backward(dyf, &dxf, true);
  EXPECT_LT((yf.cast<double>() - y).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((dxf.cast<double>() - dx).cwiseAbs().maxCoeff(), 1e-5);
  for (std::size_t i = 0; i < pd.size(); ++i)
    EXPECT_LT((pf[i].grad->cast<double>() - *pd[i].grad).cwiseAbs().maxCoeff(), 1e-4) << pf[i].name;

  // Three parts of 23, 23 and 24 rows into slots 0, 1, 2.
  const Matrix whole_y = yf, whole_dx = dxf;
  std::vector<Matrix> whole_grads;
  for (auto& p : pf) whole_grads.push_back(*p.grad);
  mlp.set_gradient_slots(3);
  mlp.set_input(xf);
  for (int part = 0; part < 3; ++part) mlp.forward_rows(split_rows(70, part, 3));
  EXPECT_EQ(mlp.output(), whole_y);
  Matrix parts_dx;
  mlp.prepare_backward(&parts_dx);
  for (int part = 2; part >= 0; --part)
    mlp.backward_rows(dyf, &parts_dx, true, split_rows(70, part, 3), part);
  mlp.add_gradient_slots();
  EXPECT_EQ(parts_dx, whole_dx);
  for (std::size_t i = 0; i < pf.size(); ++i)
    EXPECT_LT((*pf[i].grad - whole_grads[i]).cwiseAbs().maxCoeff(), 1e-5) << pf[i].name;
}

TEST(Gfwn, FloatMatchesDoubleAndPartsMatchTheWholeBatch) {
  std::mt19937_64 rng(25);
  GfwnT<double> reference(64, 4, 2, rng);
  Gfwn gfwn(64, 4, 2, rng);
  std::vector<ParamViewT<double>> pd;
  reference.collect("", pd);
  *pd[0].value = random_matrix(1, 16, rng);
  *pd[1].value = random_matrix(1, 16, rng, 0.3);
  reference.gamma(0, 0) = 0.8;
  auto pf = float_params(gfwn);
  for (std::size_t i = 0; i < pd.size(); ++i) *pf[i].value = pd[i].value->cast<float>();
  const MatrixD x = random_matrix(300, 64, rng, 2.0), dy = random_matrix(300, 64, rng);
  const Matrix xf = x.cast<float>(), dyf = dy.cast<float>();
  MatrixD y, dx;
  reference.forward(x, y);
  reference.backward(dy, &dx, true);
  Matrix yf, dxf;
  gfwn.forward(xf, yf);
  gfwn.backward(dyf, &dxf, true);
  EXPECT_LT((yf.cast<double>() - y).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((dxf.cast<double>() - dx).cwiseAbs().maxCoeff(), 1e-4);
  for (std::size_t i = 0; i < pd.size(); ++i)
    EXPECT_LT((pf[i].grad->cast<double>() - *pd[i].grad).cwiseAbs().maxCoeff(), 2e-3)
        << pf[i].name;

  // Cut in two at row 150: the fused passes' vectorised exp and rsqrt may round a row's last
  // bit differently where it falls elsewhere in its block of rows, so the parts agree to float
  // rounding; cut at row 128 of 256 (the agents' cuts fall on the blocks), bit for bit.
  for (const Eigen::Index rows : {300, 256}) {
    const Matrix x_part = xf.topRows(rows), dy_part = dyf.topRows(rows);
    Matrix whole_y, whole_dx;
    gfwn.forward(x_part, whole_y);
    gfwn.backward(dy_part, &whole_dx, true);
    std::vector<Matrix> whole_grads;
    for (auto& p : pf) whole_grads.push_back(*p.grad);
    gfwn.set_gradient_slots(2);
    Matrix parts_y, parts_dx(rows, 64);
    gfwn.resize(x_part, parts_y);
    for (int part = 0; part < 2; ++part)
      gfwn.forward_rows(x_part, parts_y, split_rows(rows, part, 2));
    for (int part = 0; part < 2; ++part)
      gfwn.backward_rows(dy_part, &parts_dx, true, split_rows(rows, part, 2), part);
    gfwn.add_gradient_slots();
    if (rows == 256) {
      EXPECT_EQ(parts_y, whole_y);
      EXPECT_EQ(parts_dx, whole_dx);
    }
    EXPECT_LT((parts_y - whole_y).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((parts_dx - whole_dx).cwiseAbs().maxCoeff(), 1e-6);
    for (std::size_t i = 0; i < pf.size(); ++i)
      EXPECT_LT((*pf[i].grad - whole_grads[i]).cwiseAbs().maxCoeff(),
                1e-5 * std::max(1.0f, whole_grads[i].cwiseAbs().maxCoeff()))
          << pf[i].name << ", " << rows << " rows";
  }
}

// An update's actor forward covers s' and s, and only s goes through backward: rows not kept
// for backward give the same output, and the kept rows the same gradients, bit for bit, as when
// every row is kept.
TEST(Gfwn, RowsNotKeptForBackwardChangeNoResult) {
  std::mt19937_64 rng(31);
  Gfwn gfwn(64, 4, 2, rng);
  auto params = float_params(gfwn);
  *params[0].value = random_matrix(1, 16, rng).cast<float>();
  *params[1].value = random_matrix(1, 16, rng, 0.3).cast<float>();
  gfwn.set_gradient_slots(2);
  const Matrix x = random_matrix(512, 64, rng, 2.0).cast<float>();
  const Matrix dy = random_matrix(512, 64, rng).cast<float>();
  const auto run = [&](bool keep_all, Matrix& y, Matrix& dx) {
    dx.setZero(512, 64);
    gfwn.resize(x, y);
    if (!keep_all) gfwn.keep_for_backward({256, 512});
    for (int part = 0; part < 4; ++part) gfwn.forward_rows(x, y, split_rows(512, part, 4));
    for (int part = 0; part < 2; ++part)
      gfwn.backward_rows(dy, &dx, true, {256 + 128 * part, 384 + 128 * part}, part);
    gfwn.add_gradient_slots();
    std::vector<Matrix> grads;
    for (auto& p : params) grads.push_back(*p.grad);
    return grads;
  };
  Matrix y_all, dx_all, y_kept, dx_kept;
  const auto grads_all = run(true, y_all, dx_all);
  const auto grads_kept = run(false, y_kept, dx_kept);
  EXPECT_EQ(y_kept, y_all);
  EXPECT_EQ(dx_kept, dx_all);
  EXPECT_GT(dx_all.bottomRows(256).cwiseAbs().maxCoeff(), 0.0f);
  for (std::size_t i = 0; i < params.size(); ++i) {
    EXPECT_EQ(grads_kept[i], grads_all[i]) << params[i].name;
    EXPECT_GT(grads_all[i].cwiseAbs().maxCoeff(), 0.0f) << params[i].name;
  }

  // A backward over a row that was not kept is refused, as is a range outside the batch.
  gfwn.resize(x, y_kept);
  gfwn.keep_for_backward({256, 512});
  gfwn.forward_rows(x, y_kept, {0, 512});
  EXPECT_THROW(gfwn.backward_rows(dy, &dx_kept, true, {200, 300}, 0), std::logic_error);
  EXPECT_THROW(gfwn.keep_for_backward({0, 513}), std::invalid_argument);
  EXPECT_THROW(gfwn.keep_for_backward({-1, 10}), std::invalid_argument);
}

TEST(Gfwn, OutputWithUniformWeightsIsTwiceGammaTimesNormalised) {
  std::mt19937_64 rng(7);
  GfwnT<double> gfwn(8, 2, 1, rng);
  std::vector<ParamViewT<double>> params;
  gfwn.collect("", params);
  // Zero branch weights and biases: each softmax is uniform 1/c = 1/4.
  for (int i = 2; i < 4; ++i) params[i].value->setZero();
  gfwn.gamma(0, 0) = 2.0;
  MatrixD x(1, 8);
  x << 1, 2, 3, 4, 5, 5, 5, 5;
  MatrixD y;
  gfwn.forward(x, y);
  // Group 1: mean 2.5, variance 1.25. y = 2 * (1/4 + 1/4) * (x - 2.5)/sqrt(1.25 + 1e-5).
  EXPECT_NEAR(y(0, 0), (1 - 2.5) / std::sqrt(1.25 + 1e-5), 1e-12);
  EXPECT_NEAR(y(0, 3), (4 - 2.5) / std::sqrt(1.25 + 1e-5), 1e-12);
  EXPECT_EQ(y(0, 5), 0.0);  // constant group
}

TEST(Gfwn, SixteenGroupsCollapseToZero) {
  // The paper's K = 16 with norm_groups = K: 256/16 = 16 channels per group, GroupNorm with
  // 16 groups -> one channel per statistic, every normalised value 0 (Fig. 9's collapse).
  std::mt19937_64 rng(8);
  Gfwn gfwn(256, 16, 16, rng);
  std::mt19937_64 data_rng(9);
  Matrix x = random_matrix(5, 256, data_rng).cast<float>();
  Matrix y;
  gfwn.forward(x, y);
  EXPECT_EQ(y.cwiseAbs().maxCoeff(), 0.0f);
  // With norm_groups = 1 the same K keeps information.
  Gfwn separate(256, 16, 1, rng);
  separate.forward(x, y);
  EXPECT_GT(y.cwiseAbs().maxCoeff(), 0.01f);
}

TEST(Gfwn, RejectsGroupCountsThatDoNotDivide) {
  std::mt19937_64 rng(10);
  EXPECT_THROW(Gfwn(256, 3, 3, rng), std::invalid_argument);
  EXPECT_THROW(Gfwn(256, 4, 3, rng), std::invalid_argument);
  EXPECT_NO_THROW(Gfwn(256, 8, 8, rng));
}

TEST(Mlp, GradientCheckThroughReluStack) {
  std::mt19937_64 rng(11);
  MlpT<double> mlp({4, 7, 6, 3}, false, rng);
  MatrixD x = random_matrix(5, 4, rng);
  const MatrixD r = random_matrix(5, 3, rng);
  MatrixD dx;
  auto loss = [&] { return weighted_sum(mlp.forward(x), r); };
  loss();
  mlp.backward(r, &dx, true);
  expect_gradient(x, loss, dx, "Mlp dx");
  std::vector<ParamViewT<double>> params;
  mlp.collect("", params);
  ASSERT_EQ(params.size(), 6u);
  for (auto& p : params) {
    const MatrixD analytic = *p.grad;
    expect_gradient(*p.value, loss, analytic, p.name.c_str());
  }
  EXPECT_EQ(mlp.macs_per_sample(), 4 * 7 + 7 * 6 + 6 * 3);
}

}  // namespace
}  // namespace fragaria::rl::nn
