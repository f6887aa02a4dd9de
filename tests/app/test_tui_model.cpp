// The TUI model: tabs, overlays, the quit question, typing versus global keys, apply,
// new runs and "train on this scene"; and that the help lists every key.
#include <gtest/gtest.h>

#include <algorithm>

#include "app/tui/keys.h"
#include "app/tui/tui_model.h"
#include "rl/experiment/experiment_config.h"

namespace fragaria::app::tui {
namespace {

using Kind = Command::Kind;

// A model with a drfw-tqc run attached: its panel from the real settings, checked with the
// trainer's validator, as a session makes it.
TuiModel with_session() {
  TuiModel m;
  m.has_session = true;
  const rl::ExperimentConfig config;
  m.params = make_param_panel(rl::describe_settings(config),
                              [config](const std::string& key, const std::string& text) {
                                rl::BoundConfig b(config);
                                rl::finish_config(b);
                                const auto problem = b.settings.live_problem(key, text, "");
                                return problem ? problem->expected : std::string();
                              });
  return m;
}

int index_of(const TuiModel& m, const std::string& key) {
  for (int i = 0; i < static_cast<int>(m.params.fields.size()); ++i) {
    if (m.params.fields[i].key == key) return i;
  }
  return -1;
}

std::vector<Command> keys(TuiModel& m, const std::vector<int>& ks) {
  std::vector<Command> out;
  for (int k : ks) {
    for (auto& c : tui_key(m, k)) out.push_back(c);
  }
  return out;
}

TEST(TuiModel, TabCyclesThroughThePanels) {
  TuiModel m;
  EXPECT_EQ(m.tab, Tab::Dashboard);
  tui_key(m, key::kTab);
  EXPECT_EQ(m.tab, Tab::Params);
  tui_key(m, key::kTab);
  EXPECT_EQ(m.tab, Tab::Runs);
  tui_key(m, key::kTab);
  EXPECT_EQ(m.tab, Tab::Dashboard);  // no editor: three tabs
  m.editor = make_scene_editor(sim::SceneSpec{}, "x.toml");
  tui_key(m, key::kBackTab);
  EXPECT_EQ(m.tab, Tab::Scene);
  tui_key(m, key::kTab);
  EXPECT_EQ(m.tab, Tab::Dashboard);
  tui_key(m, 'e');
  EXPECT_EQ(m.tab, Tab::Scene);
}

TEST(TuiModel, QuitAsksWhetherToCheckpoint) {
  TuiModel m = with_session();
  EXPECT_TRUE(tui_key(m, 'q').empty());
  EXPECT_EQ(m.overlay, Overlay::QuitConfirm);
  EXPECT_TRUE(tui_key(m, key::kEscape).empty());
  EXPECT_EQ(m.overlay, Overlay::None);
  tui_key(m, 'q');
  auto c = tui_key(m, 'y');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::Quit);
  EXPECT_TRUE(c[0].checkpoint);
  m.overlay = Overlay::None;
  tui_key(m, 'q');
  c = tui_key(m, 'n');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].checkpoint);
}

TEST(TuiModel, ControlKeysNeedARun) {
  TuiModel none;
  EXPECT_TRUE(tui_key(none, 'p').empty());
  EXPECT_NE(none.status.find("no training run"), std::string::npos);
  TuiModel m = with_session();
  const auto c = keys(m, {'p', 's', 'c', 'r', 'g'});
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].kind, Kind::TogglePause);
  EXPECT_EQ(c[1].kind, Kind::SingleStep);
  EXPECT_EQ(c[2].kind, Kind::Checkpoint);
  EXPECT_EQ(c[3].kind, Kind::RenderFrame);
  EXPECT_EQ(c[4].kind, Kind::GraspPlot);
}

TEST(TuiModel, TypedDelta1AndKAreAppliedTogether) {
  TuiModel m = with_session();
  tui_key(m, key::kTab);  // parameters, delta1 focused
  // Digits start a fresh value; q while typing is text, not quit.
  auto c = keys(m, {'2', '5', 'q'});
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(m.overlay, Overlay::None);
  EXPECT_NE(m.params.fields[0].error, "");
  keys(m, {key::kBackspace, '0', key::kEnter});
  EXPECT_EQ(m.params.fields[0].text, "250");
  EXPECT_EQ(m.params.fields[0].error, "");
  EXPECT_FALSE(m.params.editing);
  // Down (or j) to K.
  for (int i = index_of(m, "reward.delta1"); i < index_of(m, "gfwn.groups"); ++i) {
    tui_key(m, i % 2 ? 'j' : key::kDown);
  }
  EXPECT_EQ(m.params.fields[m.params.focused].key, "gfwn.groups");
  keys(m, {key::kRight});
  EXPECT_EQ(m.params.fields[m.params.focused].text, "8");
  c = tui_key(m, 'a');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::ApplyParams);
  ASSERT_EQ(c[0].changes.size(), 2u);
  EXPECT_EQ(c[0].changes[0], (std::pair<std::string, std::string>{"reward.delta1", "250"}));
  EXPECT_EQ(c[0].changes[1], (std::pair<std::string, std::string>{"gfwn.groups", "8"}));
}

TEST(TuiModel, InvalidValueIsNotApplied) {
  TuiModel m = with_session();
  tui_key(m, key::kTab);
  keys(m, {key::kDown, '-', '3', key::kEnter});  // delta2 = -3
  EXPECT_TRUE(tui_key(m, 'a').empty());
  EXPECT_NE(m.status.find("not applied"), std::string::npos);
  tui_key(m, 'u');  // revert
  EXPECT_EQ(m.params.fields[1].text, "150.0");
  EXPECT_TRUE(tui_key(m, 'a').empty());
  EXPECT_EQ(m.status, "nothing to apply");
}

TEST(TuiModel, EscapeCancelsAnEdit) {
  TuiModel m = with_session();
  tui_key(m, key::kTab);
  keys(m, {key::kEnter, '7', key::kEscape});
  EXPECT_EQ(m.params.fields[0].text, "100.0");
  EXPECT_FALSE(m.params.editing);
}

TEST(TuiModel, NewRunWithAnotherAlgorithm) {
  TuiModel m = with_session();
  tui_key(m, 'n');
  EXPECT_EQ(m.overlay, Overlay::NewRun);
  auto c = keys(m, {key::kDown, key::kEnter});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::NewRun);
  EXPECT_EQ(c[0].algo, "tqc");
  EXPECT_TRUE(c[0].checkpoint);
  EXPECT_EQ(c[0].scene, "");
  EXPECT_EQ(m.overlay, Overlay::None);
}

TEST(TuiModel, NewRunKeepsTheTunedValuesAndTheRun) {
  TuiModel m = with_session();
  panel_sync_applied(m.params, "reward.delta1", "80");
  tui_key(m, 'n');
  auto c = keys(m, {key::kDown, key::kDown, key::kEnter});  // tqc+dl2, values kept
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].algo, "tqc+dl2");
  EXPECT_FALSE(c[0].keep_running);
  ASSERT_FALSE(c[0].changes.empty());
  EXPECT_EQ(c[0].changes[0], (std::pair<std::string, std::string>{"reward.delta1", "80"}));
  // Every field this run can change (not SAC's or DDPG's settings in a drfw-tqc run).
  const auto changeable = std::count_if(m.params.fields.begin(), m.params.fields.end(),
                                        [](const ParamField& f) { return f.unavailable.empty(); });
  EXPECT_EQ(c[0].changes.size(), static_cast<std::size_t>(changeable));
  EXPECT_LT(changeable, static_cast<long>(m.params.fields.size()));
  // v drops the values, g keeps this run going.
  tui_key(m, 'n');
  c = keys(m, {'v', 'g', key::kEnter});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].changes.empty());
  EXPECT_TRUE(c[0].keep_running);
  // Fields the run cannot change (no GFWN: K) are not kept.
  rl::ExperimentConfig sac;
  sac.train.algo = "sac";
  const ParamPanel sac_panel = make_param_panel(rl::describe_settings(sac), {});
  ASSERT_NE(panel_field(sac_panel, "gfwn.groups"), nullptr);
  EXPECT_FALSE(panel_field(sac_panel, "gfwn.groups")->unavailable.empty());
  for (const auto& [key, value] : kept_values(sac_panel)) EXPECT_NE(key, "gfwn.groups");
}

TEST(TuiModel, TrainOnThisScene) {
  TuiModel m;
  sim::SceneSpec s;
  sim::FruitSpec f;
  f.position_m = {0.6, 0.0, 0.3};
  s.fruits = {f};
  m.editor = make_scene_editor(s, "my.toml");
  ASSERT_TRUE(m.editor->problems.empty());
  m.tab = Tab::Scene;
  EXPECT_TRUE(tui_key(m, 't').empty());
  EXPECT_EQ(m.overlay, Overlay::NewRun);
  const auto c = tui_key(m, key::kEnter);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::NewRun);
  EXPECT_EQ(c[0].algo, "drfw-tqc");
  EXPECT_EQ(c[0].scene, "my.toml");
  // A scene with problems is not trained on.
  m.editor->spec.fruits[0].position_m.x() = 3.0;
  editor_recheck(*m.editor);
  EXPECT_TRUE(tui_key(m, 't').empty());
  EXPECT_EQ(m.overlay, Overlay::None);
  EXPECT_NE(m.status.find("problems"), std::string::npos);
}

TEST(TuiModel, EditorKeysReachTheEditor) {
  TuiModel m;
  sim::SceneSpec s;
  s.fruits = {sim::FruitSpec{}};
  m.editor = make_scene_editor(s, "my.toml");
  m.tab = Tab::Scene;
  tui_key(m, key::kUp);
  EXPECT_NEAR(m.editor->spec.fruits[0].position_m.x(), 0.61, 1e-12);
  // Typing a range value does not trigger global keys.
  keys(m, {'m', key::kEnter, 'q'});
  EXPECT_EQ(m.overlay, Overlay::None);
  EXPECT_EQ(m.editor->range_text, "0.05q");
}

TEST(TuiModel, UndoRevertsTheLastAppliedChangeAsANewOne) {
  TuiModel m = with_session();
  tui_key(m, key::kTab);
  EXPECT_TRUE(tui_key(m, 'u').empty());
  EXPECT_NE(m.status.find("nothing to revert"), std::string::npos);
  // The trainer reported delta1 100 -> 80 and delta2 150 -> 120 at step 4000 (one apply),
  // after delta3 20 -> 30 at step 1000.
  m.applied_changes = {{1000, "reward.delta3", "30", "20"},
                       {4000, "reward.delta1", "80", "100"},
                       {4000, "reward.delta2", "120", "150"}};
  panel_sync_applied(m.params, "reward.delta3", "30");
  panel_sync_applied(m.params, "reward.delta1", "80");
  panel_sync_applied(m.params, "reward.delta2", "120");
  EXPECT_TRUE(tui_key(m, 'u').empty());  // types the values from before step 4000
  EXPECT_EQ(m.params.fields[0].text, "100");
  EXPECT_EQ(m.params.fields[1].text, "150");
  EXPECT_EQ(m.params.fields[2].text, "30");  // the older change stays
  EXPECT_NE(m.status.find("step 4000"), std::string::npos) << m.status;
  auto c = tui_key(m, 'a');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].changes, (std::vector<std::pair<std::string, std::string>>{
                              {"reward.delta1", "100"}, {"reward.delta2", "150"}}));
  // u again, before applying, drops the typed values.
  tui_key(m, 'u');
  EXPECT_EQ(m.params.fields[0].text, "80");
  EXPECT_NE(m.status.find("reverted the typed values"), std::string::npos);
}

// F forks the shown run; the typed (valid) values go with the fork as its changes, and an
// invalid typed value stops it with a message.
TEST(TuiModel, ForkTakesTheTypedValues) {
  TuiModel none;
  EXPECT_TRUE(tui_key(none, 'F').empty());
  EXPECT_NE(none.status.find("no training run"), std::string::npos) << none.status;

  TuiModel m = with_session();
  auto c = tui_key(m, 'F');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::ForkRun);
  EXPECT_TRUE(c[0].changes.empty());

  m.tab = Tab::Params;
  m.params.focused = index_of(m, "reward.delta1");
  keys(m, {'8', '0', key::kEnter});
  c = tui_key(m, 'F');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::ForkRun);
  ASSERT_EQ(c[0].changes.size(), 1u);
  EXPECT_EQ(c[0].changes[0], (std::pair<std::string, std::string>("reward.delta1", "80")));

  m.params.focused = index_of(m, "reward.delta2");
  keys(m, {'-', key::kEnter});  // "-": not a number
  EXPECT_TRUE(tui_key(m, 'F').empty());
  EXPECT_NE(m.status.find("fork: the typed values are not all valid"), std::string::npos)
      << m.status;
}

TEST(TuiModel, HelpListsEveryKey) {
  std::string help;
  for (const auto& l : help_lines()) {
    help += l + "\n";
    EXPECT_LE(l.size(), 74u) << l;  // the help dialog's width at 80 columns
  }
  for (const char* k :
       {"  q ",         "  ? ",      "Tab",        "Shift-Tab",  "  e ",    "  p ",
        "  s ",         "  c ",      "  r ",       "  g ",       "  n ",    "Home",
        "Enter",        "Esc",       "left/right", "  a ",       "  u ",    "[ ]",
        "arrows, hjkl", "PgUp/PgDn", "  f ",       "< >",        "a  u  L", "x, Delete",
        "z  undo",      "  m ",      "  w ",       "  v ",       "t  train",  "1-7",
        "J K",          "  F "}) {
    EXPECT_NE(help.find(k), std::string::npos) << "help lacks " << k;
  }
  TuiModel m;
  tui_key(m, '?');
  EXPECT_EQ(m.overlay, Overlay::Help);
  tui_key(m, 'j');
  EXPECT_EQ(m.help_scroll, 1);
  tui_key(m, key::kEscape);
  EXPECT_EQ(m.overlay, Overlay::None);
}

}  // namespace
}  // namespace fragaria::app::tui
