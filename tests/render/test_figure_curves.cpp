// Figures 6/9: mean and standard error per epoch (hand-computed), and the
// plot: requested size, lines at the frame's pixels, legend colours.
#include <gtest/gtest.h>

#include <cmath>

#include "render/figures.h"

namespace fragaria::render {
namespace {

bool near_colour(Rgb a, Rgb b, int tolerance) {
  return std::abs(a[0] - b[0]) <= tolerance && std::abs(a[1] - b[1]) <= tolerance &&
         std::abs(a[2] - b[2]) <= tolerance;
}

TEST(FigureCurvesTest, MeanAndStandardErrorByHand) {
  // The band is the tables' standard error: the population sd (ddof 0) over sqrt(runs).
  // Epoch 0: y = 1, 3 -> mean 2, sd 1, se 1 / sqrt(2).
  // Epoch 1: y = 2, 4 -> mean 3, se 1 / sqrt(2). Epoch 2: only run 0 (y = 3) -> se 0.
  const CurveSeries s = mean_and_standard_error("g", {{10, 20, 30}, {10, 20}}, {{1, 2, 3}, {3, 4}});
  ASSERT_EQ(s.mean.size(), 3u);
  EXPECT_DOUBLE_EQ(s.mean[0], 2.0);
  EXPECT_DOUBLE_EQ(s.mean[1], 3.0);
  EXPECT_DOUBLE_EQ(s.mean[2], 3.0);
  EXPECT_NEAR(s.standard_error[0], 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.standard_error[1], 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.standard_error[2], 0.0);
  EXPECT_EQ(s.runs, (std::vector<int>{2, 2, 1}));
  EXPECT_DOUBLE_EQ(s.x[2], 30.0);
  // Three runs 0, 3, 6: variance (9 + 0 + 9) / 3 = 6, se sqrt(6) / sqrt(3) = sqrt(2).
  const CurveSeries t = mean_and_standard_error("h", {{1}, {1}, {1}}, {{0}, {3}, {6}});
  EXPECT_NEAR(t.standard_error[0], std::sqrt(2.0), 1e-12);
}

TEST(FigureCurvesTest, RejectsMismatchedRuns) {
  EXPECT_THROW(mean_and_standard_error("g", {{1, 2}}, {{1}}), std::invalid_argument);
  EXPECT_THROW(mean_and_standard_error("g", {}, {}), std::invalid_argument);
  EXPECT_THROW(plot_curves({}), std::invalid_argument);
}

TEST(FigureCurvesTest, LinesAtTheirPixelsInTheirColours) {
  CurveSeries flat{"flat", {0, 5, 10}, {0.5, 0.5, 0.5}, {0, 0, 0}, {1, 1, 1}, {}};
  CurveSeries rising{"rising", {0, 10}, {0.0, 1.0}, {0.1, 0.1}, {2, 2}, {}};
  CurveFigureOptions options;
  options.width_px = 640;
  options.height_px = 400;
  options.y_label = "success rate";
  PlotFrame frame;
  const Image image = plot_curves({flat, rising}, options, &frame);
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 400);
  // The flat line crosses x = 2.5 at y = 0.5 (away from the rising one).
  const Eigen::Vector2d p = frame.pixel(2.5, 0.5);
  bool found = false;
  for (int dy = -1; dy <= 1; ++dy)
    found |= near_colour(image.at(int(p.x()), int(p.y()) + dy), series_colour(0), 40);
  EXPECT_TRUE(found) << p.transpose();
  // The rising line at x = 7.5 is at y = 0.75.
  const Eigen::Vector2d q = frame.pixel(7.5, 0.75);
  found = false;
  for (int dy = -1; dy <= 1; ++dy)
    found |= near_colour(image.at(int(q.x()), int(q.y()) + dy), series_colour(1), 40);
  EXPECT_TRUE(found) << q.transpose();
  // Its band (mean +- 0.1) is a pale tint of its colour: 0.06 above the line is inside the band.
  const Rgb band = image.at(int(q.x()), int(frame.pixel(7.5, 0.81).y()));
  EXPECT_NE(band, (Rgb{255, 255, 255}));
  EXPECT_GT(band[0] + band[1] + band[2], 3 * 170);
  // Above the band: white background (or a grid line).
  const Rgb above = image.at(int(q.x()), int(frame.pixel(7.5, 0.95).y()));
  EXPECT_GT(above[0], 220);
  // The frame spans the data range (padded in y).
  EXPECT_DOUBLE_EQ(frame.x_min, 0.0);
  EXPECT_DOUBLE_EQ(frame.x_max, 10.0);
  EXPECT_LT(frame.y_min, -0.1);
  EXPECT_GT(frame.y_max, 1.1);
}

TEST(FigureCurvesTest, LegendHasASwatchPerSeries) {
  // Both series flat at the top: the legend goes to a bottom corner, where
  // only the legend's swatches carry the colours.
  CurveSeries a{"a", {0, 10}, {1.0, 1.0}, {0, 0}, {1, 1}, {}};
  CurveSeries b{"b", {0, 10}, {0.98, 0.98}, {0, 0}, {1, 1}, {}};
  PlotFrame frame;
  const Image image = plot_curves({a, b}, {}, &frame);
  const int lower_half = int(frame.pixel(0, 0.5 * (frame.y_min + frame.y_max)).y());
  for (std::size_t k = 0; k < 2; ++k) {
    int count = 0;
    for (int y = lower_half; y < frame.bottom_px; ++y)
      for (int x = frame.left_px; x < frame.right_px; ++x)
        count += near_colour(image.at(x, y), series_colour(k), 20);
    EXPECT_GT(count, 30) << k;
  }
}

TEST(FigureCurvesTest, PanelsSideBySideUnderTheTitle) {
  CurveSeries up{"up", {1, 2, 3}, {0.0, 0.5, 1.0}, {0, 0, 0}, {1, 1, 1}, {}};
  CurveSeries down{"down", {1, 2, 3}, {30.0, 20.0, 10.0}, {0, 0, 0}, {1, 1, 1}, {}};
  CurveFigureOptions options;
  options.width_px = 400;
  options.height_px = 300;
  std::vector<PlotFrame> frames;
  Image image = plot_curve_panels({{"(a) up", "rate", {up}}, {"(b) down", "reward", {down}}},
                                  options, &frames);
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 300);
  options.title = "Figure";
  image = plot_curve_panels({{"(a) up", "rate", {up}}, {"(b) down", "reward", {down}}}, options,
                            &frames);
  EXPECT_EQ(image.height, 344);  // a strip for the figure's title
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_GE(frames[1].left_px, 400);
  EXPECT_GE(frames[0].top_px, 44);
  // Each panel's line where its frame says, in figure pixels.
  const Eigen::Vector2d p = frames[0].pixel(1.5, 0.25), q = frames[1].pixel(2.5, 15.0);
  bool found_p = false, found_q = false;
  for (int dy = -1; dy <= 1; ++dy) {
    found_p |= near_colour(image.at(int(p.x()), int(p.y()) + dy), series_colour(0), 40);
    found_q |= near_colour(image.at(int(q.x()), int(q.y()) + dy), series_colour(0), 40);
  }
  EXPECT_TRUE(found_p) << p.transpose();
  EXPECT_TRUE(found_q) << q.transpose();
  EXPECT_THROW(plot_curve_panels({}, options), std::invalid_argument);
}

TEST(FigureCurvesTest, LegendGoesBesideWhenLinesCrossEveryCorner) {
  // Two zigzags spanning the whole frame cross all four corners.
  CurveSeries a{"a", {}, {}, {}, {}, {}}, b{"b", {}, {}, {}, {}, {}};
  for (int i = 0; i <= 40; ++i) {
    a.x.push_back(i);
    a.mean.push_back(i % 2 ? 1.0 : 0.0);
    b.x.push_back(i);
    b.mean.push_back(i % 2 ? 0.0 : 1.0);
  }
  CurveFigureOptions options;
  options.width_px = 700;
  options.height_px = 400;
  PlotFrame frame;
  const Image image = plot_curves({a, b}, options, &frame);
  EXPECT_LT(frame.right_px, 700 - 80);  // the plot made room on its right
  int swatch = 0;  // series b's colour right of the frame is the legend's swatch
  for (int y = frame.top_px; y < frame.bottom_px; ++y)
    for (int x = frame.right_px + 2; x < 700; ++x)
      swatch += near_colour(image.at(x, y), series_colour(1), 20);
  EXPECT_GT(swatch, 30);
  // With a free corner the legend stays inside.
  CurveSeries flat{"flat", {0, 40}, {0.5, 0.5}, {0, 0}, {1, 1}, {}};
  PlotFrame inside;
  plot_curves({flat}, options, &inside);
  EXPECT_EQ(inside.right_px, 700 - 36);
}

TEST(FigureCurvesTest, SmoothingIsTensorBoardsDebiasedEma) {
  // Weight 0.5 on 1, 2, 3, by hand: a = 0.5, 1.25, 2.125; debiased by 1 - 0.5^(i+1) =
  // 0.5, 0.75, 0.875: 1, 5/3, 17/7.
  const auto s = smooth_ema({1, 2, 3}, 0.5);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  EXPECT_DOUBLE_EQ(s[1], 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(s[2], 17.0 / 7.0);
  // Weight 0.6 on 0, 10: a = 0, 4; debiased by 0.4, 0.64: 0, 6.25.
  const auto t = smooth_ema({0, 10}, 0.6);
  EXPECT_DOUBLE_EQ(t[1], 6.25);
  // A constant stays; weight 0 changes nothing; NaN passes through without entering.
  EXPECT_EQ(smooth_ema({0.3, 0.3, 0.3}, 0.9), (std::vector<double>{0.3, 0.3, 0.3}));
  EXPECT_EQ(smooth_ema({4, 1, 7}, 0.0), (std::vector<double>{4, 1, 7}));
  const auto n = smooth_ema({1, std::nan(""), 3}, 0.5);
  EXPECT_TRUE(std::isnan(n[1]));
  EXPECT_DOUBLE_EQ(n[2], 7.0 / 3.0);  // as 1, 3 without it: a = 0.5, 1.75; / 0.75
  EXPECT_THROW(smooth_ema({1, 2}, 1.0), std::invalid_argument);
  EXPECT_THROW(smooth_ema({1, 2}, -0.1), std::invalid_argument);
}

TEST(FigureCurvesTest, TheRawCurveIsFaintUnderTheSmoothedOne) {
  // Smoothed flat at 0.5, raw flat at 0.9: the raw line is a pale blend of its colour.
  CurveSeries s{"s", {0, 10}, {0.5, 0.5}, {0, 0}, {1, 1}, {0.9, 0.9}};
  CurveFigureOptions options;
  options.width_px = 600;
  options.height_px = 400;
  PlotFrame frame;
  const Image image = plot_curves({s}, options, &frame);
  EXPECT_GT(frame.y_max, 0.9);  // the raw curve is inside the axes
  const int x = int(frame.pixel(3.0, 0.5).x());
  bool strong = false, faint = false;
  for (int dy = -1; dy <= 1; ++dy) {
    strong |= near_colour(image.at(x, int(frame.pixel(3.0, 0.5).y()) + dy), series_colour(0), 40);
    const Rgb raw = image.at(x, int(frame.pixel(3.0, 0.9).y()) + dy);
    // 0.3 of (0, 114, 178) over white: about (179, 213, 232).
    faint |= near_colour(raw, Rgb{179, 213, 232}, 30);
  }
  EXPECT_TRUE(strong);
  EXPECT_TRUE(faint);
  s.raw_mean = {0.9};
  EXPECT_THROW(plot_curves({s}, options), std::invalid_argument);
}

TEST(FigureCurvesTest, MarksAreDashedLinesWithTheirLabelsAbove) {
  CurveSeries a{"a", {1, 2, 3, 4, 5}, {0, 0, 0, 0, 0}, {}, {1, 1, 1, 1, 1}, {}};
  CurveSeries b{"b", {1, 2, 3, 4, 5}, {1, 1, 1, 1, 1}, {}, {1, 1, 1, 1, 1}, {}};
  CurveFigureOptions options;
  options.width_px = 700;
  options.height_px = 420;
  PlotFrame plain;
  plot_curves({a, b}, options, &plain);
  // Two marks far apart share one row of labels; a third beside the first needs a second.
  options.marks = {{2.0, 1, "reward.delta1 = 80"}, {4.5, 0, "x = 1"}};
  PlotFrame one_row;
  const Image image = plot_curves({a, b}, options, &one_row);
  EXPECT_EQ(one_row.top_px, plain.top_px + 16);
  options.marks.push_back({2.1, 0, "reward.delta2 = 3"});
  PlotFrame two_rows;
  plot_curves({a, b}, options, &two_rows);
  EXPECT_EQ(two_rows.top_px, plain.top_px + 32);
  // The first mark: series 1's colour in dashes down the plot at x = 2 and a triangle on
  // the axis; away from it, not.
  const int x = int(std::lround(one_row.pixel(2.0, 0).x()));
  int dashes = 0, elsewhere = 0;
  for (int y = one_row.top_px + 1; y < one_row.bottom_px; ++y) {
    dashes += near_colour(image.at(x, y), series_colour(1), 30);
    elsewhere += near_colour(image.at(x + 25, y), series_colour(1), 30);
  }
  const int span = one_row.bottom_px - one_row.top_px;
  EXPECT_GT(dashes, span / 3);  // dashes of 4 px every 8 px, minus the curves' own pixels
  EXPECT_LT(dashes, span);
  EXPECT_LT(elsewhere, 8);  // only where series b's line itself passes
  EXPECT_TRUE(near_colour(image.at(x, one_row.bottom_px - 2), series_colour(1), 30));
  EXPECT_TRUE(near_colour(image.at(x + 3, one_row.bottom_px - 1), series_colour(1), 60));
  // Its label in the strip above the plot, right of the line.
  int label = 0;
  for (int y = one_row.top_px - 16; y < one_row.top_px; ++y)
    for (int dx = 4; dx < 120; ++dx)
      label += near_colour(image.at(x + dx, y), series_colour(1), 60);
  EXPECT_GT(label, 40);
  // A mark before the data widens the x axis to show it; a mark of no series is refused.
  options.marks = {{0.2, 0, "early = 1"}};
  PlotFrame wide;
  plot_curves({a, b}, options, &wide);
  EXPECT_DOUBLE_EQ(wide.x_min, 0.2);
  options.marks = {{2.0, 2, "none"}};
  EXPECT_THROW(plot_curves({a, b}, options), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::render
