// Labels fitted into a width: wrapped (before a parenthesis when it can), then shrunk,
// then shortened, never dropped.
#include "render/plot_text.h"

#include <gtest/gtest.h>

namespace fragaria::render {
namespace {

const std::string kLabel = "picking success rate (successful / ended episodes)";

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += (text.empty() ? "" : " ") + line;
  return text;
}

TEST(PlotTextTest, OneLineWhenItFits) {
  const int w = text_width_px(kLabel, 0.6);
  const FittedText f = fit_text(kLabel, w + 1, 0.6, 0.4, 2);
  EXPECT_EQ(f.lines, std::vector<std::string>{kLabel});
  EXPECT_DOUBLE_EQ(f.scale, 0.6);
  EXPECT_EQ(f.width_px, w);
  EXPECT_FALSE(f.shortened);
  EXPECT_EQ(f.height_px(), f.ascent_px + f.descent_px);
}

TEST(PlotTextTest, TwoLinesBreakBeforeTheParenthesis) {
  // Too long for one line of 320 px at 0.6, the unit goes on the second line.
  ASSERT_GT(text_width_px(kLabel, 0.6), 320);
  ASSERT_LE(text_width_px("(successful / ended episodes)", 0.6), 320);
  const FittedText f = fit_text(kLabel, 320, 0.6, 0.4, 2);
  ASSERT_EQ(f.lines.size(), 2u);
  EXPECT_EQ(f.lines[0], "picking success rate");
  EXPECT_EQ(f.lines[1], "(successful / ended episodes)");
  EXPECT_DOUBLE_EQ(f.scale, 0.6);
  EXPECT_LE(f.width_px, 320);
  EXPECT_EQ(f.height_px(), f.line_height_px + f.ascent_px + f.descent_px);
  // Without a parenthesis: the break that keeps the longer line shortest.
  const FittedText even = fit_text("one two three four five six",
                                   text_width_px("one two three four", 0.6), 0.6, 0.6, 2);
  EXPECT_EQ(even.lines, (std::vector<std::string>{"one two three", "four five six"}));
}

TEST(PlotTextTest, ShrinksBeforeShortening) {
  // The second line is about 300 px at 0.6: in 220 px it shrinks to a smaller scale.
  const FittedText f = fit_text(kLabel, 220, 0.6, 0.4, 2);
  EXPECT_LT(f.scale, 0.6);
  EXPECT_GE(f.scale, 0.4);
  EXPECT_FALSE(f.shortened);
  EXPECT_EQ(joined(f.lines), kLabel);
  EXPECT_LE(f.width_px, 220);
  // In 90 px even two lines at 0.4 do not hold it: shortened, never empty.
  const FittedText s = fit_text(kLabel, 90, 0.6, 0.4, 2);
  EXPECT_TRUE(s.shortened);
  EXPECT_DOUBLE_EQ(s.scale, 0.4);
  ASSERT_EQ(s.lines.size(), 2u);
  EXPECT_LE(s.width_px, 90);
  EXPECT_EQ(s.lines[1].substr(s.lines[1].size() - 3), "...");
  EXPECT_EQ(s.lines[0].rfind("picking", 0), 0u);
  EXPECT_TRUE(fit_text("", 100, 0.6, 0.4, 2).lines.empty());
  // Three lines: the words before the parenthesis first, the parenthesis under them.
  const int head = text_width_px("picking success rate", 0.4);
  const FittedText t = fit_text(kLabel, head + 2, 0.4, 0.4, 3);
  EXPECT_EQ(t.lines,
            (std::vector<std::string>{"picking success rate", "(successful / ended", "episodes)"}));
  EXPECT_FALSE(t.shortened);
}

TEST(PlotTextTest, WrapHonoursNewlinesAndWidth) {
  const auto lines = wrap_text("a b c\nd", text_width_px("a b", 0.5), 0.5);
  EXPECT_EQ(lines, (std::vector<std::string>{"a b", "c", "d"}));
  // A word wider than the width stays whole on its own line.
  EXPECT_EQ(wrap_text("x verylongword y", 20, 0.5),
            (std::vector<std::string>{"x", "verylongword", "y"}));
}

}  // namespace
}  // namespace fragaria::render
