// Figures 6 and 9: mean learning curves over runs with standard-error bands, drawn where
// lay_out_curve_figure (render/curve_layout.cpp) puts them.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "render/figures.h"
#include "render/plot_text.h"
#include "sim/input/input_error.h"

namespace fragaria::render {
namespace {

cv::Scalar scalar(Rgb c) {
  return cv::Scalar(c[0], c[1], c[2]);
}  // images are RGB

const cv::Scalar kWhite(255, 255, 255), kGrid(228, 228, 228), kAxis(60, 60, 60), kText(30, 30, 30),
    kNoteText(110, 110, 110), kLegendEdge(190, 190, 190);

constexpr double kRawAlpha = 0.3;  // the unsmoothed curve under a smoothed one
constexpr double kBandAlpha = 0.22;
constexpr int kLineThickness = 2;

cv::Point to_point(const Eigen::Vector2d& p) {
  // Sub-pixel precision for anti-aliased drawing: 4 fractional bits (shift = 4).
  return cv::Point(static_cast<int>(std::lround(p.x() * 16.0)),
                   static_cast<int>(std::lround(p.y() * 16.0)));
}

void draw_polyline(cv::Mat& image, const std::vector<cv::Point>& points, const cv::Scalar& colour,
                   int thickness) {
  if (points.size() >= 2)
    cv::polylines(image, std::vector<std::vector<cv::Point>>{points}, false, colour, thickness,
                  cv::LINE_AA, 4);
}

// A line through `points`, in the dash pattern (drawn and left-out lengths in turn, along
// the line and across its vertices; empty: solid).
void draw_dashed(cv::Mat& image, const std::vector<Eigen::Vector2d>& points,
                 const std::vector<int>& dash_px, const cv::Scalar& colour, int thickness) {
  if (points.size() < 2) return;
  std::vector<cv::Point> piece = {to_point(points[0])};
  if (dash_px.empty()) {
    for (std::size_t i = 1; i < points.size(); ++i) piece.push_back(to_point(points[i]));
    draw_polyline(image, piece, colour, thickness);
    return;
  }
  std::size_t element = 0;
  double left = dash_px[0];  // of the current element
  bool on = true;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d a = points[i - 1], b = points[i];
    const double length = (b - a).norm();
    double at = 0.0;
    while (length - at > left) {
      at += left;
      const Eigen::Vector2d p = a + (b - a) * (at / length);
      if (on) {
        piece.push_back(to_point(p));
        draw_polyline(image, piece, colour, thickness);
        piece.clear();
      } else {
        piece = {to_point(p)};
      }
      on = !on;
      element = (element + 1) % dash_px.size();
      left = dash_px[element];
    }
    left -= length - at;
    if (on) piece.push_back(to_point(b));
  }
  if (on) draw_polyline(image, piece, colour, thickness);
}

// A filled marker of about `radius` px around `centre`.
void draw_marker(cv::Mat& image, const Eigen::Vector2d& centre, CurveMarker marker,
                 const cv::Scalar& colour, double radius) {
  const auto at = [&](double dx, double dy) {
    return to_point(centre + Eigen::Vector2d(dx * radius, dy * radius));
  };
  std::vector<cv::Point> shape;
  switch (marker) {
    case CurveMarker::kCircle:
      cv::circle(image, to_point(centre), static_cast<int>(std::lround(radius * 16.0)), colour,
                 cv::FILLED, cv::LINE_AA, 4);
      return;
    case CurveMarker::kSquare:
      shape = {at(-0.85, -0.85), at(0.85, -0.85), at(0.85, 0.85), at(-0.85, 0.85)};
      break;
    case CurveMarker::kTriangle:
      shape = {at(0, -1.2), at(1.1, 0.8), at(-1.1, 0.8)};
      break;
    case CurveMarker::kDiamond:
      shape = {at(0, -1.25), at(1.0, 0), at(0, 1.25), at(-1.0, 0)};
      break;
    case CurveMarker::kTriangleDown:
      shape = {at(0, 1.2), at(1.1, -0.8), at(-1.1, -0.8)};
      break;
    case CurveMarker::kCross: {
      const int thick = std::max(2, static_cast<int>(std::lround(radius * 0.6)));
      cv::line(image, at(-1, -1), at(1, 1), colour, thick, cv::LINE_AA, 4);
      cv::line(image, at(-1, 1), at(1, -1), colour, thick, cv::LINE_AA, 4);
      return;
    }
  }
  cv::fillConvexPoly(image, shape, colour, cv::LINE_AA, 4);
}

// A marker with a white rim, so that it stands out from the lines under it.
void draw_rimmed_marker(cv::Mat& image, const Eigen::Vector2d& centre, const SeriesStyle& style,
                        double radius) {
  draw_marker(image, centre, style.marker, kWhite, radius + 1.5);
  draw_marker(image, centre, style.marker, scalar(style.colour), radius);
}

void draw_text(cv::Mat& image, const TextBox& t, const cv::Scalar& colour) {
  if (t.lines.empty() || t.box.width <= 0 || t.box.height <= 0) return;
  const int line_h = text_line_height_px(t.scale, t.thickness),
            ascent = text_ascent_px(t.scale, t.thickness);
  const int w = t.vertical ? t.box.height : t.box.width,
            h = t.vertical ? t.box.width : t.box.height;
  cv::Mat block(h, w, CV_8UC3, kWhite);
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    const int x = t.centred ? (w - text_width_px(t.lines[i], t.scale, t.thickness)) / 2 : 0;
    cv::putText(block, t.lines[i], cv::Point(x, static_cast<int>(i) * line_h + ascent),
                cv::FONT_HERSHEY_SIMPLEX, t.scale, colour, t.thickness, cv::LINE_AA);
  }
  if (t.vertical) {
    cv::Mat rotated;
    cv::rotate(block, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    block = rotated;
  }
  const cv::Rect target =
      cv::Rect(t.box.x, t.box.y, block.cols, block.rows) & cv::Rect(0, 0, image.cols, image.rows);
  if (target.area() == 0) return;
  // Text over white: the darker of the two, so that neighbouring ink stays.
  cv::Mat region = image(target);
  cv::min(region,
          block(cv::Rect(target.x - t.box.x, target.y - t.box.y, target.width, target.height)),
          region);
}

// The points of `values` at the series' x, in the pixels of `plot` (the axes' rectangle).
std::vector<Eigen::Vector2d> plot_points(const CurveSeries& s, const std::vector<double>& values,
                                         const PlotFrame& frame) {
  std::vector<Eigen::Vector2d> points;
  const Eigen::Vector2d origin(frame.left_px, frame.top_px);
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (std::isfinite(values[i])) points.push_back(frame.pixel(s.x[i], values[i]) - origin);
  return points;
}

// Markers along a line at evenly spaced x pixels, staggered by series so that they do
// not sit on each other.
void draw_line_markers(cv::Mat& plot, const std::vector<Eigen::Vector2d>& line,
                       const SeriesStyle& style, std::size_t k, std::size_t series_count) {
  if (line.size() == 1) {
    draw_rimmed_marker(plot, line[0], style, 4.0);
    return;
  }
  const int count = std::clamp(plot.cols / 90, 3, 12);
  for (int j = 0; j < count; ++j) {
    const double x = plot.cols *
                     (j + (static_cast<double>(k) + 0.5) / static_cast<double>(series_count)) /
                     count;
    for (std::size_t i = 1; i < line.size(); ++i) {
      const Eigen::Vector2d a = line[i - 1], b = line[i];
      if (a.x() <= x && x <= b.x() && b.x() > a.x()) {
        draw_rimmed_marker(plot, a + (b - a) * ((x - a.x()) / (b.x() - a.x())), style, 4.0);
        break;
      }
    }
  }
}

// The data of a panel inside its axes: the faint raw means, the bands (where two or more
// runs remain), the mean lines with their markers.
void draw_data(cv::Mat& image, const CurvePanel& panel, const PlotFrame& frame) {
  const cv::Rect axes(frame.left_px, frame.top_px, frame.right_px - frame.left_px + 1,
                      frame.bottom_px - frame.top_px + 1);
  cv::Mat plot = image(axes & cv::Rect(0, 0, image.cols, image.rows));
  const auto& series = panel.series;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.raw_mean.empty()) continue;
    std::vector<cv::Point> line;
    for (const auto& p : plot_points(s, s.raw_mean, frame)) line.push_back(to_point(p));
    cv::Mat layer = plot.clone();
    draw_polyline(layer, line, scalar(series_colour(k)), 1);
    cv::addWeighted(layer, kRawAlpha, plot, 1.0 - kRawAlpha, 0.0, plot);
  }
  const Eigen::Vector2d origin(frame.left_px, frame.top_px);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.standard_error.empty()) continue;
    cv::Mat layer = plot.clone();
    bool drawn = false;
    for (std::size_t from = 0; from < s.x.size();) {
      const auto banded = [&](std::size_t i) { return s.runs.empty() || s.runs[i] >= 2; };
      if (!banded(from)) {
        ++from;
        continue;
      }
      std::size_t to = from;
      while (to + 1 < s.x.size() && banded(to + 1)) ++to;
      if (to > from) {
        std::vector<cv::Point> band;
        for (std::size_t i = from; i <= to; ++i)
          band.push_back(to_point(frame.pixel(s.x[i], s.mean[i] + s.standard_error[i]) - origin));
        for (std::size_t i = to + 1; i-- > from;)
          band.push_back(to_point(frame.pixel(s.x[i], s.mean[i] - s.standard_error[i]) - origin));
        cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{band}, scalar(series_colour(k)),
                     cv::LINE_AA, 4);
        drawn = true;
      }
      from = to + 1;
    }
    if (drawn) cv::addWeighted(layer, kBandAlpha, plot, 1.0 - kBandAlpha, 0.0, plot);
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const SeriesStyle style = series_style(k);
    draw_dashed(plot, plot_points(series[k], series[k].mean, frame), style.dash_px,
                scalar(style.colour), kLineThickness);
  }
  for (std::size_t k = 0; k < series.size(); ++k)
    draw_line_markers(plot, plot_points(series[k], series[k].mean, frame), series_style(k), k,
                      series.size());
}

// A mark: a dashed line in its series' colour from its label down to the x axis, a small
// triangle on the axis, and the label.
void draw_mark(cv::Mat& image, const CurveMark& mark, const TextBox& label,
               const PlotFrame& frame) {
  const cv::Scalar colour = scalar(series_colour(mark.series));
  const int x = static_cast<int>(std::lround(frame.pixel(mark.x, frame.y_min).x()));
  for (int y = label.box.y; y < frame.bottom_px; y += 8)
    cv::line(image, cv::Point(x, y), cv::Point(x, std::min(y + 4, frame.bottom_px)), colour, 1);
  const std::vector<cv::Point> triangle = {
      {x, frame.bottom_px - 7}, {x - 5, frame.bottom_px}, {x + 5, frame.bottom_px}};
  cv::fillConvexPoly(image, triangle, colour, cv::LINE_AA);
  draw_text(image, label, colour);
}

void draw_panel(cv::Mat& image, const CurvePanelLayout& layout, const CurvePanel& panel,
                const CurveFigureOptions& options) {
  const PlotFrame& frame = layout.frame;
  for (const double t : layout.x_ticks) {
    const int x = static_cast<int>(std::lround(frame.pixel(t, frame.y_min).x()));
    cv::line(image, cv::Point(x, frame.top_px), cv::Point(x, frame.bottom_px), kGrid, 1);
  }
  for (const double t : layout.y_ticks) {
    const int y = static_cast<int>(std::lround(frame.pixel(frame.x_min, t).y()));
    cv::line(image, cv::Point(frame.left_px, y), cv::Point(frame.right_px, y), kGrid, 1);
  }
  draw_data(image, panel, frame);
  cv::rectangle(image, cv::Point(frame.left_px, frame.top_px),
                cv::Point(frame.right_px, frame.bottom_px), kAxis, 1);
  for (std::size_t m = 0; m < options.marks.size(); ++m)
    draw_mark(image, options.marks[m], layout.mark_labels[m], frame);
  for (const auto& label : layout.x_tick_labels) draw_text(image, label, kText);
  for (const auto& label : layout.y_tick_labels) draw_text(image, label, kText);
  draw_text(image, layout.x_label, kText);
  draw_text(image, layout.y_label, kText);
  draw_text(image, layout.title, cv::Scalar(0, 0, 0));
}

void draw_legend(cv::Mat& image, const CurveFigureLayout& layout) {
  const PixelBox& box = layout.legend;
  cv::rectangle(image, cv::Rect(box.x, box.y, box.width, box.height), kLegendEdge, 1);
  draw_text(image, layout.legend_title, kText);
  for (std::size_t k = 0; k < layout.legend_entries.size(); ++k) {
    const LegendEntryLayout& entry = layout.legend_entries[k];
    const SeriesStyle style = series_style(k);
    const double y = entry.swatch.y + entry.swatch.height / 2.0;
    draw_dashed(image,
                {Eigen::Vector2d(entry.swatch.x, y),
                 Eigen::Vector2d(entry.swatch.x + entry.swatch.width, y)},
                style.dash_px, scalar(style.colour), kLineThickness);
    draw_rimmed_marker(image, Eigen::Vector2d(entry.swatch.x + entry.swatch.width / 2.0, y), style,
                       4.0);
    draw_text(image, entry.name, kText);
  }
}

Image to_image(const cv::Mat& mat) {
  Image image(mat.cols, mat.rows);
  for (int y = 0; y < mat.rows; ++y)
    std::copy_n(mat.ptr<std::uint8_t>(y), mat.cols * 3,
                image.rgb.begin() + static_cast<std::ptrdiff_t>(y) * mat.cols * 3);
  return image;
}

}  // namespace

Eigen::Vector2d PlotFrame::pixel(double x, double y) const {
  const double u = (x - x_min) / (x_max - x_min), v = (y - y_min) / (y_max - y_min);
  return Eigen::Vector2d(left_px + u * (right_px - left_px), bottom_px - v * (bottom_px - top_px));
}

SeriesStyle series_style(std::size_t index) {
  // Okabe-Ito blue, Tol's vibrant red, Tol's muted teal, Okabe-Ito orange, black, Tol's
  // muted wine; then Tol's muted rose and bright cyan. The first six are at least 30 apart
  // (CIEDE2000) and 15 under simulated colour blindness (tests/render/test_figure_curves.cpp).
  static constexpr Rgb colours[] = {{0, 114, 178}, {204, 51, 17}, {68, 170, 153},  {230, 159, 0},
                                    {0, 0, 0},     {136, 34, 85}, {204, 102, 119}, {102, 204, 238}};
  static const std::vector<int> dashes[] = {
      {}, {12, 6}, {2, 5}, {12, 5, 2, 5}, {6, 5}, {12, 4, 2, 4, 2, 4}};
  static constexpr CurveMarker markers[] = {CurveMarker::kCircle,       CurveMarker::kSquare,
                                            CurveMarker::kTriangle,     CurveMarker::kDiamond,
                                            CurveMarker::kTriangleDown, CurveMarker::kCross};
  return {colours[index % std::size(colours)], dashes[index % std::size(dashes)],
          markers[index % std::size(markers)]};
}

Rgb series_colour(std::size_t index) {
  return series_style(index).colour;
}

CurveSeries mean_and_standard_error(std::string name,
                                    const std::vector<std::vector<double>>& x_per_run,
                                    const std::vector<std::vector<double>>& y_per_run) {
  if (x_per_run.empty() || x_per_run.size() != y_per_run.size())
    throw InputError("curve '" + name + "': " + std::to_string(x_per_run.size()) +
                     " x series and " + std::to_string(y_per_run.size()) +
                     " y series; expected the same number, at least one");
  std::size_t longest = 0;
  for (std::size_t r = 0; r < x_per_run.size(); ++r) {
    if (x_per_run[r].size() != y_per_run[r].size())
      throw InputError("curve '" + name + "', run " + std::to_string(r) + ": " +
                       std::to_string(x_per_run[r].size()) + " x values and " +
                       std::to_string(y_per_run[r].size()) + " y values");
    longest = std::max(longest, x_per_run[r].size());
  }
  CurveSeries series;
  series.name = std::move(name);
  for (std::size_t epoch = 0; epoch < longest; ++epoch) {
    double sum_x = 0.0, sum_y = 0.0;
    int n = 0;
    for (std::size_t r = 0; r < y_per_run.size(); ++r)
      if (epoch < y_per_run[r].size()) {
        sum_x += x_per_run[r][epoch];
        sum_y += y_per_run[r][epoch];
        ++n;
      }
    const double mean = sum_y / n;
    double squares = 0.0;
    for (std::size_t r = 0; r < y_per_run.size(); ++r)
      if (epoch < y_per_run[r].size())
        squares += (y_per_run[r][epoch] - mean) * (y_per_run[r][epoch] - mean);
    series.x.push_back(sum_x / n);
    series.mean.push_back(mean);
    // The population standard deviation, as the paper's tables take it (docs/statistics.md).
    series.standard_error.push_back(
        n > 1 ? std::sqrt(squares / n) / std::sqrt(static_cast<double>(n)) : 0.0);
    series.runs.push_back(n);
  }
  return series;
}

std::vector<double> smooth_ema(const std::vector<double>& values, double weight) {
  if (!(weight >= 0.0 && weight < 1.0))
    throw InputError("smoothing weight " + std::to_string(weight) + ": expected a value in [0, 1)");
  const bool constant =
      std::all_of(values.begin(), values.end(), [&](double v) { return v == values.front(); });
  if (constant || weight == 0.0) return values;
  std::vector<double> smoothed;
  double average = 0.0, kept = 1.0;  // kept: weight^(values averaged so far)
  for (const double v : values) {
    if (!std::isfinite(v)) {
      smoothed.push_back(v);
      continue;
    }
    average = weight * average + (1.0 - weight) * v;
    kept *= weight;
    smoothed.push_back(average / (1.0 - kept));
  }
  return smoothed;
}

std::string seeds_text(const std::vector<std::size_t>& epochs_per_run) {
  std::vector<std::size_t> lengths = epochs_per_run;
  std::sort(lengths.begin(), lengths.end());
  const std::size_t n = lengths.size();
  std::string text = std::to_string(n) + (n == 1 ? " seed" : " seeds");
  // After each length shorter than the longest, the runs that go on.
  for (std::size_t i = 0; i + 1 < n && lengths[i] < lengths.back(); ++i)
    if (lengths[i + 1] != lengths[i])
      text += ", " + std::to_string(n - i - 1) + " after epoch " + std::to_string(lengths[i]);
  return text;
}

Image plot_curve_panels(const std::vector<CurvePanel>& panels, const CurveFigureOptions& options,
                        CurveFigureLayout* layout_out) {
  const CurveFigureLayout layout = lay_out_curve_figure(panels, options);
  cv::Mat image(layout.height_px, layout.width_px, CV_8UC3, kWhite);
  for (std::size_t p = 0; p < panels.size(); ++p)
    draw_panel(image, layout.panels[p], panels[p], options);
  draw_text(image, layout.title, cv::Scalar(0, 0, 0));
  draw_legend(image, layout);
  draw_text(image, layout.note, kNoteText);
  if (layout_out) *layout_out = layout;
  return to_image(image);
}

Image plot_curves(const std::vector<CurveSeries>& series, const CurveFigureOptions& options,
                  PlotFrame* frame) {
  CurveFigureOptions one = options;
  one.title.clear();
  CurveFigureLayout layout;
  Image image = plot_curve_panels({{options.title, options.y_label, series}}, one, &layout);
  if (frame) *frame = layout.panels[0].frame;
  return image;
}

}  // namespace fragaria::render
