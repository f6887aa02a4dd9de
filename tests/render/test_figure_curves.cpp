// Figures 6/9: mean and standard error per epoch (hand-computed), the legend's seed counts,
// the series' colours, dashes and markers, and the figure: lines at the frame's pixels, one
// legend off the data, text that fits at every size or a size refused with the smallest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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

// True when some pixel within `reach_px` along x of the curve y(x) near x0 (and a pixel
// above or below it) has `colour`: dashed lines have gaps, so a few pixels are looked at.
template <class Curve>
bool curve_near(const Image& image, const PlotFrame& frame, double x0, Curve y, Rgb colour,
                int reach_px = 12) {
  const double per_px = (frame.x_max - frame.x_min) / (frame.right_px - frame.left_px);
  for (int dx = -reach_px; dx <= reach_px; ++dx) {
    const double x = x0 + dx * per_px;
    const Eigen::Vector2d p = frame.pixel(x, y(x));
    for (int dy = -1; dy <= 1; ++dy)
      if (near_colour(image.at(int(p.x()), int(p.y()) + dy), colour, 40)) return true;
  }
  return false;
}

int count_colour(const Image& image, const PixelBox& box, Rgb colour, int tolerance) {
  int count = 0;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x)
      count += near_colour(image.at(x, y), colour, tolerance);
  return count;
}

PixelBox frame_box(const PlotFrame& f) {
  return {f.left_px, f.top_px, f.right_px - f.left_px + 1, f.bottom_px - f.top_px + 1};
}

// Figure 6's look: `count` methods over 110 epochs, rising with noise to different
// levels, bands of a few hundredths; (a) success rate and (b) reward as plot curves
// labels them.
std::vector<CurvePanel> figure_like(std::size_t count, std::size_t epochs = 110) {
  std::vector<CurvePanel> panels = {
      {"(a) picking success rate", "picking success rate (successful / ended episodes)", {}},
      {"(b) average cumulative reward", "cumulative reward per epoch (sum of step rewards)", {}}};
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t p = 0; p < 2; ++p) {
      CurveSeries s;
      s.name = "method " + std::to_string(k + 1) + " (8 seeds)";
      const double level = 0.5 + 0.06 * k, scale = p == 0 ? 1.0 : 300000.0;
      for (std::size_t e = 1; e <= epochs; ++e) {
        const double t = static_cast<double>(e) / epochs;
        s.x.push_back(static_cast<double>(e));
        s.mean.push_back(scale * (level * (1.0 - std::exp(-5.0 * t)) +
                                  0.04 * std::sin(1.7 * e + k) - (p == 0 ? 0.0 : 0.5)));
        s.standard_error.push_back(scale * 0.03);
        s.runs.push_back(8);
      }
      panels[p].series.push_back(std::move(s));
    }
  return panels;
}

CurveFigureOptions figure_options(int width, int height) {
  CurveFigureOptions options;
  options.width_px = width;
  options.height_px = height;
  options.x_label = "epoch (1,980 environment steps each)";
  options.note = "lines: mean over seeds; bands: +/- standard error, sd (ddof 0) / sqrt(n)";
  return options;
}

// Every box of text in a layout, for the overlap checks.
std::vector<TextBox> text_boxes(const CurveFigureLayout& layout) {
  std::vector<TextBox> boxes = {layout.title, layout.legend_title, layout.note};
  for (const auto& panel : layout.panels) {
    for (const auto& t : {panel.title, panel.x_label, panel.y_label}) boxes.push_back(t);
    for (const auto* list : {&panel.x_tick_labels, &panel.y_tick_labels, &panel.mark_labels})
      boxes.insert(boxes.end(), list->begin(), list->end());
  }
  for (const auto& entry : layout.legend_entries) boxes.push_back(entry.name);
  std::erase_if(boxes, [](const TextBox& t) { return t.lines.empty(); });
  return boxes;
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
  // The flat line (solid) crosses x = 2.5 at y = 0.5 (away from the rising one).
  EXPECT_TRUE(curve_near(
      image, frame, 2.5, [](double) { return 0.5; }, series_colour(0), 0));
  // The rising line (dashed) near x = 7.5, y = 0.75.
  EXPECT_TRUE(curve_near(
      image, frame, 7.5, [](double x) { return x / 10; }, series_colour(1)));
  // Its band (mean +- 0.1) is a pale tint of its colour: 0.06 above the line is inside the band.
  const Eigen::Vector2d q = frame.pixel(7.5, 0.75);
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

TEST(FigureCurvesTest, NoBandWhereOneRunRemains) {
  // Runs 2, 2, 2, then 1: the band ends at x = 3 however wide the error says it is.
  CurveSeries s{"s",
                {1, 2, 3, 4, 5, 6},
                {0.5, 0.5, 0.5, 0.5, 0.5, 0.5},
                {0.1, 0.1, 0.1, 0.1, 0.1, 0.1},
                {2, 2, 2, 1, 1, 1},
                {}};
  CurveSeries other{"other", {1, 6}, {0.0, 0.0}, {0, 0}, {2, 2}, {}};
  CurveFigureOptions options;
  options.width_px = 640;
  options.height_px = 400;
  PlotFrame frame;
  const Image image = plot_curves({s, other}, options, &frame);
  const auto tint_at = [&](double x) {
    const Eigen::Vector2d p = frame.pixel(x, 0.56);
    return image.at(int(p.x()), int(p.y()));
  };
  EXPECT_LT(tint_at(2.0)[0], 230);  // band: blue tint, little red
  EXPECT_GT(tint_at(5.0)[0], 220);  // no band: white (or grid)
  EXPECT_GT(tint_at(5.0)[2], 220);
}

TEST(FigureCurvesTest, SeedsTextSaysWhereRunsEnd) {
  EXPECT_EQ(seeds_text({20, 10}), "2 seeds, 1 after epoch 10");
  EXPECT_EQ(seeds_text({10, 20}), "2 seeds, 1 after epoch 10");
  EXPECT_EQ(seeds_text({8, 8, 8}), "3 seeds");
  EXPECT_EQ(seeds_text({5}), "1 seed");
  EXPECT_EQ(seeds_text({10, 15, 20}), "3 seeds, 2 after epoch 10, 1 after epoch 15");
  EXPECT_EQ(seeds_text({10, 10, 20}), "3 seeds, 1 after epoch 10");
  EXPECT_EQ(seeds_text({10, 20, 20}), "3 seeds, 2 after epoch 10");
}

// CIE L*a*b* of an sRGB colour (D65).
std::array<double, 3> lab(const std::array<double, 3>& linear) {
  const double x = (0.4124 * linear[0] + 0.3576 * linear[1] + 0.1805 * linear[2]) / 0.95047,
               y = 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2],
               z = (0.0193 * linear[0] + 0.1192 * linear[1] + 0.9505 * linear[2]) / 1.08883;
  const auto f = [](double t) {
    return t > std::pow(6.0 / 29, 3) ? std::cbrt(t) : t / (3 * std::pow(6.0 / 29, 2)) + 4.0 / 29;
  };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

std::array<double, 3> linear_rgb(Rgb c) {
  std::array<double, 3> l{};
  for (int i = 0; i < 3; ++i) {
    const double v = c[i] / 255.0;
    l[i] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  }
  return l;
}

// CIEDE2000 colour difference (Sharma, Wu and Dalal's formulation).
double ciede2000(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  const double deg = M_PI / 180.0;
  const double c1 = std::hypot(p[1], p[2]), c2 = std::hypot(q[1], q[2]);
  const double cb7 = std::pow((c1 + c2) / 2, 7);
  const double g = 0.5 * (1 - std::sqrt(cb7 / (cb7 + std::pow(25.0, 7))));
  const double a1 = (1 + g) * p[1], a2 = (1 + g) * q[1];
  const double c1p = std::hypot(a1, p[2]), c2p = std::hypot(a2, q[2]);
  const auto hue = [&](double b, double a) {
    const double h = std::atan2(b, a) / deg;
    return h < 0 ? h + 360 : h;
  };
  const double h1 = hue(p[2], a1), h2 = hue(q[2], a2);
  double dh = 0, hb = h1 + h2;
  if (c1p * c2p != 0) {
    dh = h2 - h1;
    if (dh > 180) dh -= 360;
    if (dh < -180) dh += 360;
    hb = std::abs(h1 - h2) <= 180 ? (h1 + h2) / 2
         : h1 + h2 < 360          ? (h1 + h2 + 360) / 2
                                  : (h1 + h2 - 360) / 2;
  }
  const double dl = q[0] - p[0], dc = c2p - c1p;
  const double dhh = 2 * std::sqrt(c1p * c2p) * std::sin(dh / 2 * deg);
  const double lb = (p[0] + q[0]) / 2, cbp = (c1p + c2p) / 2;
  const double t = 1 - 0.17 * std::cos((hb - 30) * deg) + 0.24 * std::cos(2 * hb * deg) +
                   0.32 * std::cos((3 * hb + 6) * deg) - 0.20 * std::cos((4 * hb - 63) * deg);
  const double sl = 1 + 0.015 * (lb - 50) * (lb - 50) / std::sqrt(20 + (lb - 50) * (lb - 50));
  const double sc = 1 + 0.045 * cbp, sh = 1 + 0.015 * cbp * t;
  const double cbp7 = std::pow(cbp, 7);
  const double rt = -2 * std::sqrt(cbp7 / (cbp7 + std::pow(25.0, 7))) *
                    std::sin(60 * std::exp(-std::pow((hb - 275) / 25, 2)) * deg);
  return std::sqrt(std::pow(dl / sl, 2) + std::pow(dc / sc, 2) + std::pow(dhh / sh, 2) +
                   rt * (dc / sc) * (dhh / sh));
}

TEST(FigureCurvesTest, TheFirstSixColoursDifferAlsoForColourBlindReaders) {
  // Machado, Oliveira and Fernandes (2009), severity 1, on linear RGB.
  using Matrix = std::array<std::array<double, 3>, 3>;
  const Matrix normal = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const Matrix protan = {{{0.152286, 1.052583, -0.204868},
                          {0.114503, 0.786281, 0.099216},
                          {-0.003882, -0.048116, 1.051998}}};
  const Matrix deutan = {{{0.367322, 0.860646, -0.227968},
                          {0.280085, 0.672501, 0.047413},
                          {-0.011820, 0.042940, 0.968881}}};
  const Matrix tritan = {{{1.255528, -0.076749, -0.178779},
                          {-0.078411, 0.930809, 0.147602},
                          {0.004733, 0.691367, 0.303900}}};
  const auto seen = [](Rgb c, const Matrix& m) {
    const auto l = linear_rgb(c);
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i)
      out[i] = std::clamp(m[i][0] * l[0] + m[i][1] * l[1] + m[i][2] * l[2], 0.0, 1.0);
    return lab(out);
  };
  // The palette's vermillion (213, 94, 0) and orange (230, 159, 0), hard to tell apart
  // where lines cluster, are 22 apart; the six now at least 30, and 15 for colour-blind eyes.
  for (const auto& [m, least] : {std::pair{normal, 30.0}, std::pair{protan, 15.0},
                                 std::pair{deutan, 15.0}, std::pair{tritan, 15.0}})
    for (std::size_t i = 0; i < 6; ++i)
      for (std::size_t j = i + 1; j < 6; ++j)
        EXPECT_GE(ciede2000(seen(series_colour(i), m), seen(series_colour(j), m)), least)
            << i << " " << j;
  EXPECT_LT(ciede2000(lab(linear_rgb({213, 94, 0})), lab(linear_rgb({230, 159, 0}))), 25.0);
  // Every colour stands out from the white background.
  for (std::size_t i = 0; i < 8; ++i) EXPECT_LT(lab(linear_rgb(series_colour(i)))[0], 80.0) << i;
}

TEST(FigureCurvesTest, EverySeriesHasItsOwnDashAndMarker) {
  // Told apart in greyscale too: the first six differ in dash pattern and in marker; any
  // two of the first 24 differ in colour or dash pattern.
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = i + 1; j < 6; ++j) {
      EXPECT_NE(series_style(i).dash_px, series_style(j).dash_px) << i << " " << j;
      EXPECT_NE(series_style(i).marker, series_style(j).marker) << i << " " << j;
    }
  for (std::size_t i = 0; i < 24; ++i)
    for (std::size_t j = i + 1; j < 24; ++j)
      EXPECT_TRUE(series_style(i).colour != series_style(j).colour ||
                  series_style(i).dash_px != series_style(j).dash_px)
          << i << " " << j;
  EXPECT_TRUE(series_style(0).dash_px.empty());  // the first line is solid
  // Drawn: along a flat dashed line its colour comes and goes; the solid one stays.
  CurveSeries solid{"solid", {0, 10}, {0.8, 0.8}, {}, {1, 1}, {}};
  CurveSeries dashed{"dashed", {0, 10}, {0.2, 0.2}, {}, {1, 1}, {}};
  CurveFigureOptions options;
  options.width_px = 800;
  options.height_px = 400;
  PlotFrame frame;
  const Image image = plot_curves({solid, dashed}, options, &frame);
  const auto runs_of = [&](double y, Rgb colour) {
    const int row = static_cast<int>(std::lround(frame.pixel(0, y).y()));
    // Gaps of 3 px or more: a marker's white rim leaves narrower ones.
    int gaps = 0, coloured = 0, gap = 0;
    for (int x = frame.left_px + 2; x < frame.right_px - 2; ++x) {
      bool is = false;
      for (int dy = -1; dy <= 1; ++dy) is |= near_colour(image.at(x, row + dy), colour, 60);
      coloured += is;
      gaps += is && gap >= 3;
      gap = is ? 0 : gap + 1;
    }
    return std::pair{gaps, coloured};
  };
  const auto [solid_gaps, solid_px] = runs_of(0.8, series_colour(0));
  const auto [dashed_gaps, dashed_px] = runs_of(0.2, series_colour(1));
  EXPECT_EQ(solid_gaps, 0);
  EXPECT_GT(dashed_gaps, 20);
  EXPECT_GT(dashed_px, (frame.right_px - frame.left_px) / 2);
}

TEST(FigureCurvesTest, OneLegendUnderThePanelsOffTheData) {
  // Six methods over two panels: one legend for both, under the axes, its entries in
  // columns; inside its box only the swatches carry the series' colours.
  const auto panels = figure_like(6);
  for (const auto& [w, h] : {std::pair{800, 560}, std::pair{500, 350}}) {
    CurveFigureLayout layout;
    const Image image = plot_curve_panels(panels, figure_options(w, h), &layout);
    ASSERT_EQ(layout.legend_entries.size(), 6u);
    EXPECT_TRUE(layout.legend.inside(image.width, image.height));
    int rows_seen = 0, last_y = -1;
    for (const auto& entry : layout.legend_entries) {
      if (entry.swatch.y != last_y) ++rows_seen;
      last_y = entry.swatch.y;
      EXPECT_TRUE(entry.name.box.inside(image.width, image.height));
    }
    EXPECT_LE(rows_seen, 2) << w;  // 1000 px and more hold three columns or more
    for (const auto& panel : layout.panels) {
      EXPECT_FALSE(layout.legend.overlaps(frame_box(panel.frame))) << w;
      // The axes keep nearly all of a panel's width.
      EXPECT_GT(panel.frame.right_px - panel.frame.left_px, w * 0.6) << w;
    }
    for (std::size_t k = 0; k < 6; ++k) {
      const PixelBox& swatch = layout.legend_entries[k].swatch;
      EXPECT_GT(count_colour(image, swatch, series_colour(k), 30), 10) << w << " " << k;
      // Outside the swatches (grown by the marker's rim), the legend has no series colour.
      int stray = 0;
      for (int y = layout.legend.y; y < layout.legend.y + layout.legend.height; ++y)
        for (int x = layout.legend.x; x < layout.legend.x + layout.legend.width; ++x) {
          bool in_swatch = false;
          for (const auto& entry : layout.legend_entries)
            in_swatch |= PixelBox{entry.swatch.x - 2, entry.swatch.y - 2, entry.swatch.width + 4,
                                  entry.swatch.height + 4}
                             .overlaps({x, y, 1, 1});
          stray += !in_swatch && near_colour(image.at(x, y), series_colour(k), 30) &&
                   series_colour(k) != Rgb{0, 0, 0};
        }
      EXPECT_EQ(stray, 0) << w << " " << k;
    }
  }
}

TEST(FigureCurvesTest, NothingOverlapsOrLeavesTheImageAtAnySize) {
  auto panels = figure_like(6);
  for (auto& panel : panels) panel.series[2].raw_mean = panel.series[2].mean;
  for (const auto& [w, h] : {std::pair{960, 600}, std::pair{800, 560}, std::pair{800, 450},
                             std::pair{760, 560}, std::pair{500, 350}, std::pair{420, 300}}) {
    CurveFigureOptions options = figure_options(w, h);
    options.title = "Figure 6";
    options.legend_title = "method";
    options.note +=
        "\nsmoothed: each seed's EMA, weight 0.6 (as TensorBoard); faint: the "
        "unsmoothed mean";
    options.marks = {{30.0, 1, "reward.delta1 = 80"}, {32.0, 3, "fork of a (epoch 3)"}};
    for (const std::size_t count : {std::size_t{1}, panels.size()}) {
      const std::vector<CurvePanel> some(panels.begin(), panels.begin() + count);
      // Both panels with all this text fit above 500x350; one panel, or a smaller size,
      // may not, and is then refused with a size that holds it, which is checked instead.
      CurveFigureLayout layout;
      try {
        layout = lay_out_curve_figure(some, options);
      } catch (const std::invalid_argument& e) {
        ASSERT_TRUE(count == 1 || w * h <= 500 * 350) << w << "x" << h << ": " << e.what();
        const std::string message = e.what();
        const auto at = message.rfind(" is ");
        ASSERT_NE(message.find("the smallest size at least"), std::string::npos) << message;
        CurveFigureOptions larger = options;
        ASSERT_EQ(
            std::sscanf(message.c_str() + at + 4, "%dx%d", &larger.width_px, &larger.height_px), 2)
            << message;
        layout = lay_out_curve_figure(some, larger);
      }
      const std::vector<TextBox> boxes = text_boxes(layout);
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        EXPECT_TRUE(boxes[i].box.inside(layout.width_px, layout.height_px))
            << w << "x" << h << " " << boxes[i].lines[0];
        for (std::size_t j = i + 1; j < boxes.size(); ++j)
          EXPECT_FALSE(boxes[i].box.overlaps(boxes[j].box))
              << w << "x" << h << " '" << boxes[i].lines[0] << "' and '" << boxes[j].lines[0]
              << "'";
        for (const auto& panel : layout.panels)
          EXPECT_FALSE(boxes[i].box.overlaps(frame_box(panel.frame)))
              << w << "x" << h << " " << boxes[i].lines[0];
      }
      for (const auto& panel : layout.panels) {
        EXPECT_TRUE(frame_box(panel.frame).inside(layout.width_px, layout.height_px));
        EXPECT_FALSE(panel.y_label.lines.empty());
        EXPECT_EQ(panel.mark_labels.size(), 2u);
      }
    }
  }
}

TEST(FigureCurvesTest, TheYLabelIsDrawnWhenThePanelIsShorterThanIt) {
  // At 800x450 the success rate's label (about 400 px at full size) is longer than the axes
  // are high: it wraps, whole, and its column left of the tick labels has ink.
  const auto panels = figure_like(4);
  for (const auto& [w, h] : {std::pair{800, 450}, std::pair{760, 560}, std::pair{500, 350}}) {
    CurveFigureLayout layout;
    const Image image = plot_curve_panels(panels, figure_options(w, h), &layout);
    for (std::size_t p = 0; p < 2; ++p) {
      const TextBox& label = layout.panels[p].y_label;
      ASSERT_FALSE(label.lines.empty()) << w << "x" << h;
      EXPECT_TRUE(label.vertical);
      std::string text;
      for (const auto& line : label.lines) text += (text.empty() ? "" : " ") + line;
      EXPECT_EQ(text, panels[p].y_label) << w << "x" << h;  // not shortened
      const PlotFrame& frame = layout.panels[p].frame;
      EXPECT_LE(label.box.height, frame.bottom_px - frame.top_px);
      EXPECT_LT(label.box.x + label.box.width, frame.left_px);
      // Ink (dark pixels) down the label's column band, over most of its height.
      int inked_rows = 0;
      for (int y = label.box.y; y < label.box.y + label.box.height; ++y) {
        bool ink = false;
        for (int x = label.box.x; x < label.box.x + label.box.width; ++x)
          ink |= image.at(x, y)[0] < 120;
        inked_rows += ink;
      }
      EXPECT_GT(inked_rows, label.box.height * 0.8) << w << "x" << h << " panel " << p;
    }
  }
  // A panel tall enough keeps the label on one line.
  CurveFigureOptions tall = figure_options(800, 900);
  const CurveFigureLayout layout = lay_out_curve_figure(panels, tall);
  EXPECT_EQ(layout.panels[0].y_label.lines.size(), 1u);
}

TEST(FigureCurvesTest, TooSmallAPanelIsRefusedWithTheSmallestSize) {
  const auto panels = figure_like(6);
  try {
    lay_out_curve_figure(panels, figure_options(220, 160));
    FAIL() << "220x160 accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const auto at = message.find("the smallest size at least 220x160 is ");
    ASSERT_NE(at, std::string::npos) << message;
    int w = 0, h = 0;
    ASSERT_EQ(std::sscanf(message.c_str() + at + 38, "%dx%d", &w, &h), 2) << message;
    EXPECT_GE(w, 220);
    EXPECT_GT(h, 160);
    EXPECT_NO_THROW(lay_out_curve_figure(panels, figure_options(w, h))) << message;
    EXPECT_THROW(lay_out_curve_figure(panels, figure_options(w, h - 10)), std::invalid_argument);
  }
}

TEST(FigureCurvesTest, PanelsSideBySideUnderTheTitle) {
  CurveSeries up{"up", {1, 2, 3}, {0.0, 0.5, 1.0}, {0, 0, 0}, {1, 1, 1}, {}};
  CurveSeries down{"down", {1, 2, 3}, {30.0, 20.0, 10.0}, {0, 0, 0}, {1, 1, 1}, {}};
  CurveFigureOptions options;
  options.width_px = 400;
  options.height_px = 300;
  CurveFigureLayout layout;
  Image image = plot_curve_panels({{"(a) up", "rate", {up}}, {"(b) down", "reward", {down}}},
                                  options, &layout);
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, 300);
  // Series 0 of both panels is one legend entry, named as each panel names it.
  ASSERT_EQ(layout.legend_entries.size(), 1u);
  EXPECT_EQ(layout.legend_entries[0].name.lines[0], "up / down");
  const int untitled_top = layout.panels[0].frame.top_px;
  options.title = "Figure";
  image = plot_curve_panels({{"(a) up", "rate", {up}}, {"(b) down", "reward", {down}}}, options,
                            &layout);
  EXPECT_EQ(image.height, 300 + layout.panels[0].frame.top_px - untitled_top);
  EXPECT_GT(image.height, 330);  // a strip for the figure's title
  ASSERT_EQ(layout.panels.size(), 2u);
  const auto& frames = layout.panels;
  EXPECT_GE(frames[1].frame.left_px, 400);
  EXPECT_GT(frames[0].frame.top_px, layout.title.box.y + layout.title.box.height);
  // Each panel's line where its frame says, in figure pixels.
  EXPECT_TRUE(curve_near(
      image, frames[0].frame, 1.5, [](double x) { return 0.5 * (x - 1); }, series_colour(0), 0));
  EXPECT_TRUE(curve_near(
      image, frames[1].frame, 2.5, [](double x) { return 40 - 10 * x; }, series_colour(0), 0));
  EXPECT_THROW(plot_curve_panels({}, options), std::invalid_argument);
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
  const std::vector<CurvePanel> panel = {{"", "", {a, b}}};
  const int plain = lay_out_curve_figure(panel, options).panels[0].frame.top_px;
  // Two marks far apart share one row of labels; a third beside the first needs a second.
  options.marks = {{2.0, 1, "reward.delta1 = 80"}, {4.5, 0, "x = 1"}};
  CurveFigureLayout layout;
  const Image image = plot_curve_panels(panel, options, &layout);
  const PlotFrame one_row = layout.panels[0].frame;
  EXPECT_EQ(one_row.top_px, plain + 16);
  options.marks.push_back({2.1, 0, "reward.delta2 = 3"});
  EXPECT_EQ(lay_out_curve_figure(panel, options).panels[0].frame.top_px, plain + 32);
  // The first mark: series 1's colour in dashes down the plot at x = 2 and a triangle on
  // the axis; away from it, not.
  const int x = int(std::lround(one_row.pixel(2.0, 0).x()));
  const int b_row = int(std::lround(one_row.pixel(2.0, 1).y()));
  int dashes = 0, elsewhere = 0;
  for (int y = one_row.top_px + 1; y < one_row.bottom_px; ++y) {
    if (std::abs(y - b_row) <= 8) continue;  // series b's own line and markers
    dashes += near_colour(image.at(x, y), series_colour(1), 30);
    elsewhere += near_colour(image.at(x + 25, y), series_colour(1), 30);
  }
  const int span = one_row.bottom_px - one_row.top_px;
  EXPECT_GT(dashes, span / 3);  // dashes of 4 px every 8 px
  EXPECT_LT(dashes, span);
  EXPECT_EQ(elsewhere, 0);
  EXPECT_TRUE(near_colour(image.at(x, one_row.bottom_px - 2), series_colour(1), 30));
  EXPECT_TRUE(near_colour(image.at(x + 3, one_row.bottom_px - 1), series_colour(1), 60));
  // Its label in the strip above the plot, right of the line, in its colour.
  const PixelBox label = layout.panels[0].mark_labels[0].box;
  EXPECT_LT(label.y + label.height, one_row.top_px);
  EXPECT_GT(label.x, x);
  EXPECT_GT(count_colour(image, label, series_colour(1), 60), 40);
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
