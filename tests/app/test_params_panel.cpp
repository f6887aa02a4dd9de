// The live-parameter panel: validation as typed, K restricted to divisors, apply/revert,
// and the DL2 schedule lambda(t) = max(0, lambda0 (1 - t/T)) (paper Eq. 18).
#include <gtest/gtest.h>

#include "app/tui/keys.h"
#include "app/tui/params_panel.h"

namespace fragaria::app::tui {
namespace {

int field_index(const ParamPanel& p, const std::string& key) {
  for (int i = 0; i < static_cast<int>(p.fields.size()); ++i) {
    if (p.fields[i].key == key) return i;
  }
  return -1;
}

TEST(ParamsPanel, DivisorsOfTheLayerWidth) {
  EXPECT_EQ(divisors(256), (std::vector<int>{1, 2, 4, 8, 16, 32, 64, 128, 256}));
  EXPECT_EQ(divisors(12), (std::vector<int>{1, 2, 3, 4, 6, 12}));
}

TEST(ParamsPanel, ValidatesEachKey) {
  EXPECT_EQ(validate_param("gfwn.groups", "8", 256), "");
  EXPECT_NE(validate_param("gfwn.groups", "3", 256), "");
  EXPECT_NE(validate_param("gfwn.groups", "512", 256), "");
  EXPECT_NE(validate_param("gfwn.groups", "4.0", 256), "");
  EXPECT_EQ(validate_param("gfwn.groups", "3", 12), "");  // divides 12
  EXPECT_EQ(validate_param("reward.delta1", "1e-3", 256), "");
  EXPECT_NE(validate_param("reward.delta1", "1e-", 256), "");
  EXPECT_NE(validate_param("reward.delta1", "12x", 256), "");
  EXPECT_NE(validate_param("reward.delta1", "", 256), "");
  EXPECT_NE(validate_param("reward.delta2", "-1", 256), "");
  EXPECT_EQ(validate_param("reward.d_phi_m", "0", 256), "");
  EXPECT_NE(validate_param("dl2.horizon_steps", "0", 256), "");
  EXPECT_EQ(validate_param("dl2.horizon_steps", "50000", 256), "");
  EXPECT_NE(validate_param("agent.learning_rate", "0", 256), "");
  EXPECT_NE(validate_param("agent.learning_rate", "1.5", 256), "");
  EXPECT_EQ(validate_param("agent.learning_rate", "0.001", 256), "");
  // The message lists the allowed K.
  EXPECT_NE(validate_param("gfwn.groups", "3", 256).find("1, 2, 4, 8, 16, 32, 64, 128, 256"),
            std::string::npos);
}

TEST(ParamsPanel, RefusesWhatNoRunCouldUse) {
  EXPECT_EQ(validate_param("dl2.horizon_steps", "1.5", 256), "T is a whole number of steps");
  EXPECT_EQ(validate_param("dl2.horizon_steps", "0x10", 256), "T is a whole number of steps");
  EXPECT_EQ(validate_param("dl2.horizon_steps", "2000000000", 256), "T must be 1 to 1e9 steps");
  // As a run's settings print it.
  EXPECT_EQ(validate_param("dl2.horizon_steps", "1e+05", 256), "");
  EXPECT_EQ(validate_param("reward.delta1", "0x10", 256), "a number is expected");
  EXPECT_EQ(validate_param("reward.delta1", "inf", 256), "a number is expected");
  EXPECT_EQ(validate_param("reward.delta3", "1e400", 256), "out of range");
  EXPECT_EQ(validate_param("reward.delta2", "1e300", 256), "must be <= 1e+06");
  EXPECT_EQ(validate_param("reward.delta2", "1000000", 256), "");
  EXPECT_EQ(validate_param("reward.d_phi_m", "11", 256), "must be <= 10");
  EXPECT_EQ(validate_param("dl2.lambda0", "2", 256), "must be <= 1");
}

TEST(ParamsPanel, TheRunsOwnValuesAreValid) {
  // As a run's settings print them (`fragaria train --list-settings`): a resumed run's panel
  // starts without errors.
  const ParamPanel p = make_param_panel(
      256, {{"reward.delta1", "100.0"}, {"reward.delta2", "150.0"}, {"reward.delta3", "20.0"},
            {"reward.d_phi_m", "0.3"}, {"gfwn.groups", "4"}, {"dl2.lambda0", "0.001"},
            {"dl2.horizon_steps", "1e+05"}, {"agent.learning_rate", "3e-04"}});
  for (const auto& f : p.fields) EXPECT_EQ(f.error, "") << f.key << " = " << f.text;
}

TEST(ParamsPanel, PartsTheVariantLacksAreNotOffered) {
  ParamPanel p = make_param_panel(256);
  panel_mark_unavailable(p, "tqc", false, false);
  const int k = field_index(p, "gfwn.groups"), lambda0 = field_index(p, "dl2.lambda0");
  EXPECT_NE(p.fields[k].unavailable.find("no GFWN layer"), std::string::npos);
  EXPECT_NE(p.fields[lambda0].unavailable.find("no DL2 term"), std::string::npos);
  EXPECT_TRUE(p.fields[field_index(p, "reward.delta1")].unavailable.empty());
  p.focused = k;
  panel_cycle_choice(p, 1);
  p.focused = lambda0;
  panel_type(p, '5');
  EXPECT_FALSE(p.fields[k].pending());
  EXPECT_FALSE(p.fields[lambda0].pending());
  std::string error;
  EXPECT_TRUE(panel_pending_changes(p, &error).empty());
  panel_mark_unavailable(p, "drfw-tqc", true, true);
  EXPECT_TRUE(p.fields[k].unavailable.empty());
  panel_mark_unavailable(p, "tqc+dl2", false, true);
  EXPECT_FALSE(p.fields[k].unavailable.empty());
  EXPECT_TRUE(p.fields[lambda0].unavailable.empty());
}

TEST(ParamsPanel, DefaultsAreThePapersValues) {
  const ParamPanel p = make_param_panel(256);
  EXPECT_EQ(p.fields[field_index(p, "reward.delta1")].applied, "100");
  EXPECT_EQ(p.fields[field_index(p, "reward.delta2")].applied, "150");
  EXPECT_EQ(p.fields[field_index(p, "reward.delta3")].applied, "20");
  EXPECT_EQ(p.fields[field_index(p, "reward.d_phi_m")].applied, "0.3");
  EXPECT_EQ(p.fields[field_index(p, "gfwn.groups")].applied, "4");
  EXPECT_EQ(p.fields[field_index(p, "dl2.horizon_steps")].applied, "100000");
  EXPECT_EQ(p.fields[field_index(p, "gfwn.groups")].choices.size(), 9u);
}

TEST(ParamsPanel, InitialValuesFromTheRun) {
  const ParamPanel p = make_param_panel(128, {{"reward.delta1", "80"}, {"gfwn.groups", "8"}});
  EXPECT_EQ(p.fields[field_index(p, "reward.delta1")].applied, "80");
  EXPECT_EQ(p.fields[field_index(p, "gfwn.groups")].text, "8");
  EXPECT_EQ(p.fields[field_index(p, "gfwn.groups")].choices.back(), "128");
}

TEST(ParamsPanel, TypingValidatesAsItGoes) {
  ParamPanel p = make_param_panel(256);
  p.focused = field_index(p, "reward.delta1");
  p.fields[p.focused].text.clear();
  panel_type(p, '1');
  EXPECT_EQ(p.fields[p.focused].error, "");
  panel_type(p, 'e');
  EXPECT_NE(p.fields[p.focused].error, "");  // "1e" is not a number yet
  panel_type(p, '2');
  EXPECT_EQ(p.fields[p.focused].error, "");
  EXPECT_EQ(p.fields[p.focused].text, "1e2");
  panel_type(p, key::kBackspace);
  EXPECT_EQ(p.fields[p.focused].text, "1e");
  EXPECT_NE(p.fields[p.focused].error, "");
}

TEST(ParamsPanel, CyclesKThroughDivisorsOnly) {
  ParamPanel p = make_param_panel(256);
  p.focused = field_index(p, "gfwn.groups");
  panel_cycle_choice(p, 1);
  EXPECT_EQ(p.fields[p.focused].text, "8");
  panel_cycle_choice(p, -1);
  panel_cycle_choice(p, -1);
  EXPECT_EQ(p.fields[p.focused].text, "2");
  for (int i = 0; i < 20; ++i) panel_cycle_choice(p, 1);
  EXPECT_EQ(p.fields[p.focused].text, "256");  // stops at the end
}

TEST(ParamsPanel, ApplyIsAllOrNothingAndRevertRestores) {
  ParamPanel p = make_param_panel(256);
  p.fields[field_index(p, "reward.delta1")].text = "80";
  p.fields[field_index(p, "gfwn.groups")].text = "16";
  std::string error;
  auto changes = panel_pending_changes(p, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0], (std::pair<std::string, std::string>{"reward.delta1", "80"}));
  EXPECT_EQ(changes[1], (std::pair<std::string, std::string>{"gfwn.groups", "16"}));

  // One invalid pending field blocks the whole set.
  auto& d2 = p.fields[field_index(p, "reward.delta2")];
  d2.text = "-3";
  d2.error = validate_param(d2.key, d2.text, 256);
  EXPECT_TRUE(panel_pending_changes(p, &error).empty());
  EXPECT_NE(error.find("delta2"), std::string::npos);

  d2.text = d2.applied;
  d2.error.clear();
  changes = panel_pending_changes(p, &error);
  panel_mark_applied(p, changes);
  EXPECT_EQ(p.fields[field_index(p, "reward.delta1")].applied, "80");
  EXPECT_TRUE(panel_pending_changes(p, &error).empty());

  p.fields[field_index(p, "reward.delta1")].text = "70";
  panel_revert(p);
  EXPECT_EQ(p.fields[field_index(p, "reward.delta1")].text, "80");  // the last applied
  EXPECT_EQ(*panel_value(p, "reward.delta1", false), 80.0);
}

TEST(ParamsPanel, FollowsWhatTheTrainerApplied) {
  ParamPanel p = make_param_panel(256);
  const int d1 = field_index(p, "reward.delta1");
  const int d2 = field_index(p, "reward.delta2");
  const int k = field_index(p, "gfwn.groups");
  // Sent as "250"; the trainer logs 250.0: the same number, so nothing looks pending.
  p.fields[d1].text = "250";
  panel_sync_applied(p, "reward.delta1", "250.0");
  EXPECT_EQ(p.fields[d1].applied, "250.0");
  EXPECT_FALSE(p.fields[d1].pending());
  // A schedule changed delta2 while the field was untouched: the field shows it.
  panel_sync_applied(p, "reward.delta2", "90");
  EXPECT_EQ(p.fields[d2].text, "90");
  // K is being edited to 16 when the trainer reports 8: the typed value stays pending.
  p.fields[k].text = "16";
  panel_sync_applied(p, "gfwn.groups", "8");
  EXPECT_EQ(p.fields[k].applied, "8");
  EXPECT_EQ(p.fields[k].text, "16");
  EXPECT_TRUE(p.fields[k].pending());
  panel_sync_applied(p, "no.such_key", "1");  // ignored
}

TEST(ParamsPanel, SentUntilConfirmedOrRefused) {
  ParamPanel p = make_param_panel(256);
  const int lr = field_index(p, "agent.learning_rate");
  const int k = field_index(p, "gfwn.groups");
  p.fields[lr].text = "0.001";
  p.fields[k].text = "8";
  panel_mark_sent(p, {{"agent.learning_rate", "0.001"}, {"gfwn.groups", "8"}});
  EXPECT_EQ(p.fields[lr].sent, "0.001");
  EXPECT_EQ(p.fields[lr].applied, "0.0003");  // not applied until the log says so
  panel_sync_applied(p, "agent.learning_rate", "0.001");
  EXPECT_EQ(p.fields[lr].sent, "");
  EXPECT_EQ(p.fields[lr].applied, "0.001");
  panel_refused(p, "gfwn.groups");
  EXPECT_EQ(p.fields[k].sent, "");
  EXPECT_EQ(p.fields[k].applied, "4");
  EXPECT_TRUE(p.fields[k].pending());
}

TEST(ParamsPanel, Dl2ScheduleEquation18) {
  // Hand values: lambda0 = 1e-3, T = 1e5.
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 1e5, 0), 1e-3);
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 1e5, 25'000), 7.5e-4);
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 1e5, 100'000), 0.0);
  EXPECT_DOUBLE_EQ(dl2_lambda(1e-3, 1e5, 219'780), 0.0);  // clipped at 0, never negative
}

}  // namespace
}  // namespace fragaria::app::tui
