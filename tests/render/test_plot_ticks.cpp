// Nice axis ticks and their labels, against hand-picked ranges.
#include "render/plot_ticks.h"

#include <gtest/gtest.h>

namespace fragaria::render {
namespace {

void expect_ticks(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) EXPECT_NEAR(actual[i], expected[i], 1e-12) << i;
}

TEST(PlotTicksTest, UnitRangeInFifths) {
  expect_ticks(nice_ticks(0.0, 1.0, 5), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
}

TEST(PlotTicksTest, StepsOfTwoAndAHalf) {
  // span 1 / 4 = 0.25 exactly: ticks every 0.25.
  expect_ticks(nice_ticks(0.0, 1.0, 4), {0.0, 0.25, 0.5, 0.75, 1.0});
  // 0.8 / 4 = 0.2: a step of two tenths, starting at the first multiple inside.
  expect_ticks(nice_ticks(-0.3, 0.5, 4), {-0.2, 0.0, 0.2, 0.4});
}

TEST(PlotTicksTest, NarrowRangeKeepsTwoTicks) {
  // raw step 0.28 / 5 = 0.056 -> 0.1 (0.05 is finer than asked for): 0.6, 0.7, 0.8.
  expect_ticks(nice_ticks(0.55, 0.83, 5), {0.6, 0.7, 0.8});
}

TEST(PlotTicksTest, LargeNumbers) {
  expect_ticks(nice_ticks(4000, 40000, 6), {10000, 20000, 30000, 40000});
  EXPECT_DOUBLE_EQ(nice_tick_step(4000, 40000, 6), 10000.0);
}

TEST(PlotTicksTest, EmptyAndBadRanges) {
  expect_ticks(nice_ticks(2.0, 2.0), {2.0});
  EXPECT_THROW(nice_ticks(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nice_ticks(0.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(PlotTicksTest, LabelsUseTheStepsDecimals) {
  EXPECT_EQ(format_tick(0.25, 0.25), "0.25");
  EXPECT_EQ(format_tick(0.5, 0.25), "0.50");
  EXPECT_EQ(format_tick(0.6, 0.1), "0.6");
  EXPECT_EQ(format_tick(20000, 10000), "20000");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
}

}  // namespace
}  // namespace fragaria::render
