// The settings view and its one validator, on small structs declared the way the project's
// parameter structs are (sim/input/setting.h).
#include "sim/input/settings.h"

#include <gtest/gtest.h>

#include <string>

namespace fragaria::input {
namespace {

struct Reward {
  double delta1 = 100.0;
  double d_phi = 0.3;
  bool level_gripper = false;
  double level_weight = 0.01;
  template <class V>
  void for_each_field(V& v) {
    v.field("delta1", delta1).range(0.0, 1e4).live().doc("distance weight");
    v.field("d_phi", d_phi).range(0.0, 10.0).unit("m").live();
    v.field("level_gripper", level_gripper);
    v.field("level_weight", level_weight).min(0.0).live().applies_if(level_gripper);
  }
};

struct Net {
  int units = 256;
  int groups = 4;
  std::string noise = "none";
  template <class V>
  void for_each_field(V& v) {
    v.field("units", units).range(1, 4096, "wider layers would not fit");
    v.field("groups", groups).range(1, 4096).live();
    v.field("noise", noise).one_of({"none", "ou"}).variants({"ddpg"});
  }
};

struct Train {
  int epochs = 111;
  std::int64_t seed = 7;
  std::string algo = "tqc";
  template <class V>
  void for_each_field(V& v) {
    v.field("epochs", epochs).range(1, 1e6);
    v.field("seed", seed).min(0);
    v.field("algo", algo).one_of({"tqc", "ddpg"}).selects_variant();
  }
};

struct Fixture : ::testing::Test {
  Reward reward;
  Net net;
  Train train;
  Settings settings;
  void SetUp() override {
    settings.section("train", train);
    settings.section("reward", reward);
    settings.section("net", net);
    settings.rule({"net.groups", "net.units"}, [this] {
      return net.units % net.groups == 0
                 ? std::string()
                 : "expected a divisor of net.units = " + std::to_string(net.units);
    });
  }
  std::string refusal(const std::string& key, const std::string& value) {
    try {
      settings.set(key, value, "--set");
    } catch (const SettingError& e) {
      return e.what();
    }
    return "accepted";
  }
};

TEST_F(Fixture, SetParsesEachType) {
  settings.set("reward.delta1", "80.5", "--set");
  settings.set("reward.level_gripper", "true", "--set");
  settings.set("train.epochs", "3", "--set");
  settings.set("train.epochs", "1e2", "--set");  // a whole number in scientific notation
  settings.set("train.algo", "ddpg", "--set");
  EXPECT_DOUBLE_EQ(reward.delta1, 80.5);
  EXPECT_TRUE(reward.level_gripper);
  EXPECT_EQ(train.epochs, 100);
  EXPECT_EQ(train.algo, "ddpg");
  EXPECT_EQ(settings.origin("train.epochs"), "--set");
  EXPECT_EQ(settings.origin("reward.d_phi"), "");
}

TEST_F(Fixture, RefusalsNameOriginKeyValueAndExpectation) {
  EXPECT_EQ(refusal("reward.delta1", "-5"), "--set: reward.delta1 = -5.0: expected 0 to 10000");
  EXPECT_EQ(refusal("reward.delta1", "-1e-9"),
            "--set: reward.delta1 = -1e-09: expected 0 to 10000");
  EXPECT_EQ(refusal("reward.d_phi", "11"), "--set: reward.d_phi = 11.0: expected 0 to 10 m");
  EXPECT_EQ(refusal("reward.delta1", "abc"),
            "--set: reward.delta1 = 'abc': expected a number (decimal or scientific notation, "
            "e.g. 80 or 1e-3)");
  EXPECT_EQ(refusal("reward.delta1", "0x10"),
            "--set: reward.delta1 = '0x10': expected a number (decimal or scientific notation, "
            "e.g. 80 or 1e-3)");
  EXPECT_EQ(refusal("reward.delta1", "nan").substr(0, 33), "--set: reward.delta1 = 'nan': exp");
  EXPECT_EQ(refusal("reward.delta1", "1e999"),
            "--set: reward.delta1 = '1e999': expected a finite number (this one is out of range)");
  EXPECT_EQ(refusal("train.epochs", "2.5"), "--set: train.epochs = '2.5': expected a whole number");
  EXPECT_EQ(refusal("net.units", "100000000"),
            "--set: net.units = 100000000: expected 1 to 4096 (wider layers would not fit)");
  EXPECT_EQ(refusal("reward.level_gripper", "yes"),
            "--set: reward.level_gripper = 'yes': expected true or false");
  EXPECT_EQ(refusal("net.noise", "pink"), "--set: net.noise = \"pink\": expected one of none, ou");
  EXPECT_EQ(refusal("train.seed", "-1"), "--set: train.seed = -1: expected at least 0");
  EXPECT_NE(refusal("reward.nope", "1").find("unknown setting"), std::string::npos);
  // Every refusal keeps the old value.
  EXPECT_EQ(reward.delta1, 100.0);
  EXPECT_EQ(net.units, 256);
  EXPECT_EQ(train.epochs, 111);
}

TEST_F(Fixture, RulesHoldAfterEverySetAndOnceAfterALayer) {
  EXPECT_EQ(refusal("net.groups", "3"), "--set: net.groups = 3: expected a divisor of net.units = 256");
  EXPECT_EQ(net.groups, 4);
  // In a layer, the order of the keys does not matter: the rules are checked at the end.
  settings.assign("net.groups", "3", "cfg.toml:4");
  settings.assign("net.units", "255", "cfg.toml:5");
  EXPECT_NO_THROW(settings.check_rules());
  settings.assign("net.units", "256", "cfg.toml:5");
  try {
    settings.check_rules();
    FAIL();
  } catch (const SettingError& e) {
    EXPECT_EQ(std::string(e.what()), "cfg.toml:4: net.groups = 3: expected a divisor of net.units = 256");
  }
}

TEST_F(Fixture, LiveChangesAreDeclaredAndApplyToTheRun) {
  EXPECT_NO_THROW(settings.set_live("reward.delta1", "50", "the TUI"));
  EXPECT_EQ(reward.delta1, 50.0);
  try {
    settings.set_live("train.epochs", "5", "the TUI");
    FAIL();
  } catch (const SettingError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot change while a run trains (these can: "
                                         "reward.delta1, reward.d_phi, reward.level_weight, "
                                         "net.groups)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(settings.not_applicable("reward.level_weight"),
            "does not apply to tqc (only when reward.level_gripper = true)");
  EXPECT_EQ(settings.not_applicable("net.noise"), "does not apply to tqc (only to ddpg)");
  const auto problem = settings.live_problem("reward.level_weight", "0.5", "the TUI");
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->message(),
            "the TUI: reward.level_weight = '0.5': does not apply to tqc (only when "
            "reward.level_gripper = true)");
  EXPECT_EQ(reward.level_weight, 0.01);
  // live_problem changes nothing when it accepts either.
  EXPECT_FALSE(settings.live_problem("net.groups", "8", "the TUI"));
  EXPECT_EQ(net.groups, 4);
  EXPECT_EQ(settings.origin("net.groups"), "");
}

TEST_F(Fixture, StatesListChoicesTheValidatorAccepts) {
  net.units = 12;
  const auto states = settings.states();
  const SettingState* groups = nullptr;
  for (const auto& s : states) {
    if (s.key == "net.groups") groups = &s;
  }
  ASSERT_NE(groups, nullptr);
  EXPECT_EQ(groups->choices, (std::vector<std::string>{"1", "2", "3", "4", "6", "12"}));
  EXPECT_EQ(groups->range, "1 to 4096");
}

TEST_F(Fixture, TomlRoundTripIsExact) {
  reward.d_phi = 0.1 + 0.2;  // not representable in short decimal
  train.seed = 3;
  const std::string text = settings.to_toml();
  EXPECT_NE(text.find("[train]\nepochs = 111\nseed = 3\nalgo = \"tqc\"\n"), std::string::npos)
      << text;
  Reward r2;
  Net n2;
  Train t2;
  Settings s2;
  s2.section("train", t2);
  s2.section("reward", r2);
  s2.section("net", n2);
  s2.load_toml(text, "mem");
  EXPECT_EQ(r2.d_phi, 0.1 + 0.2);
  EXPECT_EQ(t2.seed, 3);
  EXPECT_EQ(s2.to_toml(), text);
}

TEST_F(Fixture, TomlRefusalsNameFileLineAndKey) {
  auto message = [&](const std::string& text) {
    try {
      settings.load_toml(text, "cfg.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("[reward]\ndelta9 = 1.0\n"),
            "cfg.toml:2: reward.delta9: unknown setting (`fragaria train --list-settings` lists "
            "them)");
  EXPECT_EQ(message("[train]\nepochs = 1.5\n"), "cfg.toml:2: train.epochs = '1.5': expected a whole number");
  EXPECT_EQ(message("[train]\nalgo = 3\n"), "cfg.toml:2: train.algo = 3: expected a quoted string");
  EXPECT_EQ(message("[reward]\ndelta1 = \"80\"\n"),
            "cfg.toml:2: reward.delta1 = \"80\": expected a number (decimal or scientific "
            "notation, e.g. 80 or 1e-3), not a quoted string");
  EXPECT_EQ(message("[reward]\ndelta1 = -5\n"), "cfg.toml:2: reward.delta1 = -5.0: expected 0 to 10000");
  EXPECT_EQ(message("[reward]\ndelta1 = nan\n"),
            "cfg.toml:2: reward.delta1 = 'nan': expected a number (decimal or scientific "
            "notation, e.g. 80 or 1e-3)");
  EXPECT_EQ(message("[net]\nunits = 0x10\n"),
            "cfg.toml:2: net.units = 16: expected a number in decimal or scientific notation "
            "(not hexadecimal, octal or binary)");
  EXPECT_EQ(message("[train\n").substr(0, 11), "cfg.toml:1:");
  EXPECT_EQ(message("[bogus]\nx = 1\n").substr(0, 30), "cfg.toml:1: [bogus]: unknown s");
  EXPECT_EQ(message("x = 1\n"), "cfg.toml:1: x: expected a [x] table of settings");
  // A non-ASCII character outside strings never reaches the parser.
  EXPECT_EQ(message("[reward]\ndelta1 = 0.\xc3\xa2\n").substr(0, 50),
            "cfg.toml:2:12: a character outside ASCII outside a");
  // An integer is accepted for a real setting.
  EXPECT_EQ(message("[reward]\ndelta1 = 90\n"), "no error");
  EXPECT_DOUBLE_EQ(reward.delta1, 90.0);
}

TEST_F(Fixture, ProblemsOfValuesFilledInDirectly) {
  reward.delta1 = -2;
  net.groups = 5;
  const auto problems = settings.problems("scene.toml");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].message(), "scene.toml: reward.delta1 = -2.0: expected 0 to 10000");
  EXPECT_EQ(problems[1].message(),
            "scene.toml: net.groups = 5: expected a divisor of net.units = 256");
}

TEST(SectionHelpers, ProblemsAndTomlOfOneStruct) {
  Reward r;
  r.d_phi = 20;
  const auto problems = section_problems("reward", r);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "reward.d_phi");
  EXPECT_EQ(section_toml("reward", Reward{}),
            "[reward]\ndelta1 = 100.0\nd_phi = 0.3\nlevel_gripper = false\nlevel_weight = 0.01\n");
}

TEST(SplitAssignment, SplitsAndTrims) {
  auto [k, v] = split_assignment(" reward.delta1 = 80 ", "--set");
  EXPECT_EQ(k, "reward.delta1");
  EXPECT_EQ(v, "80");
  EXPECT_THROW(split_assignment("novalue", "--set"), InputError);
  EXPECT_THROW(split_assignment("=3", "--set"), InputError);
}

}  // namespace
}  // namespace fragaria::input
