// The live-parameter panel, made from the real settings' declarations and a run's values:
// every live setting appears, checked with the trainer's own validator, K restricted to the
// values the GFWN rule allows, apply/revert, and the DL2 schedule lambda(t) = max(0,
// lambda0 (1 - t/T)) (paper Eq. 18).
#include <gtest/gtest.h>

#include "app/tui/keys.h"
#include "app/tui/params_panel.h"
#include "rl/experiment/experiment_config.h"

namespace fragaria::app::tui {
namespace {

int field_index(const ParamPanel& p, const std::string& key) {
  for (int i = 0; i < static_cast<int>(p.fields.size()); ++i) {
    if (p.fields[i].key == key) return i;
  }
  return -1;
}

// What a session gives the panel: the run's settings and the trainer's check (the same as
// Trainer::check_change: a live change checked against the settings of the run).
ParamPanel panel_for(const rl::ExperimentConfig& config) {
  return make_param_panel(rl::describe_settings(config),
                          [config](const std::string& key, const std::string& text) {
                            rl::BoundConfig b(config);
                            rl::finish_config(b);  // the variant's flags, as a run has them
                            const auto problem = b.settings.live_problem(key, text, "");
                            return problem ? problem->expected : std::string();
                          });
}

rl::ExperimentConfig drfw() {
  return rl::ExperimentConfig{};  // drfw-tqc, the paper's 4 x 256 networks
}

TEST(ParamsPanel, EveryLiveSettingHasAFieldAndNothingElseHas) {
  const ParamPanel p = panel_for(drfw());
  int live = 0;
  for (const auto& s : rl::describe_settings(drfw())) {
    EXPECT_EQ(field_index(p, s.key) >= 0, s.live) << s.key;
    live += s.live ? 1 : 0;
  }
  EXPECT_EQ(static_cast<int>(p.fields.size()), live);
  EXPECT_GE(live, 33);  // [reward] 22, [grasp] 7, K, lambda0, T, the learning rate
  const ParamField& radius = p.fields[field_index(p, "grasp.grasp_radius_m")];
  EXPECT_EQ(radius.label, "grasp radius");
  EXPECT_EQ(radius.unit, "m");
  EXPECT_EQ(radius.range, "above 0 and at most 1 m");
  EXPECT_EQ(radius.applied, "0.08");
}

TEST(ParamsPanel, ChecksWithTheTrainersValidator) {
  ParamPanel p = panel_for(drfw());
  const auto error_of = [&](const std::string& key, const std::string& text) {
    ParamField& f = p.fields[field_index(p, key)];
    f.text = text;
    return p.check(key, text);
  };
  EXPECT_EQ(error_of("gfwn.groups", "8"), "");
  EXPECT_EQ(error_of("gfwn.groups", "32"),
            "expected K dividing agent.hidden_units = 256 and gfwn.norm_groups (0: K) dividing "
            "256 / K: with norm_groups = 0, K is one of 1, 2, 4, 8, 16; with K = 32, "
            "norm_groups is one of 1, 2, 4, 8");
  EXPECT_EQ(error_of("reward.delta1", "1e-3"), "");
  EXPECT_EQ(error_of("reward.delta1", "-5"), "expected 0 to 10000");
  EXPECT_EQ(error_of("reward.delta1", "0x10"),
            "expected a number (decimal or scientific notation, e.g. 80 or 1e-3)");
  EXPECT_EQ(error_of("reward.delta1", "inf"),
            "expected a number (decimal or scientific notation, e.g. 80 or 1e-3)");
  EXPECT_EQ(error_of("reward.d_phi_m", "11"), "expected 0 to 10 m");
  EXPECT_EQ(error_of("dl2.horizon_steps", "1.5"), "expected a whole number from 1 to 1e+09 steps");
  EXPECT_EQ(error_of("dl2.horizon_steps", "1e+05"), "");  // however a whole number is written
  EXPECT_EQ(error_of("agent.learning_rate", "0"), "expected above 0 and at most 1");
  EXPECT_EQ(error_of("grasp.grasp_radius_m", "0.12"), "");
}

TEST(ParamsPanel, TheRunsOwnValuesAreValid) {
  const ParamPanel p = panel_for(drfw());
  for (const auto& f : p.fields) {
    EXPECT_EQ(f.error, "") << f.key << " = " << f.text;
    if (f.unavailable.empty()) EXPECT_EQ(p.check(f.key, f.applied), "") << f.key;
  }
}

TEST(ParamsPanel, PartsTheVariantLacksAreNotOffered) {
  rl::ExperimentConfig tqc;
  tqc.train.algo = "tqc";
  ParamPanel p = panel_for(tqc);
  const int k = field_index(p, "gfwn.groups"), lambda0 = field_index(p, "dl2.lambda0");
  EXPECT_EQ(p.fields[k].unavailable,
            "n/a: does not apply to tqc (only when gfwn.enabled = true)");
  EXPECT_EQ(p.fields[lambda0].unavailable,
            "n/a: does not apply to tqc (only when dl2.enabled = true)");
  EXPECT_TRUE(p.fields[field_index(p, "reward.delta1")].unavailable.empty());
  p.focused = k;
  panel_cycle_choice(p, 1);
  p.focused = lambda0;
  panel_type(p, '5');
  EXPECT_FALSE(p.fields[k].pending());
  EXPECT_FALSE(p.fields[lambda0].pending());
  std::string error;
  EXPECT_TRUE(panel_pending_changes(p, &error).empty());
  // The run's settings say what applies: for tqc+dl2, lambda0 does and K does not.
  rl::ExperimentConfig dl2;
  dl2.train.algo = "tqc+dl2";
  panel_update(p, rl::describe_settings(dl2));
  EXPECT_FALSE(p.fields[k].unavailable.empty());
  EXPECT_TRUE(p.fields[lambda0].unavailable.empty());
}

TEST(ParamsPanel, KIsOfferedOnlyTheValuesTheRuleAllows) {
  ParamPanel p = panel_for(drfw());
  const int k = field_index(p, "gfwn.groups");
  EXPECT_EQ(p.fields[k].choices, (std::vector<std::string>{"1", "2", "4", "8", "16"}));
  p.focused = k;
  panel_cycle_choice(p, 1);
  EXPECT_EQ(p.fields[k].text, "8");
  panel_cycle_choice(p, -1);
  panel_cycle_choice(p, -1);
  EXPECT_EQ(p.fields[k].text, "2");
  for (int i = 0; i < 20; ++i) panel_cycle_choice(p, 1);
  EXPECT_EQ(p.fields[k].text, "16");  // stops at the end
  // With 128 units and norm_groups 2, K may be 1 to 64 where 2 divides 128 / K.
  rl::ExperimentConfig c = drfw();
  c.agent.common.hidden_units = 128;
  c.agent.gfwn.norm_groups = 2;
  const ParamPanel q = panel_for(c);
  EXPECT_EQ(q.fields[field_index(q, "gfwn.groups")].choices,
            (std::vector<std::string>{"1", "2", "4", "8", "16", "32", "64"}));
  // Booleans are offered as their two values.
  EXPECT_EQ(q.fields[field_index(q, "reward.touch_picks_ripe")].choices,
            (std::vector<std::string>{"false", "true"}));
}

TEST(ParamsPanel, TypingValidatesAsItGoes) {
  ParamPanel p = panel_for(drfw());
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

TEST(ParamsPanel, ApplyIsAllOrNothingAndRevertRestores) {
  ParamPanel p = panel_for(drfw());
  p.focused = field_index(p, "reward.delta1");
  p.fields[p.focused].text.clear();
  for (char c : std::string("80")) panel_type(p, c);
  p.fields[field_index(p, "gfwn.groups")].text = "16";
  std::string error;
  auto changes = panel_pending_changes(p, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0], (std::pair<std::string, std::string>{"reward.delta1", "80"}));
  EXPECT_EQ(changes[1], (std::pair<std::string, std::string>{"gfwn.groups", "16"}));

  // One invalid pending field blocks the whole set.
  p.focused = field_index(p, "reward.delta2");
  p.fields[p.focused].text.clear();
  for (char c : std::string("-3")) panel_type(p, c);
  EXPECT_TRUE(panel_pending_changes(p, &error).empty());
  EXPECT_EQ(error, "delta2 (height) = -3: expected 0 to 10000");

  panel_revert(p);
  EXPECT_EQ(p.fields[field_index(p, "reward.delta1")].text, "100.0");  // the applied value
  EXPECT_EQ(*panel_value(p, "reward.delta1", false), 100.0);
  EXPECT_TRUE(panel_pending_changes(p, &error).empty());
}

TEST(ParamsPanel, FollowsWhatTheTrainerApplied) {
  ParamPanel p = panel_for(drfw());
  const int d1 = field_index(p, "reward.delta1");
  const int d2 = field_index(p, "reward.delta2");
  const int k = field_index(p, "gfwn.groups");
  // Sent as "250"; the trainer runs 250.0: the same number, so nothing looks pending.
  p.fields[d1].text = "250";
  panel_sync_applied(p, "reward.delta1", "250.0");
  EXPECT_EQ(p.fields[d1].applied, "250.0");
  EXPECT_FALSE(p.fields[d1].pending());
  // A schedule changed delta2 while the field was untouched: the field shows it.
  rl::ExperimentConfig c = drfw();
  c.env.reward.delta2 = 90;
  panel_update(p, rl::describe_settings(c));
  EXPECT_EQ(p.fields[d2].text, "90.0");
  // K is being edited to 16 when the trainer reports 8: the typed value stays pending.
  p.fields[k].text = "16";
  panel_sync_applied(p, "gfwn.groups", "8");
  EXPECT_EQ(p.fields[k].applied, "8");
  EXPECT_EQ(p.fields[k].text, "16");
  EXPECT_TRUE(p.fields[k].pending());
  panel_sync_applied(p, "no.such_key", "1");  // ignored
}

TEST(ParamsPanel, SentUntilConfirmedOrRefused) {
  ParamPanel p = panel_for(drfw());
  const int lr = field_index(p, "agent.learning_rate");
  const int k = field_index(p, "gfwn.groups");
  p.fields[lr].text = "0.001";
  p.fields[k].text = "8";
  panel_mark_sent(p, {{"agent.learning_rate", "0.001"}, {"gfwn.groups", "8"}});
  EXPECT_EQ(p.fields[lr].sent, "0.001");
  EXPECT_EQ(p.fields[lr].applied, "3e-04");  // not applied until the trainer says so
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
