// Text charts: bucketing of epochs into columns, bar heights in eighths, change marks,
// the ASCII fallback and the DL2 schedule plot. Expected lines worked out by hand.
#include <gtest/gtest.h>

#include "app/tui/charts.h"

namespace fragaria::app::tui {
namespace {

TEST(Charts, BucketsAverageConsecutiveValues) {
  EXPECT_EQ(bucket_series({1, 2, 3, 4}, 2), (std::vector<double>{1.5, 3.5}));
  EXPECT_EQ(bucket_series({1, 2, 3}, 5), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(bucket_column(3, 4, 2), 1);
  EXPECT_EQ(bucket_column(1, 4, 2), 0);
  EXPECT_EQ(bucket_column(2, 3, 5), 2);
  // 111 epochs in 40 columns: the last epoch lands in the last column.
  EXPECT_EQ(bucket_column(110, 111, 40), 39);
}

TEST(Charts, AsciiColumnsWithMarks) {
  ChartOptions o;
  o.width = 3;
  o.height = 2;
  o.unicode = false;
  o.y_min = 0;
  o.y_max = 1;
  // 0 -> empty; 0.5 -> 8 eighths = the bottom cell full; 1 -> both cells full.
  const auto lines = column_chart({0.0, 0.5, 1.0}, {1}, o);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], " |#");
  EXPECT_EQ(lines[1], " ##");
  EXPECT_EQ(lines[2], "-^-");
}

TEST(Charts, UnicodeEighths) {
  ChartOptions o;
  o.width = 4;
  o.height = 2;
  o.y_min = 0;
  o.y_max = 1;
  // 0.25 of two cells = 4 eighths (half block), 0.1 = 1.6 -> 2 eighths, 0.75 = 12 eighths.
  const auto lines = column_chart({0.25, 0.1, 0.75}, {3}, o);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "  \u2584\u2506");
  EXPECT_EQ(lines[1], "\u2584\u2582\u2588\u2506");  // no data, marked: the thin line
  EXPECT_EQ(lines[2], "\u2500\u2500\u2500\u25b2");
  for (const auto& l : lines) EXPECT_EQ(utf8_length(l), 4);
}

TEST(Charts, RangeFromDataIncludesZero) {
  ChartOptions o;
  o.width = 3;
  o.height = 1;
  o.unicode = false;
  // Negative rewards: the axis runs from -10 to 0 and bars rise from the lowest value,
  // so 0 is a full cell, -10 empty and -5 half (4 eighths: '#' in ASCII).
  EXPECT_EQ(column_chart({0.0, -10.0, -5.0}, {}, o)[0], "# #");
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
}

}  // namespace
}  // namespace fragaria::app::tui
