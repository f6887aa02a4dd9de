// The TUI's screens drawn into a canvas at the sizes people use (80x24, 160x48, 240x70):
// the dashboard's panels share the screen (charts first, an empty event log small), each
// panel zooms to the whole body, the dialogs are drawn on top with their keys visible, the
// editor's problem list scrolls, and a too-small terminal is told the size it needs.
#include <gtest/gtest.h>

#include "rl/experiment/experiment_config.h"

#include <string>
#include <vector>

#include "app/tui/canvas.h"
#include "app/tui/keys.h"
#include "app/tui/layout.h"
#include "app/tui/views.h"

namespace fragaria::app::tui {
namespace {

struct Size {
  int width, height;
};
const Size kSizes[] = {{80, 24}, {160, 48}, {240, 70}};

// 30 epochs of a 40-epoch run (100 steps each), live changes at steps 1000 and 2000
// (epochs 11 and 21), 20 recent episodes and a few events.
rl::TrainerSnapshot snapshot(bool with_events = true) {
  rl::TrainerSnapshot s;
  s.algo = "drfw-tqc";
  s.scene = "scenes/four.toml";
  s.run_dir = "runs/r1";
  s.seed = 7;
  s.progress.step = 3050;
  s.progress.total_steps = 4000;
  s.progress.epoch = 30;
  s.progress.epochs = 40;
  for (int i = 1; i <= 30; ++i) {
    rl::EpochRow r;
    r.epoch = 100 * i;
    r.success_rate = std::min(1.0, i / 25.0);
    r.reward = -2000 + 60 * i;
    s.epochs.push_back(r);
  }
  for (int i = 0; i < 20; ++i) {
    rl::EpisodeRecord e;
    e.episode = 21 + i;
    e.steps = 75;
    e.episode_return = -100 + i;
    e.picks = 2;
    e.targets = 4;
    s.recent_episodes.push_back(e);
  }
  if (with_events) {
    s.recent_events = {
        R"({"step":0,"type":"start","algo":"drfw-tqc"})",
        R"({"step":1000,"type":"param","key":"reward.delta1","value":250,"previous":100})",
        R"({"step":2000,"type":"param","key":"gfwn.groups","value":8,"previous":4})",
        R"({"step":3000,"type":"checkpoint","epoch":30})",
    };
    s.change_steps = {1000, 2000};
  }
  return s;
}

TuiModel model_with_run() {
  TuiModel m;
  m.has_session = true;
  return m;
}

bool contains(const Canvas& cv, const std::string& text) {
  return cv.to_string().find(text) != std::string::npos;
}

// Text of `r` only (a dialog's inside), one row per line.
std::string text_in(const Canvas& cv, const Rect& r) {
  std::string out;
  for (int row = r.row; row < r.bottom(); ++row) {
    for (int col = r.col; col < r.right(); ++col) append_utf8(out, cv.at(row, col).glyph);
    out += '\n';
  }
  return out;
}

int count_glyph(const Canvas& cv, char32_t g) {
  int n = 0;
  for (int r = 0; r < cv.height(); ++r)
    for (int c = 0; c < cv.width(); ++c) n += cv.at(r, c).glyph == g;
  return n;
}

class AtEverySize : public ::testing::TestWithParam<Size> {};
INSTANTIATE_TEST_SUITE_P(Views, AtEverySize, ::testing::ValuesIn(kSizes), [](const auto& info) {
  return std::to_string(info.param.width) + "x" + std::to_string(info.param.height);
});

TEST_P(AtEverySize, DashboardPanelsShareTheScreen) {
  const auto [w, h] = GetParam();
  const auto snap = snapshot();
  Canvas cv(w, h);
  ViewFacts facts;
  facts.snap = &snap;
  draw_screen(cv, model_with_run(), facts);
  const Rect body = body_rect(cv);
  const DashboardLayout layout = dashboard_layout(body, 4, 20, {});
  for (int i = 0; i < kPanelCount; ++i) {
    const Rect& a = layout.panels[i];
    EXPECT_FALSE(a.empty()) << panel_name(static_cast<Panel>(i));
    EXPECT_TRUE(body.contains(a)) << panel_name(static_cast<Panel>(i));
    for (int j = i + 1; j < kPanelCount; ++j)
      EXPECT_FALSE(a.overlaps(layout.panels[j]))
          << panel_name(static_cast<Panel>(i)) << " and " << panel_name(static_cast<Panel>(j));
  }
  // Charts first: they share the left column's height below the metrics, at least 3 rows of
  // bars each (title, bars, axis, epoch numbers).
  EXPECT_EQ(layout[Panel::Success].height + layout[Panel::Reward].height,
            body.height - kMetricsRows);
  EXPECT_GE(layout[Panel::Success].height, 6);
  EXPECT_GE(layout[Panel::Success].width, body.width / 2);
  // What the panels show.
  for (const char* t : {"[1] Metrics", "[2] Success rate PS", "[3] Reward per epoch",
                        "[4] Last episode", "[5] Learner", "[6] Recent episodes", "[7] Events",
                        "100%", "0%", "drfw-tqc", "gfwn.groups = 8", "   40     75"})
    EXPECT_TRUE(contains(cv, t)) << t << "\n" << cv.to_string();
  // The reward's scale reaches -2000 (steps of 500 or more: -2000 or -2k).
  EXPECT_TRUE(contains(cv, "-2000\u2524") || contains(cv, "-2k\u2524")) << cv.to_string();
  if (w >= 160) {
    EXPECT_TRUE(contains(cv, "drfw-tqc on four.toml  seed 7")) << cv.to_string();
    EXPECT_TRUE(contains(cv, "step 2000  param  gfwn.groups = 8 (was 4)")) << cv.to_string();
  }
  // Each chart marks the two changes on its axis, under which the epochs start at 1.
  for (Panel p : {Panel::Success, Panel::Reward}) {
    const Rect& r = layout[p];
    const std::string labels = cv.row_text(r.bottom() - 1);
    const std::string axis = cv.row_text(r.bottom() - 2);
    int marks = 0;
    for (int c = r.col; c < r.right(); ++c) marks += cv.at(r.bottom() - 2, c).glyph == U'\u25b2';
    EXPECT_EQ(marks, 2) << axis;
    const auto corner = axis.find("\u2514");
    ASSERT_NE(corner, std::string::npos) << axis;
    // The first epoch's label sits right after the scale, under the first bar's column.
    EXPECT_EQ(labels.find(" 1 "), std::string(axis.substr(0, corner)).size()) << labels;
    EXPECT_NE(labels.find("ep"), std::string::npos) << labels;
  }
}

TEST_P(AtEverySize, EachPanelZoomsToTheWholeBody) {
  const auto [w, h] = GetParam();
  const auto snap = snapshot();
  ViewFacts facts;
  facts.snap = &snap;
  for (int i = 0; i < kPanelCount; ++i) {
    const Panel panel = static_cast<Panel>(i);
    TuiModel m = model_with_run();
    tui_key(m, panel_key(panel));
    ASSERT_EQ(m.zoomed, panel);
    Canvas cv(w, h);
    draw_screen(cv, m, facts);
    const std::string title = std::string("[") + panel_key(panel) + "] ";
    EXPECT_EQ(cv.row_text(2).find("\u2500 " + title), 0u) << cv.to_string();
    for (int j = 0; j < kPanelCount; ++j) {
      if (j == i) continue;
      const std::string other = std::string("[") + panel_key(static_cast<Panel>(j)) + "] ";
      EXPECT_FALSE(contains(cv, other)) << other << " beside " << title;
    }
    // The same digit (or Esc) brings every panel back.
    tui_key(m, panel_key(panel));
    EXPECT_FALSE(m.zoomed);
  }
  // A zoomed chart is the body's height: its bars take all but the title, axis and labels.
  TuiModel m = model_with_run();
  tui_key(m, '2');
  Canvas cv(w, h);
  draw_screen(cv, m, facts);
  EXPECT_NE(cv.row_text(h - 3).find("\u2514"), std::string::npos) << cv.to_string();
  EXPECT_NE(cv.row_text(3).find("100%"), std::string::npos) << cv.to_string();
}

TEST_P(AtEverySize, SmoothingIsShownAndSaid) {
  const auto [w, h] = GetParam();
  const auto snap = snapshot();
  ViewFacts facts;
  facts.snap = &snap;
  TuiModel m = model_with_run();
  tui_key(m, '>');
  tui_key(m, '>');
  EXPECT_DOUBLE_EQ(m.smoothing, 0.6);
  Canvas cv(w, h);
  draw_screen(cv, m, facts);
  EXPECT_TRUE(contains(cv, "EMA 0.6")) << cv.to_string();
  EXPECT_GT(count_glyph(cv, U'\u2022'), 30);  // one dot per column of the two charts
  tui_key(m, '<');
  tui_key(m, '<');
  tui_key(m, '<');
  EXPECT_DOUBLE_EQ(m.smoothing, 0.0);
}

TEST_P(AtEverySize, RunsTabListsAndOverlaysEveryRun) {
  const auto [w, h] = GetParam();
  auto first = snapshot();
  auto second = snapshot(false);
  second.algo = "tqc";
  second.run_dir = "runs/tqc-b";
  second.epochs.resize(10);  // ten epochs in
  second.progress.step = 1000;
  second.progress.epoch = 10;
  second.change_steps = {500};
  ViewFacts facts;
  facts.snap = &first;
  facts.runs = {{&first, true, true}, {&second, false, true}};
  TuiModel m = model_with_run();
  m.run_count = 2;
  m.tab = Tab::Runs;
  tui_key(m, key::kDown);
  EXPECT_EQ(m.run_choice, 1);
  Canvas cv(w, h);
  draw_screen(cv, m, facts);
  EXPECT_TRUE(contains(cv, " Runs ")) << cv.to_string();
  // htop's columns: the run, its algorithm, step, epoch, PS, AR, state; the shown one said.
  EXPECT_TRUE(contains(cv, "r1")) << cv.to_string();
  EXPECT_TRUE(contains(cv, "drfw-tqc     3050   30/40  1.00     -200  running, shown"))
      << cv.to_string();
  // Its tenth epoch: 10 / 25 = 0.40 and -2000 + 60 * 10 = -1400.
  EXPECT_TRUE(contains(cv, "tqc          1000   10/40  0.40    -1400  running")) << cv.to_string();
  // Both runs' points on both charts: run 1 as '•', run 2 as '+', each change marked.
  EXPECT_GT(count_glyph(cv, U'+'), 20) << cv.to_string();
  EXPECT_GT(count_glyph(cv, U'\u2022'), 20) << cv.to_string();
  int marks = 0, second_marks = 0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      if (cv.at(r, c).glyph != U'\u25b2') continue;
      ++marks;
      second_marks += cv.at(r, c).style.color == run_style(1).color;
    }
  }
  EXPECT_GE(marks, 2 * 3) << cv.to_string();  // 2 + 1 changes on each chart (and legends)
  EXPECT_EQ(second_marks, 2);
  // Enter shows the chosen run; x stops it.
  auto c = tui_key(m, key::kEnter);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Command::Kind::ShowRun);
  EXPECT_EQ(c[0].run, 1);
  c = tui_key(m, 'x');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Command::Kind::StopRun);
}

// A fork beside its parent: the list says whose fork it is and where, and its chart marks
// the fork's epoch in its colour (step 2000 of 100-step epochs: the 21st epoch, index 20).
TEST_P(AtEverySize, RunsTabMarksAFork) {
  const auto [w, h] = GetParam();
  auto parent = snapshot(false);
  auto fork = snapshot(false);
  fork.run_dir = "runs/r1-fork1";
  ViewFacts facts;
  facts.snap = &parent;
  RunFacts forked{&fork, false, true};
  forked.fork_parent = "r1";
  forked.fork_step = 2000;
  facts.runs = {{&parent, true, true}, forked};
  TuiModel m = model_with_run();
  m.run_count = 2;
  m.tab = Tab::Runs;
  Canvas cv(w, h);
  draw_screen(cv, m, facts);
  // At 80 columns the state column is cut after "fork of r".
  EXPECT_TRUE(contains(cv, w >= 160 ? "running, fork of r1 at 2000" : "running, fork of r"))
      << cv.to_string();
  if (w >= 160) EXPECT_TRUE(contains(cv, " fork, in the run's colour")) << cv.to_string();
  int fork_marks = 0, parent_marks = 0, change_marks = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const bool run_colour = cv.at(r, c).style.color == run_style(0).color ||
                              cv.at(r, c).style.color == run_style(1).color;
      change_marks += cv.at(r, c).glyph == U'\u25b2' && run_colour;  // not the legend's
      if (cv.at(r, c).glyph != U'\u25c6') continue;
      fork_marks += cv.at(r, c).style.color == run_style(1).color;
      parent_marks += cv.at(r, c).style.color == run_style(0).color;
    }
  EXPECT_EQ(fork_marks, 2);  // one on each chart, its own glyph
  EXPECT_EQ(parent_marks, 0) << cv.to_string();  // the parent was not forked
  EXPECT_EQ(change_marks, 0) << cv.to_string();  // neither run changed a setting live
}

// The last episode's reward terms: shown when the episodes carry them (a trained run, or a
// watched one with episode_terms.csv), else the panel says they are not in the files.
TEST_P(AtEverySize, LastEpisodeShowsItsTermsWhenTheFilesHaveThem) {
  const auto [w, h] = GetParam();
  auto snap = snapshot();
  snap.recent_episodes.back().r_dis = -1234.5;
  ViewFacts facts;
  facts.snap = &snap;
  facts.controllable = false;
  {
    Canvas cv(w, h);
    draw_screen(cv, model_with_run(), facts);
    EXPECT_TRUE(contains(cv, "r_dis -1234.5")) << cv.to_string();
  }
  snap.episode_terms = false;
  Canvas cv(w, h);
  draw_screen(cv, model_with_run(), facts);
  EXPECT_TRUE(contains(cv, "(no episode_terms.csv)")) << cv.to_string();
  EXPECT_FALSE(contains(cv, "r_dis")) << cv.to_string();
}

// A watched run's learner panel shows learner.csv's newest row (a trained run's shows the
// trainer's figures).
TEST_P(AtEverySize, WatchedRunShowsTheLearnerFile) {
  const auto [w, h] = GetParam();
  auto snap = snapshot();
  ViewFacts facts;
  facts.snap = &snap;
  facts.controllable = false;
  {
    Canvas cv(w, h);
    draw_screen(cv, model_with_run(), facts);
    EXPECT_TRUE(contains(cv, "no learner.csv rows yet")) << cv.to_string();
  }
  rl::LearnerRow row;
  row.epoch = 3000;
  row.updates = 2960;
  row.critic_loss = 0.8125;
  row.actor_loss = -12.5;
  row.alpha = 0.0625;
  row.lambda = 0.00125;
  row.dl2_term = 3.5;
  row.entropy = 1.75;
  snap.learner.assign(30, row);
  Canvas cv(w, h);
  draw_screen(cv, model_with_run(), facts);
  for (const char* t : {"critic loss 0.8125", "actor loss -12.5", "alpha 0.0625",
                        "updates 2960"})
    EXPECT_TRUE(contains(cv, t)) << t << "\n" << cv.to_string();
  if (w >= 160) {
    for (const char* t : {"lambda 0.00125", "DL2 term 3.5", "entropy 1.75", "epoch 30"})
      EXPECT_TRUE(contains(cv, t)) << t << "\n" << cv.to_string();
  }
}

TEST(Views, AnEmptyEventLogTakesTwoRows) {
  const auto snap = snapshot(false);
  Canvas cv(240, 70);
  ViewFacts facts;
  facts.snap = &snap;
  draw_screen(cv, model_with_run(), facts);
  const DashboardLayout layout = dashboard_layout(body_rect(cv), 0, 20, {});
  EXPECT_EQ(layout[Panel::Events].height, 2);
  EXPECT_TRUE(contains(cv, "no events yet"));
  // The recent episodes take the rest of the column and list all 20.
  EXPECT_GE(layout[Panel::Episodes].height, 22);
  EXPECT_TRUE(contains(cv, "   21     75")) << cv.to_string();
  // The charts are as tall as without events.
  EXPECT_EQ(layout[Panel::Success].height, (67 - kMetricsRows) / 2);
}

TEST_P(AtEverySize, DialogsAreOnTopWithTheirKeys) {
  const auto [w, h] = GetParam();
  const auto snap = snapshot();
  ViewFacts facts;
  facts.snap = &snap;
  facts.scene_file = "scenes/four.toml";
  for (Tab tab : {Tab::Dashboard, Tab::Params}) {
    TuiModel m = model_with_run();
    m.tab = tab;
    // Quit, with a checkpoint on disk.
    tui_key(m, 'q');
    facts.checkpoint_step = 3000;
    Canvas cv(w, h);
    Rect box = draw_screen(cv, m, facts);
    ASSERT_FALSE(box.empty());
    EXPECT_TRUE(cv.bounds().contains(box));
    EXPECT_EQ(cv.at(box.row, box.col).glyph, kTopLeft);
    EXPECT_EQ(cv.at(box.bottom() - 1, box.right() - 1).glyph, kBottomRight);
    std::string inside = text_in(cv, box);
    for (const char* t : {"y    checkpoint and quit", "fragaria tui --run runs/r1",
                          "n    quit without one; a resume starts from step 3000", "Esc  cancel"})
      EXPECT_NE(inside.find(t), std::string::npos) << t << "\n" << inside;
    // Before the first checkpoint the dialog says a resume is impossible, and promises none.
    facts.checkpoint_step.reset();
    Canvas early(w, h);
    box = draw_screen(early, m, facts);
    inside = text_in(early, box);
    EXPECT_NE(inside.find("no checkpoint"), std::string::npos) << inside;
    EXPECT_NE(inside.find("cannot be resumed"), std::string::npos) << inside;
    EXPECT_EQ(inside.find("resume starts"), std::string::npos) << inside;
    tui_key(m, key::kEscape);

    // New run: all six algorithms, the options and the keys.
    tui_key(m, 'n');
    Canvas nr(w, h);
    box = draw_screen(nr, m, facts);
    inside = text_in(nr, box);
    EXPECT_NE(inside.find("[x] v  keep this run's values (all at the defaults)"),
              std::string::npos)
        << inside;
    EXPECT_NE(inside.find("[ ] g  keep this run going beside the new one"), std::string::npos)
        << inside;
    EXPECT_NE(inside.find("this run stops with a checkpoint"), std::string::npos) << inside;
    for (const char* a : {"drfw-tqc", "tqc+dl2", "tqc+gfwn", "sac", "ddpg", "  tqc"})
      EXPECT_NE(inside.find(a), std::string::npos) << a << "\n" << inside;
    EXPECT_NE(inside.find("Enter  start"), std::string::npos) << inside;
    EXPECT_NE(inside.find("Esc  cancel"), std::string::npos) << inside;
    EXPECT_NE(inside.find("scene: scenes/four.toml"), std::string::npos) << inside;
    tui_key(m, key::kEscape);
    // With a run's panel: the kept values that differ from the defaults, by label.
    const ParamPanel before = m.params;
    m.params = make_param_panel(rl::describe_settings(rl::ExperimentConfig{}), {});
    panel_sync_applied(m.params, "reward.delta1", "80");
    panel_sync_applied(m.params, "reward.delta2", "150");  // the default, written otherwise
    tui_key(m, 'n');
    Canvas kept(w, h);
    inside = text_in(kept, draw_screen(kept, m, facts));
    EXPECT_NE(inside.find("keep this run's values (delta1 80)"), std::string::npos) << inside;
    tui_key(m, key::kEscape);
    m.params = before;

    // Help: the closing keys always show; scrolling reaches the last line.
    tui_key(m, '?');
    Canvas help(w, h);
    box = draw_screen(help, m, facts);
    EXPECT_NE(text_in(help, box).find("Esc, q or ? closes"), std::string::npos);
    for (int i = 0; i < 100; ++i) tui_key(m, key::kDown);
    Canvas end(w, h);
    box = draw_screen(end, m, facts);
    EXPECT_NE(text_in(end, box).find(help_lines().back()), std::string::npos) << text_in(end, box);
  }
}

TEST_P(AtEverySize, EditorProblemListScrolls) {
  const auto [w, h] = GetParam();
  sim::SceneSpec spec;
  for (int i = 0; i < 12; ++i) {  // ripe fruit 2 m out: each one out of the arm's reach
    sim::FruitSpec f;
    f.position_m = {2.0, -0.6 + 0.1 * i, 0.3};
    spec.fruits.push_back(f);
  }
  TuiModel m;
  m.editor = make_scene_editor(spec, "wide.toml");
  m.tab = Tab::Scene;
  m.editor->selected = -1;  // no item selected: the list shows every problem
  const int problems = static_cast<int>(m.editor->problems.size());
  ASSERT_GE(problems, 12);
  ViewFacts facts;
  Canvas cv(w, h);
  draw_screen(cv, m, facts);
  const std::string first = "- " + m.editor->problems.front().key_path;
  const std::string last = "- " + m.editor->problems.back().key_path;
  EXPECT_TRUE(contains(cv, "Problems (" + std::to_string(problems) + ")")) << cv.to_string();
  EXPECT_TRUE(contains(cv, first)) << cv.to_string();
  if (!contains(cv, last)) {
    EXPECT_TRUE(contains(cv, "J/K")) << cv.to_string();
    for (int i = 0; i < 200; ++i) tui_key(m, 'J');
    Canvas down(w, h);
    draw_screen(down, m, facts);
    EXPECT_TRUE(contains(down, last)) << down.to_string();
    EXPECT_FALSE(contains(down, first + ":")) << down.to_string();
    for (int i = 0; i < 200; ++i) tui_key(m, 'K');
    EXPECT_EQ(m.editor->problem_scroll, 0);
  }
  // The items with problems are marked in the list.
  EXPECT_TRUE(contains(cv, "! fruits[0] ripe")) << cv.to_string();
}

TEST(Views, TooSmallATerminalIsToldTheSizeItNeeds) {
  Canvas cv(79, 24);
  draw_screen(cv, TuiModel{}, ViewFacts{});
  EXPECT_TRUE(contains(cv, "79x24")) << cv.to_string();
  EXPECT_TRUE(contains(cv, "at least 80x24")) << cv.to_string();
}

TEST(Views, ParameterTabLeavesItsBodyToTheFrontEnd) {
  const auto snap = snapshot();
  ViewFacts facts;
  facts.snap = &snap;
  TuiModel m = model_with_run();
  m.tab = Tab::Params;
  Canvas cv(80, 24);
  EXPECT_TRUE(draw_screen(cv, m, facts).empty());
  EXPECT_NE(cv.row_text(0).find(" Parameters "), std::string::npos);
  for (int row = 2; row < 23; ++row) EXPECT_EQ(cv.row_text(row), std::string(80, ' ')) << row;
}

TEST(Views, EventLogWrapsLongEvents) {
  rl::TrainerSnapshot s;
  s.recent_events = {
      R"({"step":0,"type":"start","algo":"drfw-tqc","scene":"/a/long/path/four.toml","seed":0})",
      R"({"step":12,"type":"error","message":"refused"})"};
  const auto lines = event_log_lines(s, 32);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].text, "step 0  start  algo=drfw-tqc");
  EXPECT_EQ(lines[1].text, "  scene=/a/long/path/four.toml");
  EXPECT_EQ(lines[2].text, "  seed=0");
  EXPECT_FALSE(lines[2].error);
  EXPECT_EQ(lines[3].text, "step 12  error  message=refused");
  EXPECT_TRUE(lines[3].error);
}

TEST(Canvas, TextIsClippedAndReadBack) {
  Canvas cv(6, 2);
  EXPECT_EQ(cv.text(0, 1, "ab\u2588cdefgh", 4), 4);
  EXPECT_EQ(cv.row_text(0), " ab\u2588c ");
  EXPECT_EQ(cv.text(1, 4, "xyz", 10), 2);  // the canvas ends
  EXPECT_EQ(cv.row_text(1), "    xy");
  cv.text(5, 0, "off the canvas", 10);  // ignored
  EXPECT_EQ(decode_utf8("a\xff"
                        "b"),
            (std::u32string{U'a', U'\uFFFD', U'b'}));
  Canvas box(5, 3);
  box.frame(box.bounds(), "");
  EXPECT_EQ(box.row_text(0), "\u250c\u2500\u2500\u2500\u2510");
  EXPECT_EQ(box.row_text(1), "\u2502   \u2502");
}

TEST(Layout, DialogsFitTheScreen) {
  const Rect screen{0, 0, 24, 80};
  const Rect small = dialog_rect(screen, 40, 5);
  EXPECT_EQ(small, (Rect{8, 18, 7, 44}));  // (24 - 7) / 2, (80 - 44) / 2
  const Rect big = dialog_rect(screen, 200, 100);
  EXPECT_EQ(big, (Rect{1, 1, 22, 78}));
}

}  // namespace
}  // namespace fragaria::app::tui
