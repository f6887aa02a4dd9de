// Adam (PyTorch semantics), Polyak averaging and the binary format.
#include "rl/nn/optim.h"

#include "rl/nn/serialize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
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
