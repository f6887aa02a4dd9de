// Text charts: smoothing, axis ticks and labels, epoch columns, the epoch chart drawn in
// ASCII and Unicode, and the DL2 schedule plot. Expected values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "app/tui/charts.h"

namespace fragaria::app::tui {
namespace {

// TensorBoard's smoothing (its scalars dashboard): last = last * w + (1 - w) * v over the
// finite values, divided by 1 - w^n. By hand for w = 0.5: 0.5 / 0.5 = 1; 1.25 / 0.75;
// 2.125 / 0.875. A NaN passes through and is not counted.
TEST(Charts, EmaSmoothingIsDebiased) {
  const auto s = ema_smooth({1, 2, 3}, 0.5);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  EXPECT_DOUBLE_EQ(s[1], 1.25 / 0.75);
  EXPECT_DOUBLE_EQ(s[2], 2.125 / 0.875);
  const auto g = ema_smooth({1, std::nan(""), 3}, 0.5);
  EXPECT_DOUBLE_EQ(g[0], 1.0);
  EXPECT_TRUE(std::isnan(g[1]));
  EXPECT_DOUBLE_EQ(g[2], (0.25 + 1.5) / 0.75);
  EXPECT_EQ(ema_smooth({4, 5}, 0.0), (std::vector<double>{4, 5}));  // weight 0: the raw values
}

TEST(Charts, NiceAxis) {
  // Rewards from -93640 to -13670 with at most 4 ticks: 79970 / 3 = 26657 rounds up to a
  // step of 50k (10k, 20k and 25k are too small), and the range widens to [-100k, 0].
  const AxisTicks a = nice_axis(-93640, -13670, 4, false);
  EXPECT_DOUBLE_EQ(a.lo, -100000);
  EXPECT_DOUBLE_EQ(a.hi, 0);
  EXPECT_DOUBLE_EQ(a.step, 50000);
  EXPECT_EQ(a.ticks, (std::vector<double>{-100000, -50000, 0}));
  // A fixed range keeps its ends: [0, 1] in 3 ticks is a step of 0.5, in 6 of 0.2.
  EXPECT_EQ(nice_axis(0, 1, 3, true).ticks, (std::vector<double>{0, 0.5, 1}));
  const AxisTicks six = nice_axis(0, 1, 6, true);
  EXPECT_DOUBLE_EQ(six.step, 0.2);
  EXPECT_EQ(six.ticks.size(), 6u);
}

TEST(Charts, AxisLabelsCarryTheirUnit) {
  EXPECT_EQ(axis_label(-100000, 50000, AxisUnit::Plain), "-100k");
  EXPECT_EQ(axis_label(2500, 2500, AxisUnit::Plain), "2.5k");
  EXPECT_EQ(axis_label(3e6, 1e6, AxisUnit::Plain), "3M");
  EXPECT_EQ(axis_label(0.02, 0.02, AxisUnit::Plain), "0.02");
  EXPECT_EQ(axis_label(-1e-12, 50000, AxisUnit::Plain), "0");  // never "-0"
  EXPECT_EQ(axis_label(0.25, 0.25, AxisUnit::Percent), "25%");
  EXPECT_EQ(axis_label(1.0, 0.5, AxisUnit::Percent), "100%");
  EXPECT_EQ(axis_label(0.025, 0.025, AxisUnit::Percent), "2.5%");
}

TEST(Charts, EpochColumnsAndTicks) {
  // 10 epochs on 35 columns: 3.5 each, so epoch 3 (0-based) spans [10.5, 14) -> 10..13.
  EXPECT_EQ(epoch_columns(3, 10, 35).first, 10);
  EXPECT_EQ(epoch_columns(3, 10, 35).last, 14);
  EXPECT_EQ(epoch_columns(9, 10, 35).last, 35);  // the last epoch reaches the right end
  // 111 epochs on 40 columns: averaged, the last epoch in the last column.
  EXPECT_EQ(epoch_columns(110, 111, 40).first, 39);
  EXPECT_EQ(epoch_columns(2, 111, 40).first, 0);  // 2 * 40 / 111 = 0.7
  // Labels 2 wide need 4 columns (two blanks between): every second epoch of 3.5 columns,
  // so epochs 1, 2, 4, 6, 8, 10.
  EXPECT_EQ(epoch_ticks(10, 35), (std::vector<int>{0, 1, 3, 5, 7, 9}));
  // 111 epochs on 40 columns: 3-wide labels need 5 columns; a step of 10 epochs spans
  // 3.6, 20 spans 7.2: epochs 1, 20, 40, 60, 80, 100.
  EXPECT_EQ(epoch_ticks(111, 40), (std::vector<int>{0, 19, 39, 59, 79, 99}));
}

// Three epochs (0, 50 % and 100 %) on a 12 x 5 area in ASCII, a live change in epoch 2
// (index 1). Worked out by hand: 5 rows are 3 of bars, the axis and the epoch numbers; two
// ticks (0 % and 100 %) make a scale 4 wide plus its axis line, leaving 7 columns: 7/3 per
// epoch, so columns 0-1, 2-3 and 4-6. Bars in eighths of 3 rows: 0 -> 0 but at least 1
// ('_'), 0.5 -> 12, 1 -> 24.
TEST(Charts, EpochChartAscii) {
  Canvas cv(12, 5);
  EpochChart c;
  c.series = {{{0.0, 0.5, 1.0}, {1}}};
  c.fixed_range = true;
  c.unit = AxisUnit::Percent;
  c.unicode = false;
  draw_epoch_chart(cv, cv.bounds(), c);
  EXPECT_EQ(cv.row_text(0), "100%+  | ###");
  EXPECT_EQ(cv.row_text(1), "    |  #####");
  EXPECT_EQ(cv.row_text(2), "  0%+__#####");
  // Labels 1 wide need 3 columns: every second epoch, but "2" would stand one blank after
  // "1" (two are needed), so only the first epoch is labelled, and ticked.
  EXPECT_EQ(cv.row_text(3), "    ++-^----");
  EXPECT_EQ(cv.row_text(4), "  ep 1      ");
}

TEST(Charts, LowestEpochIsNotAnEmptyColumn) {
  // Rewards -10, -5, 0 on a data range: the worst epoch still has its eighth.
  Canvas cv(20, 6);
  EpochChart c;
  c.series = {{{-10.0, -5.0, 0.0}, {}}};
  draw_epoch_chart(cv, cv.bounds(), c);
  const int plot = static_cast<int>(cv.row_text(4).find("\u2514")) + 1;  // after the corner
  ASSERT_GT(plot, 0) << cv.to_string();
  EXPECT_EQ(cv.at(3, plot).glyph, U'\u2581') << cv.to_string();
  EXPECT_EQ(cv.at(3, plot + 6).glyph, U'\u2588') << cv.to_string();
  EXPECT_NE(cv.to_string().find("-10"), std::string::npos) << cv.to_string();
}

TEST(Charts, SmoothingDrawsTheAverageOverFaintBars) {
  Canvas cv(30, 8);
  EpochChart c;
  c.series = {{{0.0, 1.0, 0.0, 1.0}, {}}};
  c.fixed_range = true;
  c.unit = AxisUnit::Percent;
  c.smoothing = 0.6;
  draw_epoch_chart(cv, cv.bounds(), c);
  int dots = 0;
  for (int r = 0; r < 6; ++r) {
    for (int col = 0; col < 30; ++col) {
      const ScreenCell& cell = cv.at(r, col);
      if (cell.glyph == U'\u2022') {
        ++dots;
        EXPECT_EQ(cell.style.color, Color::Accent);
      } else if (cell.glyph == U'\u2588') {
        EXPECT_TRUE(cell.style.attrs & attr::kDim);  // the raw bars are faint
      }
    }
  }
  // One dot per column: the 4 epochs cover the plot's 25 columns (a scale "100%" and its line).
  const int plot_w = 30 - 5;
  EXPECT_EQ(dots, plot_w) << cv.to_string();
  // The EMA of 0, 1 with w = 0.6 after two epochs is 0.4 / 0.64 = 0.625: in the 4th of 6 rows
  // from the bottom (ceil(0.625 * 6) = 4), so the dot of epoch 2 is on row 6 - 4 = 2.
  const int epoch2 = 5 + epoch_columns(1, 4, plot_w).first;  // column 6 of the plot
  EXPECT_EQ(cv.at(2, epoch2).glyph, U'\u2022') << cv.to_string();
}

// Two runs on one chart as points ('*' and '+' in ASCII), each change marked in its colour.
// 8 x 6: 4 rows of points, a scale "1" wide with its line, so 6 columns, 3 per epoch.
TEST(Charts, SeveralRunsShareAChartAsPoints) {
  Canvas cv(8, 6);
  EpochChart c;
  c.series = {{{0.0, 1.0}, {0}, Color::Good, U'\u2022', '*'},
              {{1.0}, {1}, Color::Ripe, U'+', '+'}};
  c.fixed_range = true;
  c.unicode = false;
  draw_epoch_chart(cv, cv.bounds(), c);
  // Run 2's epoch 1 (100 %) is drawn at the top, run 1's epochs at 0 % and 100 %; the marks'
  // dotted lines (columns 0 and 3) show where no point is.
  EXPECT_EQ(cv.row_text(0), "1++++***") << cv.to_string();
  EXPECT_EQ(cv.row_text(1), " ||  |  ") << cv.to_string();
  EXPECT_EQ(cv.row_text(3), "0+***|  ") << cv.to_string();
  EXPECT_EQ(cv.row_text(4), " +^--^--") << cv.to_string();
  EXPECT_EQ(cv.at(4, 2).style.color, Color::Good);
  EXPECT_EQ(cv.at(4, 5).style.color, Color::Ripe);
  EXPECT_EQ(cv.at(0, 3).style.color, Color::Ripe);
}

TEST(Charts, NoDataSaysSo) {
  Canvas cv(40, 6);
  EpochChart c;
  c.series.resize(1);
  c.epochs_total = 50;
  draw_epoch_chart(cv, cv.bounds(), c);
  EXPECT_NE(cv.to_string().find("no epoch has finished yet"), std::string::npos) << cv.to_string();
  // The x axis is there already, with the protocol's epochs: 1, then every 10th.
  EXPECT_EQ(cv.row_text(5).substr(0, 12), "  1     10  ") << cv.to_string();
}

TEST(Charts, SchedulePlot) {
  ChartOptions o;
  o.width = 5;
  o.height = 3;
  o.unicode = false;
  // lambda0 = 1e-3, T = 100 over t = 0..200: columns at t = 0, 50, 100, 150, 200 have
  // lambda/lambda0 = 1, 0.5, 0, 0, 0 -> rows 2, 1, 0, 0, 0; "now" (t = 50) is column 1.
  const auto lines = schedule_plot(1e-3, 100, 200, 50, o);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "*|   ");
  EXPECT_EQ(lines[1], " *   ");
  EXPECT_EQ(lines[2], " |***");
}

TEST(Charts, Utf8Length) {
  EXPECT_EQ(utf8_length("\u2588\u25b2a"), 3);
  EXPECT_EQ(utf8_length(""), 0);
}

TEST(EventLog, FormatsEventLines) {
  EXPECT_EQ(format_event(
                R"({"step":4000,"type":"param","key":"reward.delta1","value":80,"previous":100})"),
            "step 4000  param  reward.delta1 = 80 (was 100)");
  EXPECT_EQ(format_event(R"({"step":12,"type":"error","message":"refused \"x.y\": unknown key"})"),
            "step 12  error  message=refused \"x.y\": unknown key");
  EXPECT_EQ(format_event(R"({"step":0, "type":"checkpoint", "path":"checkpoint", "ok":true})"),
            "step 0  checkpoint  path=checkpoint ok=true");
  EXPECT_EQ(format_event("not json"), "not json");
  EXPECT_EQ(event_fields(R"({"step":5,"type":"param","key":"gfwn.groups","value":8})"),
            (std::vector<std::pair<std::string, std::string>>{
                {"step", "5"}, {"type", "param"}, {"key", "gfwn.groups"}, {"value", "8"}}));
  EXPECT_TRUE(event_fields("{\"step\":").empty());
  EXPECT_EQ(format_event(R"({"step":1,"type")"), R"({"step":1,"type")");  // cut short
  // Fields after a change are set apart from it.
  EXPECT_EQ(format_event(R"({"step":7,"type":"param","key":"dl2.lambda0","value":0.002,)"
                         R"("previous":0.001,"source":"tui"})"),
            "step 7  param  dl2.lambda0 = 0.002 (was 0.001)  source=tui");
}

TEST(TextWrap, BreaksAtSpacesAndCutsOnlyOverlongWords) {
  EXPECT_EQ(wrap_words("fragaria needs at least 80x24", 14),
            (std::vector<std::string>{"fragaria needs", "at least 80x24"}));
  EXPECT_EQ(wrap_words("abcdefghij", 4), (std::vector<std::string>{"abcd", "efgh", "ij"}));
  EXPECT_EQ(wrap_words("", 10), (std::vector<std::string>{""}));
  EXPECT_EQ(wrap_words("a b", 10), (std::vector<std::string>{"a b"}));
  // The spacing inside a line is kept (the event log aligns its fields with two spaces).
  EXPECT_EQ(wrap_words("step 0  start  seed=0", 14),
            (std::vector<std::string>{"step 0  start", "seed=0"}));
}

}  // namespace
}  // namespace fragaria::app::tui
