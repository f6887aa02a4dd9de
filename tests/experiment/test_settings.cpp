#include "rl/experiment/settings.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace fragaria::rl {
namespace {

struct Reward {
  double delta1 = 100.0;
  double d_phi = 0.3;
  bool level_gripper = false;
  template <class V>
  void for_each_field(V&& v) {
    v("delta1", delta1);
    v("d_phi", d_phi);
    v("level_gripper", level_gripper);
  }
  void validate() const {
    if (delta1 < 0) throw std::invalid_argument("delta1 must be >= 0");
  }
};

struct Train {
  int epochs = 111;
  std::int64_t seed = 7;
  std::string algo = "drfw-tqc";
  template <class V>
  void for_each_field(V&& v) {
    v("epochs", epochs);
    v("seed", seed);
    v("algo", algo);
  }
};

struct Fixture : ::testing::Test {
  Reward reward;
  Train train;
  Settings settings;
  void SetUp() override {
    settings.add_section("train", train);
    settings.add_section("reward", reward);
  }
};

TEST_F(Fixture, SetParsesEachType) {
  settings.set("reward.delta1", "80.5", "--set");
  settings.set("reward.level_gripper", "true", "--set");
  settings.set("train.epochs", "3", "--set");
  settings.set("train.algo", "tqc", "--set");
  EXPECT_DOUBLE_EQ(reward.delta1, 80.5);
  EXPECT_TRUE(reward.level_gripper);
  EXPECT_EQ(train.epochs, 3);
  EXPECT_EQ(train.algo, "tqc");
}

TEST_F(Fixture, BadValuesNameOriginKeyAndValueAndKeepOldValue) {
  try {
    settings.set("train.epochs", "2.5", "--set");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--set: train.epochs = '2.5'"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(train.epochs, 111);
  EXPECT_THROW(settings.set("reward.delta1", "-1", "x"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(reward.delta1, 100.0);  // restored after the validator refused
  EXPECT_THROW(settings.set("reward.nope", "1", "x"), std::invalid_argument);
  EXPECT_THROW(settings.set("reward.delta1", "nan", "x"), std::invalid_argument);
  EXPECT_THROW(settings.set("reward.level_gripper", "yes", "x"), std::invalid_argument);
}

TEST_F(Fixture, TomlRoundTripIsExact) {
  reward.d_phi = 0.1 + 0.2;  // not representable in short decimal
  train.seed = -3;
  const std::string text = settings.to_toml();
  EXPECT_NE(text.find("[train]\nepochs = 111\nseed = -3\nalgo = \"drfw-tqc\"\n"), std::string::npos)
      << text;
  Reward r2;
  Train t2;
  Settings s2;
  s2.add_section("train", t2);
  s2.add_section("reward", r2);
  s2.load_toml_string(text, "mem");
  EXPECT_EQ(r2.d_phi, 0.1 + 0.2);
  EXPECT_EQ(t2.seed, -3);
  EXPECT_EQ(s2.to_toml(), text);
}

TEST_F(Fixture, TomlErrorsNameFileLineAndKey) {
  auto message = [&](const std::string& text) {
    try {
      settings.load_toml_string(text, "cfg.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("[reward]\ndelta9 = 1.0\n").find("cfg.toml:2: reward.delta9"), std::string::npos);
  EXPECT_NE(message("[train]\nepochs = 1.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(message("[train]\nalgo = 3\n").find("expected a quoted string"), std::string::npos);
  EXPECT_NE(message("[train\n").find("cfg.toml:1"), std::string::npos);
  EXPECT_NE(message("[bogus]\nx = 1\n").find("bogus.x"), std::string::npos);
  // An integer is accepted for a float field.
  EXPECT_EQ(message("[reward]\ndelta1 = 90\n"), "no error");
  EXPECT_DOUBLE_EQ(reward.delta1, 90.0);
}

TEST(SplitAssignment, SplitsAndTrims) {
  auto [k, v] = split_assignment(" reward.delta1 = 80 ", "--set");
  EXPECT_EQ(k, "reward.delta1");
  EXPECT_EQ(v, "80");
  EXPECT_THROW(split_assignment("novalue", "--set"), std::invalid_argument);
  EXPECT_THROW(split_assignment("=3", "--set"), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::rl
