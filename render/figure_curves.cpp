// Figures 6 and 9: mean learning curves over runs with standard-error bands.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "render/figures.h"
#include "render/plot_ticks.h"
#include "sim/input/input_error.h"

namespace fragaria::render {
namespace {

cv::Scalar scalar(Rgb c) {
  return cv::Scalar(c[0], c[1], c[2]);
}  // images are RGB

cv::Point to_point(const Eigen::Vector2d& p) {
  // Sub-pixel precision for anti-aliased drawing: 4 fractional bits (shift = 4).
  return cv::Point(static_cast<int>(std::lround(p.x() * 16.0)),
                   static_cast<int>(std::lround(p.y() * 16.0)));
}

int text_width(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline).width;
}

constexpr double kRawAlpha = 0.3;  // the unsmoothed curve under a smoothed one
constexpr int kMarkRowPx = 16;     // a row of mark labels above the plot
constexpr double kMarkTextScale = 0.42;

// Where a mark's label goes: its row in the strip above the plot, and whether it reads
// to the left of its line (near the right edge) rather than to the right.
struct MarkLabel {
  int row = 0;
  bool left = false;
};

std::vector<MarkLabel> lay_out_marks(const std::vector<CurveMark>& marks, const PlotFrame& frame,
                                     int width_px) {
  std::vector<std::size_t> order(marks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return marks[a].x < marks[b].x; });
  std::vector<MarkLabel> labels(marks.size());
  std::vector<int> row_end;  // the right end of the last label in each row
  for (const std::size_t i : order) {
    const int x = static_cast<int>(frame.pixel(marks[i].x, frame.y_min).x());
    const int w = text_width(marks[i].label, kMarkTextScale);
    labels[i].left = x + 4 + w > width_px - 4;
    const int start = labels[i].left ? x - 4 - w : x + 4;
    int row = 0;
    while (row < static_cast<int>(row_end.size()) && row_end[row] + 8 > start) ++row;
    if (row == static_cast<int>(row_end.size())) row_end.push_back(0);
    row_end[row] = start + w;
    labels[i].row = row;
  }
  return labels;
}

// A dashed line in the series' colour from the label's row down to the x axis, a small
// triangle on the axis and the label.
void draw_mark(cv::Mat& image, const CurveMark& mark, const MarkLabel& label,
               const PlotFrame& frame, int strip_top) {
  const cv::Scalar colour = scalar(series_colour(mark.series));
  const int x = static_cast<int>(std::lround(frame.pixel(mark.x, frame.y_min).x()));
  const int text_y = strip_top + kMarkRowPx * label.row + 12;
  for (int y = text_y - 10; y < frame.bottom_px; y += 8)
    cv::line(image, cv::Point(x, y), cv::Point(x, std::min(y + 4, frame.bottom_px)), colour, 1);
  const std::vector<cv::Point> triangle = {
      {x, frame.bottom_px - 7}, {x - 5, frame.bottom_px}, {x + 5, frame.bottom_px}};
  cv::fillConvexPoly(image, triangle, colour, cv::LINE_AA);
  const int w = text_width(mark.label, kMarkTextScale);
  cv::putText(image, mark.label, cv::Point(label.left ? x - 4 - w : x + 4, text_y),
              cv::FONT_HERSHEY_SIMPLEX, kMarkTextScale, colour, 1, cv::LINE_AA);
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

Rgb series_colour(std::size_t index) {
  // Distinct hues that stay apart for colour-blind readers (Okabe-Ito order).
  static constexpr Rgb palette[] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115},   {204, 121, 167},
                                    {230, 159, 0}, {86, 180, 233}, {120, 120, 120}, {0, 0, 0}};
  return palette[index % std::size(palette)];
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
    throw InputError("smoothing weight " + std::to_string(weight) +
                                ": expected a value in [0, 1)");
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

Image plot_curves(const std::vector<CurveSeries>& series, const CurveFigureOptions& options,
                  PlotFrame* frame_out) {
  if (series.empty()) throw InputError("learning curves: no series to draw");
  if (options.width_px < 200 || options.height_px < 150)
    throw InputError("learning curves: size " + std::to_string(options.width_px) + "x" +
                                std::to_string(options.height_px) + ": expected at least 200x150");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : series) {
    if (s.x.size() != s.mean.size() ||
        (!s.standard_error.empty() && s.standard_error.size() != s.mean.size()) ||
        (!s.raw_mean.empty() && s.raw_mean.size() != s.mean.size()))
      throw InputError("learning curves: series '" + s.name +
                                  "' has x, mean, error and raw mean of different lengths");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.standard_error.empty() ? 0.0 : s.standard_error[i];
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.mean[i] - e);
      y_hi = std::max(y_hi, s.mean[i] + e);
      if (!s.raw_mean.empty()) {
        y_lo = std::min(y_lo, s.raw_mean[i]);
        y_hi = std::max(y_hi, s.raw_mean[i]);
      }
    }
  }
  if (!std::isfinite(x_lo))
    throw InputError("learning curves: the series hold no points");
  for (const auto& mark : options.marks) {
    if (mark.series >= series.size())
      throw InputError("learning curves: mark '" + mark.label + "' of series " +
                                  std::to_string(mark.series) + ", there are " +
                                  std::to_string(series.size()));
    x_lo = std::min(x_lo, mark.x);
    x_hi = std::max(x_hi, mark.x);
  }
  if (x_hi == x_lo) x_hi = x_lo + 1.0;
  if (y_hi == y_lo) {
    y_lo -= 0.5;
    y_hi += 0.5;
  }
  const double y_pad = 0.05 * (y_hi - y_lo);
  y_lo -= y_pad;
  y_hi += y_pad;

  const int title_h = options.title.empty() ? 16 : 44;
  PlotFrame frame;
  frame.x_min = x_lo;
  frame.x_max = x_hi;
  frame.y_min = y_lo;
  frame.y_max = y_hi;
  const std::vector<double> y_ticks = nice_ticks(y_lo, y_hi, 6);
  const double y_step = nice_tick_step(y_lo, y_hi, 6);
  int widest_y_label = 0;
  for (const double t : y_ticks)
    widest_y_label = std::max(widest_y_label, text_width(format_tick(t, y_step), 0.5));
  frame.left_px = 40 + widest_y_label + 12;
  frame.right_px = options.width_px - 36;  // room for half of the last x label
  std::vector<std::string> note_lines;     // the note, a line per '\n'
  for (std::size_t at = 0; !options.note.empty() && at <= options.note.size();) {
    const auto end = std::min(options.note.find('\n', at), options.note.size());
    note_lines.push_back(options.note.substr(at, end - at));
    at = end + 1;
  }
  const int note_h = 20 * static_cast<int>(note_lines.size());
  frame.bottom_px = options.height_px - 62 - note_h;

  // The legend: in the plot corner that no line crosses, else beside the plot, on the right.
  const int heading = options.legend_title.empty() ? 0 : 24;
  int names_w = 0;  // an entry: swatch, gap, name
  for (const auto& s : series) names_w = std::max(names_w, text_width(s.name, 0.55));
  const int legend_w = std::max(names_w + 56, text_width(options.legend_title, 0.55) + 20);

  // The marks' labels in rows of a strip above the plot, laid out on the narrowest plot
  // (the legend beside it), so that they stay apart on a wider one.
  PlotFrame narrowest = frame;
  narrowest.right_px = std::max(frame.left_px + 1, options.width_px - legend_w - 24);
  const std::vector<MarkLabel> labels = lay_out_marks(options.marks, narrowest, options.width_px);
  int label_rows = 0;
  for (const auto& l : labels) label_rows = std::max(label_rows, l.row + 1);
  frame.top_px = title_h + kMarkRowPx * label_rows;
  if (frame.bottom_px - frame.top_px < 40)
    throw InputError("learning curves: " + std::to_string(options.marks.size()) +
                                " marks need " + std::to_string(label_rows) +
                                " rows of labels, more than a panel " +
                                std::to_string(options.height_px) + " px high holds");
  const int legend_h = 12 + heading + 24 * static_cast<int>(series.size());
  const auto crossings = [&](const cv::Rect& box) {
    // Points along each line, not only its vertices: a line may cross a corner between two.
    std::size_t inside = 0;
    for (const auto& s : series)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        const std::size_t next = std::min(i + 1, s.x.size() - 1);
        for (int k = 0; k < 8; ++k) {
          const double t = k / 8.0;
          const Eigen::Vector2d p =
              frame.pixel((1 - t) * s.x[i] + t * s.x[next], (1 - t) * s.mean[i] + t * s.mean[next]);
          if (box.contains(cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())))) ++inside;
        }
      }
    return inside;
  };
  const cv::Rect corners[] = {
      {frame.right_px - legend_w - 10, frame.bottom_px - legend_h - 10, legend_w, legend_h},
      {frame.left_px + 10, frame.top_px + 10, legend_w, legend_h},
      {frame.right_px - legend_w - 10, frame.top_px + 10, legend_w, legend_h},
      {frame.left_px + 10, frame.bottom_px - legend_h - 10, legend_w, legend_h}};
  cv::Rect legend = corners[0];
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const auto& corner : corners) {
    const std::size_t inside = crossings(corner);
    if (inside < fewest) {
      fewest = inside;
      legend = corner;
    }
  }
  const bool beside = fewest > 0 && options.width_px - legend_w - 20 > frame.left_px + 200;
  if (beside) {
    frame.right_px = options.width_px - legend_w - 24;
    legend = cv::Rect(frame.right_px + 12, frame.top_px, legend_w, legend_h);
  }

  cv::Mat image(options.height_px, options.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar grid(228, 228, 228), axis(60, 60, 60), text(30, 30, 30);
  const std::vector<double> x_ticks = nice_ticks(x_lo, x_hi, 6);
  const double x_step = nice_tick_step(x_lo, x_hi, 6);
  for (const double t : x_ticks) {
    const Eigen::Vector2d p = frame.pixel(t, y_lo);
    cv::line(image, cv::Point(static_cast<int>(p.x()), frame.top_px),
             cv::Point(static_cast<int>(p.x()), frame.bottom_px), grid, 1);
    const std::string label = format_tick(t, x_step);
    cv::putText(
        image, label,
        cv::Point(static_cast<int>(p.x()) - text_width(label, 0.5) / 2, frame.bottom_px + 22),
        cv::FONT_HERSHEY_SIMPLEX, 0.5, text, 1, cv::LINE_AA);
  }
  for (const double t : y_ticks) {
    const Eigen::Vector2d p = frame.pixel(x_lo, t);
    cv::line(image, cv::Point(frame.left_px, static_cast<int>(p.y())),
             cv::Point(frame.right_px, static_cast<int>(p.y())), grid, 1);
    const std::string label = format_tick(t, y_step);
    cv::putText(image, label,
                cv::Point(frame.left_px - 8 - text_width(label, 0.5), static_cast<int>(p.y()) + 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.5, text, 1, cv::LINE_AA);
  }

  // The unsmoothed means faint, then the bands (blended), then the mean lines over them.
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.raw_mean.empty()) continue;
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      line.push_back(to_point(frame.pixel(s.x[i], s.raw_mean[i])));
    cv::Mat layer = image.clone();
    cv::polylines(layer, std::vector<std::vector<cv::Point>>{line}, false, scalar(series_colour(k)),
                  1, cv::LINE_AA, 4);
    cv::addWeighted(layer, kRawAlpha, image, 1.0 - kRawAlpha, 0.0, image);
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.standard_error.empty() || s.x.size() < 2) continue;
    std::vector<cv::Point> band;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      band.push_back(to_point(frame.pixel(s.x[i], s.mean[i] + s.standard_error[i])));
    for (std::size_t i = s.x.size(); i-- > 0;)
      band.push_back(to_point(frame.pixel(s.x[i], s.mean[i] - s.standard_error[i])));
    cv::Mat layer = image.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{band}, scalar(series_colour(k)),
                 cv::LINE_AA, 4);
    cv::addWeighted(layer, 0.22, image, 0.78, 0.0, image);
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      line.push_back(to_point(frame.pixel(s.x[i], s.mean[i])));
    if (line.size() == 1)
      cv::circle(image, line[0], 3 * 16, scalar(series_colour(k)), cv::FILLED, cv::LINE_AA, 4);
    cv::polylines(image, std::vector<std::vector<cv::Point>>{line}, false, scalar(series_colour(k)),
                  2, cv::LINE_AA, 4);
  }
  cv::rectangle(image, cv::Point(frame.left_px, frame.top_px),
                cv::Point(frame.right_px, frame.bottom_px), axis, 1);
  for (std::size_t m = 0; m < options.marks.size(); ++m)
    draw_mark(image, options.marks[m], labels[m], frame, title_h);

  // Axis labels and title.
  cv::putText(image, options.x_label,
              cv::Point((frame.left_px + frame.right_px - text_width(options.x_label, 0.6)) / 2,
                        options.height_px - 16 - note_h),
              cv::FONT_HERSHEY_SIMPLEX, 0.6, text, 1, cv::LINE_AA);
  for (std::size_t i = 0; i < note_lines.size(); ++i)
    cv::putText(image, note_lines[i],
                cv::Point(frame.left_px, options.height_px - 10 -
                                             20 * static_cast<int>(note_lines.size() - 1 - i)),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
  if (!options.y_label.empty()) {
    const int w = text_width(options.y_label, 0.6);
    cv::Mat label(28, w + 8, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, options.y_label, cv::Point(4, 20), cv::FONT_HERSHEY_SIMPLEX, 0.6, text, 1,
                cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int top = std::clamp((frame.top_px + frame.bottom_px - rotated.rows) / 2, 0,
                               options.height_px - rotated.rows);
    if (rotated.rows <= options.height_px)
      rotated.copyTo(image(cv::Rect(6, top, rotated.cols, rotated.rows)));
  }
  if (!options.title.empty())
    cv::putText(image, options.title,
                cv::Point((options.width_px - text_width(options.title, 0.75, 2)) / 2, 30),
                cv::FONT_HERSHEY_SIMPLEX, 0.75, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);

  cv::rectangle(image, legend, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, legend, cv::Scalar(180, 180, 180), 1);
  if (heading > 0)
    cv::putText(image, options.legend_title, cv::Point(legend.x + 10, legend.y + 24),
                cv::FONT_HERSHEY_SIMPLEX, 0.55, text, 1, cv::LINE_AA);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const int y = legend.y + 18 + heading + 24 * static_cast<int>(k);
    cv::line(image, cv::Point(legend.x + 10, y), cv::Point(legend.x + 40, y),
             scalar(series_colour(k)), 3, cv::LINE_AA);
    cv::putText(image, series[k].name, cv::Point(legend.x + 48, y + 6), cv::FONT_HERSHEY_SIMPLEX,
                0.55, text, 1, cv::LINE_AA);
  }
  if (frame_out) *frame_out = frame;
  return to_image(image);
}

Image plot_curve_panels(const std::vector<CurvePanel>& panels, const CurveFigureOptions& options,
                        std::vector<PlotFrame>* frames) {
  if (panels.empty()) throw InputError("learning curves: no panel to draw");
  const int title_h = options.title.empty() ? 0 : 44;
  const int width = options.width_px * static_cast<int>(panels.size());
  cv::Mat figure(options.height_px + title_h, width, CV_8UC3, cv::Scalar(255, 255, 255));
  if (frames) frames->clear();
  for (std::size_t i = 0; i < panels.size(); ++i) {
    CurveFigureOptions one = options;
    one.title = panels[i].title;
    one.y_label = panels[i].y_label;
    PlotFrame frame;
    const Image panel = plot_curves(panels[i].series, one, &frame);
    const int left = options.width_px * static_cast<int>(i);
    for (int y = 0; y < panel.height; ++y)
      std::copy_n(panel.rgb.begin() + static_cast<std::ptrdiff_t>(y) * panel.width * 3,
                  panel.width * 3, figure.ptr<std::uint8_t>(y + title_h) + left * 3);
    if (frames) {
      frame.left_px += left;
      frame.right_px += left;
      frame.top_px += title_h;
      frame.bottom_px += title_h;
      frames->push_back(frame);
    }
  }
  if (!options.title.empty())
    cv::putText(figure, options.title,
                cv::Point((width - text_width(options.title, 0.8, 2)) / 2, 32),
                cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  return to_image(figure);
}

}  // namespace fragaria::render
