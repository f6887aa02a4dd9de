// Adam (PyTorch semantics), Polyak averaging and the binary format.
#include "rl/nn/optim.h"

#include "rl/nn/serialize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>
#include <stdexcept>

namespace fragaria::rl::nn {
namespace {

TEST(Adam, TwoStepsByHand) {
  Matrix p(1, 1), g(1, 1);
  p << 1.0f;
  Adam adam(0.1);
  adam.bind({{"p", &p, &g}});
  // Step 1, g = 0.5: m = 0.05, v = 0.00025, m_hat = 0.5, v_hat = 0.25 -> p -= 0.1 * 0.5 / 0.5.
  g << 0.5f;
  adam.step();
  EXPECT_NEAR(p(0, 0), 0.9f, 1e-6f);
  // Step 2, g = -1: torch.optim.Adam's formula in double.
  g << -1.0f;
  adam.step();
  const double m = 0.9 * 0.05 + 0.1 * -1.0, v = 0.999 * 0.00025 + 0.001 * 1.0;
  const double bc1 = 1 - 0.9 * 0.9, bc2 = 1 - 0.999 * 0.999;
  const double expected = 0.9 - 0.1 / bc1 * m / (std::sqrt(v) / std::sqrt(bc2) + 1e-8);
  EXPECT_NEAR(p(0, 0), expected, 1e-6);
  EXPECT_EQ(adam.step_count(0), 2);
}

TEST(Adam, RebindKeepsStateOfKnownParameters) {
  Matrix a(1, 2), ga(1, 2), b(1, 1), gb(1, 1);
  a.setZero();
  b.setZero();
  ga.setOnes();
  gb.setOnes();
  Adam adam(1e-3);
  adam.bind({{"a", &a, &ga}});
  adam.step();
  adam.bind({{"a", &a, &ga}, {"b", &b, &gb}});
  EXPECT_EQ(adam.step_count(0), 1);
  EXPECT_EQ(adam.step_count(1), 0);
  EXPECT_NEAR(adam.exp_avg(0)(0, 0), 0.1f, 1e-7f);
}

// One gradient slot: step_part over 1, 2 and 3 parts, in any order, against add-then-step()
// on one thread, bit for bit, over three steps. Parameters of 2,500, 1,030 and 7 elements
// (chunks of 1,024, part boundaries inside a parameter), then of 2,048, 1,000 and 24 (in
// three parts, the shares end where a chunk starts, inside a parameter and between two).
TEST(Adam, StepInPartsIsTheStepOfTheSums) {
  std::mt19937 rng(11);
  std::normal_distribution<float> normal;
  const int shapes[2][3][2] = {{{50, 50}, {1030, 1}, {1, 7}}, {{64, 32}, {1000, 1}, {1, 24}}};
  for (int case_ = 0; case_ < 2; ++case_)
  for (int parts = 1; parts <= 3; ++parts) {
    const auto& sizes = shapes[case_];
    std::vector<Matrix> p(3), g(3), slot(3), p_ref(3), g_ref(3);
    for (int i = 0; i < 3; ++i) {
      p[i] = Matrix::NullaryExpr(sizes[i][0], sizes[i][1], [&] { return normal(rng); });
      p_ref[i] = p[i];
    }
    Adam adam(1e-2), reference(1e-2);
    std::vector<ParamView> views, reference_views;
    std::vector<std::vector<Matrix*>> added(1);
    for (int i = 0; i < 3; ++i) {
      views.push_back({"p" + std::to_string(i), &p[i], &g[i]});
      reference_views.push_back({"p" + std::to_string(i), &p_ref[i], &g_ref[i]});
      added[0].push_back(&slot[i]);
    }
    adam.bind(views);
    reference.bind(reference_views);
    for (int step = 0; step < 3; ++step) {
      for (int i = 0; i < 3; ++i) {
        g[i] = Matrix::NullaryExpr(sizes[i][0], sizes[i][1], [&] { return normal(rng); });
        slot[i] = Matrix::NullaryExpr(sizes[i][0], sizes[i][1], [&] { return normal(rng); });
        g_ref[i] = g[i] + slot[i];
      }
      reference.step();
      adam.begin_step();
      for (int part = parts - 1; part >= 0; --part) adam.step_part(part, parts, added);
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(g[i], g_ref[i]) << parts << " parts, parameter " << i;
        ASSERT_EQ(p[i], p_ref[i]) << parts << " parts, parameter " << i;
        ASSERT_EQ(adam.exp_avg(i), reference.exp_avg(i));
        ASSERT_EQ(adam.step_count(i), step + 1);
      }
    }
  }
}

TEST(Adam, StepInPartsChecksTheAddedGradients) {
  Matrix p(1, 1), g(1, 1), s(1, 1);
  Adam adam(1e-3);
  adam.bind({{"p", &p, &g}});
  EXPECT_THROW(adam.step_part(0, 1, {{&s, &s}}), std::invalid_argument);
  Matrix wrong(2, 1);
  EXPECT_THROW(adam.step_part(0, 1, {{&wrong}}), std::invalid_argument);
}

TEST(Polyak, AveragesTowardSource) {
  Matrix s(1, 2), t(1, 2), unused;
  s << 1.0f, -2.0f;
  t << 0.0f, 2.0f;
  const std::vector<ParamView> source{{"x", &s, &unused}}, target{{"x", &t, &unused}};
  polyak_update(source, target, 0.005);
  EXPECT_NEAR(t(0, 0), 0.005f, 1e-7f);
  EXPECT_NEAR(t(0, 1), 0.995f * 2.0f - 0.005f * 2.0f, 1e-6f);
  EXPECT_TRUE(all_finite({{"x", &t, &unused}}));
  t(0, 1) = std::nanf("");
  EXPECT_FALSE(all_finite({{"x", &t, &unused}}));
}

TEST(BinaryFormat, RoundTripAndShapeChecks) {
  Matrix m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  std::mt19937_64 rng(5);
  rng();
  std::stringstream file;
  {
    BinaryWriter w(file, "test");
    w.matrix("m", m);
    w.i64("n", -7);
    w.f64("x", 0.25);
    w.string("s", "hello");
    w.rng("rng", rng);
  }
  const std::string data = file.str();
  {
    std::istringstream in(data);
    BinaryReader r(in, "test");
    Matrix back(2, 3);
    r.matrix("m", back);
    EXPECT_EQ(back, m);
    EXPECT_EQ(r.i64("n"), -7);
    EXPECT_EQ(r.f64("x"), 0.25);
    EXPECT_EQ(r.string("s"), "hello");
    std::mt19937_64 restored;
    r.rng("rng", restored);
    EXPECT_EQ(restored(), rng());
  }
  {
    std::istringstream in(data);
    BinaryReader r(in, "test");
    Matrix wrong(3, 2);
    try {
      r.matrix("m", wrong);
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("2 x 3"), std::string::npos) << e.what();
    }
  }
  {
    std::istringstream in(data);
    BinaryReader r(in, "test");
    Matrix back(2, 3);
    EXPECT_THROW(r.matrix("other", back), std::invalid_argument);
  }
  {
    std::istringstream in(data);
    EXPECT_THROW(BinaryReader(in, "agent"), std::invalid_argument);
  }
  {
    std::string bumped = data;
    bumped[6] = 9;  // version
    std::istringstream in(bumped);
    EXPECT_THROW(BinaryReader(in, "test"), std::invalid_argument);
  }
}

}  // namespace
}  // namespace fragaria::rl::nn
