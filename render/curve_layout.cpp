// Figures 6 and 9: where the panels, their axes and text, the legend and the note go.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "render/figures.h"
#include "render/plot_text.h"
#include "render/plot_ticks.h"
#include "sim/input/input_error.h"

namespace fragaria::render {
namespace {

constexpr int kPadPx = 6;             // from the image's and a panel's edges
constexpr int kMinPlotWidthPx = 160;  // the axes, below which a figure is not drawn
constexpr int kMinPlotHeightPx = 120;
constexpr double kTitleScale = 0.7, kFigureTitleScale = 0.8, kTitleMinScale = 0.45;
constexpr double kLabelScale = 0.6, kLabelMinScale = 0.4;  // axis labels
constexpr double kTickScale = 0.5;
constexpr double kLegendScale = 0.5, kLegendMinScale = 0.4;
constexpr double kNoteScale = 0.45;
constexpr double kMarkScale = 0.42, kMarkMinScale = 0.35;
constexpr int kMarkRowPx = 16;    // a row of mark labels above the axes
constexpr int kSwatchPx = 40;     // a legend entry's stretch of line
constexpr int kLegendGapPx = 18;  // between the legend's columns
constexpr int kTickGapPx = 8;     // from the axes to the tick labels
constexpr int kMaxSizePx = 8192;  // as parse_image_size

TextBox text_box(const FittedText& fitted, bool vertical = false, bool centred = true) {
  TextBox t;
  t.lines = fitted.lines;
  t.scale = fitted.scale;
  t.thickness = fitted.thickness;
  t.vertical = vertical;
  t.centred = centred;
  t.box.width = vertical ? fitted.height_px() : fitted.width_px;
  t.box.height = vertical ? fitted.width_px : fitted.height_px();
  return t;
}

// Text under or over the axes, where height is dear: one line, shrunk to at most
// `one_line_min`, else up to two lines down to `min_scale`.
FittedText fit_across(const std::string& text, int width_px, double scale, double one_line_min,
                      double min_scale, int thickness = 1) {
  const FittedText one = fit_text(text, width_px, scale, one_line_min, 1, thickness);
  return one.shortened ? fit_text(text, width_px, scale, min_scale, 2, thickness) : one;
}

// One line of tick text at (centre x or right end, centre y).
TextBox tick_box(const std::string& text, int x, int y, bool right_aligned) {
  const int w = text_width_px(text, kTickScale),
            h = text_ascent_px(kTickScale) + text_descent_px(kTickScale);
  TextBox t;
  t.lines = {text};
  t.scale = kTickScale;
  t.box = {right_aligned ? x - w : x - w / 2, y - h / 2, w, h};
  return t;
}

// The data ranges of a panel: its points with their bands and raw means, and the marks.
PlotFrame data_range(const std::vector<CurveSeries>& series, const std::vector<CurveMark>& marks,
                     const std::string& panel) {
  if (series.empty()) throw InputError("learning curves" + panel + ": no series to draw");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : series) {
    if (s.x.size() != s.mean.size() ||
        (!s.standard_error.empty() && s.standard_error.size() != s.mean.size()) ||
        (!s.raw_mean.empty() && s.raw_mean.size() != s.mean.size()) ||
        (!s.runs.empty() && s.runs.size() != s.mean.size()))
      throw InputError("learning curves: series '" + s.name +
                       "' has x, mean, error, runs and raw mean of different lengths");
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
  if (!std::isfinite(x_lo) || !std::isfinite(y_lo) || !std::isfinite(x_hi) || !std::isfinite(y_hi))
    throw InputError("learning curves" + panel + ": the series hold no (finite) points");
  for (const auto& mark : marks) {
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
  PlotFrame frame;
  frame.x_min = x_lo;
  frame.x_max = x_hi;
  frame.y_min = y_lo - y_pad;
  frame.y_max = y_hi + y_pad;
  return frame;
}

// The legend's names: series i as the panels name it, different names joined by " / ".
std::vector<std::string> legend_names(const std::vector<CurvePanel>& panels) {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> seen;
  for (const auto& panel : panels)
    for (std::size_t i = 0; i < panel.series.size(); ++i) {
      if (i == names.size()) {
        names.push_back(panel.series[i].name);
        seen.push_back({panel.series[i].name});
      } else if (std::find(seen[i].begin(), seen[i].end(), panel.series[i].name) == seen[i].end()) {
        names[i] += " / " + panel.series[i].name;
        seen[i].push_back(panel.series[i].name);
      }
    }
  return names;
}

// Mark labels in rows of the strip above the axes, in x order; a label near the panel's
// right edge reads to the left of its line. Returns the rows needed.
int place_mark_labels(const std::vector<CurveMark>& marks, const PlotFrame& frame, int panel_left,
                      int panel_right, int strip_top, std::vector<TextBox>& labels) {
  std::vector<std::size_t> order(marks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return marks[a].x < marks[b].x; });
  labels.assign(marks.size(), TextBox{});
  std::vector<int> row_end;  // the right end of the last label in each row
  for (const std::size_t i : order) {
    const int x = static_cast<int>(std::lround(frame.pixel(marks[i].x, frame.y_min).x()));
    TextBox label = text_box(fit_text(marks[i].label, panel_right - panel_left - 2 * kPadPx,
                                      kMarkScale, kMarkMinScale, 1),
                             false, false);
    const int w = label.box.width;
    int start = x + 4 + w > panel_right - kPadPx ? x - 4 - w : x + 4;
    start = std::clamp(start, panel_left + kPadPx, panel_right - kPadPx - w);
    int row = 0;
    while (row < static_cast<int>(row_end.size()) && row_end[row] + 8 > start) ++row;
    if (row == static_cast<int>(row_end.size())) row_end.push_back(0);
    row_end[row] = start + w;
    label.box.x = start;
    label.box.y = strip_top + kMarkRowPx * row + 2;
    labels[i] = std::move(label);
  }
  return static_cast<int>(row_end.size());
}

// The panels' and figure's layout at one panel size, or why the size is too small.
std::optional<CurveFigureLayout> try_layout(const std::vector<CurvePanel>& panels,
                                            const CurveFigureOptions& options,
                                            const std::vector<PlotFrame>& ranges, int panel_w,
                                            int panel_h, std::string& why) {
  CurveFigureLayout layout;
  const int n = static_cast<int>(panels.size());
  layout.width_px = panel_w * n;
  const int figure_w = layout.width_px;

  int title_h = 0;
  if (!options.title.empty()) {
    layout.title = text_box(fit_across(options.title, figure_w - 2 * kPadPx, kFigureTitleScale, 0.6,
                                       kTitleMinScale, 2));
    layout.title.box.x = (figure_w - layout.title.box.width) / 2;
    layout.title.box.y = 10;
    title_h = layout.title.box.height + 18;
  }
  layout.height_px = title_h + panel_h;

  // The legend under the panels: as many columns as fit (each as wide as its widest
  // entry), rows as few as those allow, then the columns evened out over the rows.
  const std::vector<std::string> names = legend_names(panels);
  const int entries = static_cast<int>(names.size());
  const int room = figure_w - 2 * kPadPx - 16;
  int title_w = 0, columns = 0;
  std::vector<int> column_w;
  double scale = kLegendScale;
  for (int step = 0; columns == 0; ++step) {
    scale = std::max(kLegendScale - 0.05 * step, kLegendMinScale);
    title_w = options.legend_title.empty()
                  ? 0
                  : text_width_px(options.legend_title, scale, 2) + kLegendGapPx;
    for (int c = entries; c >= 1 && columns == 0; --c) {
      const int rows = (entries + c - 1) / c, even = (entries + rows - 1) / rows;
      column_w.assign(even, 0);
      for (int k = 0; k < entries; ++k)
        column_w[k % even] =
            std::max(column_w[k % even], kSwatchPx + 8 + text_width_px(names[k], scale));
      int total = title_w - kLegendGapPx;
      for (const int w : column_w) total += w + kLegendGapPx;
      if (total <= room) columns = even;
    }
    if (columns == 0 && scale <= kLegendMinScale) {
      why = "a legend entry is wider than the figure";
      return std::nullopt;
    }
  }
  const int rows = (entries + columns - 1) / columns;
  const int text_h = text_ascent_px(scale) + text_descent_px(scale);
  const int row_h = std::max(text_h + 8, 20);
  std::vector<int> column_x = {8 + title_w};
  for (const int w : column_w) column_x.push_back(column_x.back() + w + kLegendGapPx);
  layout.legend.width = column_x.back() - kLegendGapPx + 8;
  layout.legend.height = rows * row_h + 8;

  // The note at the bottom, as wide as the figure, under the legend centred; or, when that
  // takes less height, beside the legend on its left, the legend then on the right.
  const int bottom = layout.height_px - kPadPx;
  layout.legend.x = (figure_w - layout.legend.width) / 2;
  layout.legend.y = bottom - layout.legend.height;
  int strip_top = layout.legend.y;  // of the legend and the note
  if (!options.note.empty()) {
    const auto note_in = [&](int width) {
      return text_box(
          fit_text(options.note, width, kNoteScale, kNoteScale, std::numeric_limits<int>::max()),
          false, false);
    };
    layout.note = note_in(figure_w - 2 * kPadPx);
    const int beside_w = figure_w - 2 * kPadPx - layout.legend.width - 24;
    const TextBox beside = note_in(std::max(beside_w, 1));
    if (beside_w >= 200 && beside.box.width <= beside_w &&
        std::max(beside.box.height, layout.legend.height) <
            layout.note.box.height + 8 + layout.legend.height) {
      layout.note = beside;
      layout.legend.x = figure_w - kPadPx - layout.legend.width;
      layout.note.box.y = bottom - layout.note.box.height;
      strip_top = std::min(layout.legend.y, layout.note.box.y);
    } else {
      layout.note.box.y = bottom - layout.note.box.height;
      layout.legend.y = layout.note.box.y - 8 - layout.legend.height;
      strip_top = layout.legend.y;
    }
    layout.note.box.x = kPadPx;
  }
  if (!options.legend_title.empty()) {
    layout.legend_title.lines = {options.legend_title};
    layout.legend_title.scale = scale;
    layout.legend_title.thickness = 2;
    layout.legend_title.centred = false;
    layout.legend_title.box = {layout.legend.x + 8, layout.legend.y + 4 + (row_h - text_h) / 2,
                               title_w - kLegendGapPx, text_h};
  }
  for (int k = 0; k < entries; ++k) {
    const int x = layout.legend.x + column_x[k % columns],
              y = layout.legend.y + 4 + (k / columns) * row_h;
    LegendEntryLayout entry;
    entry.swatch = {x, y + row_h / 2 - 6, kSwatchPx, 12};
    entry.name.lines = {names[k]};
    entry.name.scale = scale;
    entry.name.centred = false;
    entry.name.box = {x + kSwatchPx + 8, y + (row_h - text_h) / 2, text_width_px(names[k], scale),
                      text_h};
    layout.legend_entries.push_back(std::move(entry));
  }
  const int panels_bottom = strip_top - 6;

  // The panels: the strip of mark labels needs as many rows as the axes' width gives, and
  // the axes' width depends on the y label, fitted to their height: until the rows hold.
  const int tick_h = text_ascent_px(kTickScale) + text_descent_px(kTickScale);
  const int x_ticks_top = tick_h / 2 + 3;  // below the lowest y tick label's box
  for (int mark_rows = 0;;) {
    int rows_needed = 0;
    layout.panels.clear();
    for (int p = 0; p < n; ++p) {
      const int x0 = panel_w * p, y0 = title_h;
      CurvePanelLayout panel;
      panel.frame = ranges[p];
      PlotFrame& frame = panel.frame;
      int top = y0 + 8;
      if (!panels[p].title.empty()) {
        panel.title = text_box(fit_across(panels[p].title, panel_w - 2 * kPadPx, kTitleScale, 0.55,
                                          kTitleMinScale, 2));
        panel.title.box.x = x0 + (panel_w - panel.title.box.width) / 2;
        panel.title.box.y = top;
        top += panel.title.box.height + 4;
      }
      const int strip_top = top;
      frame.top_px = top + kMarkRowPx * mark_rows + tick_h / 2 + 4;
      int below = panels_bottom;
      if (!options.x_label.empty()) {
        panel.x_label = text_box(
            fit_across(options.x_label, panel_w - 2 * kPadPx, kLabelScale, 0.45, kLabelMinScale));
        below -= panel.x_label.box.height + 4;
      }
      frame.bottom_px = below - x_ticks_top - tick_h - 2;
      const int plot_h = frame.bottom_px - frame.top_px;
      if (plot_h < kMinPlotHeightPx) {
        why = "the axes would be " + std::to_string(std::max(plot_h, 0)) + " px high, under " +
              std::to_string(kMinPlotHeightPx);
        return std::nullopt;
      }

      // y: ticks about every 40 px, their labels right of the y label.
      const int y_target = std::clamp(plot_h / 40, 2, 6);
      panel.y_ticks = nice_ticks(frame.y_min, frame.y_max, y_target);
      panel.y_step = nice_tick_step(frame.y_min, frame.y_max, y_target);
      int widest_y = 0;
      for (const double t : panel.y_ticks)
        widest_y = std::max(widest_y, text_width_px(format_tick(t, panel.y_step), kTickScale));
      int left = x0 + kPadPx;
      if (!panels[p].y_label.empty()) {
        // Two lines, shrunk if need be; a third before it is shortened.
        FittedText label = fit_text(panels[p].y_label, plot_h, kLabelScale, kLabelMinScale, 2);
        if (label.shortened)
          label = fit_text(panels[p].y_label, plot_h, kLabelScale, kLabelMinScale, 3);
        panel.y_label = text_box(label, true);
        panel.y_label.box.x = left;
        panel.y_label.box.y = (frame.top_px + frame.bottom_px - panel.y_label.box.height) / 2;
        left += panel.y_label.box.width + 6;
      }
      frame.left_px = left + widest_y + kTickGapPx;

      // x: as many ticks (up to 6) as leave their labels apart; room on the right for
      // half of the last one.
      for (int target = 6;; --target) {
        panel.x_ticks = nice_ticks(frame.x_min, frame.x_max, target);
        panel.x_step = nice_tick_step(frame.x_min, frame.x_max, target);
        int widest_x = 0;
        for (const double t : panel.x_ticks)
          widest_x = std::max(widest_x, text_width_px(format_tick(t, panel.x_step), kTickScale));
        const int last_w =
            text_width_px(format_tick(panel.x_ticks.back(), panel.x_step), kTickScale);
        frame.right_px = x0 + panel_w - std::max(14, last_w / 2 + kPadPx);
        const double spacing =
            panel.x_step / (frame.x_max - frame.x_min) * (frame.right_px - frame.left_px);
        if (spacing >= widest_x + 12 || target <= 2) break;
      }
      const int plot_w = frame.right_px - frame.left_px;
      if (plot_w < kMinPlotWidthPx) {
        why = "the axes would be " + std::to_string(std::max(plot_w, 0)) + " px wide, under " +
              std::to_string(kMinPlotWidthPx);
        return std::nullopt;
      }
      for (const double t : panel.x_ticks) {
        const int x = static_cast<int>(std::lround(frame.pixel(t, frame.y_min).x()));
        TextBox label = tick_box(format_tick(t, panel.x_step), x, 0, false);
        label.box.y = frame.bottom_px + x_ticks_top;
        panel.x_tick_labels.push_back(std::move(label));
      }
      for (const double t : panel.y_ticks) {
        const int y = static_cast<int>(std::lround(frame.pixel(frame.x_min, t).y()));
        panel.y_tick_labels.push_back(
            tick_box(format_tick(t, panel.y_step), frame.left_px - kTickGapPx, y, true));
      }
      if (!panel.x_label.lines.empty()) {
        panel.x_label.box.x =
            std::clamp((frame.left_px + frame.right_px - panel.x_label.box.width) / 2, x0 + kPadPx,
                       x0 + panel_w - kPadPx - panel.x_label.box.width);
        panel.x_label.box.y = frame.bottom_px + x_ticks_top + tick_h + 4;
      }
      rows_needed = std::max(rows_needed, place_mark_labels(options.marks, frame, x0, x0 + panel_w,
                                                            strip_top, panel.mark_labels));
      layout.panels.push_back(std::move(panel));
    }
    if (rows_needed <= mark_rows) break;
    mark_rows = rows_needed;
  }
  return layout;
}

}  // namespace

bool PixelBox::overlaps(const PixelBox& other) const {
  return x < other.x + other.width && other.x < x + width && y < other.y + other.height &&
         other.y < y + height;
}

bool PixelBox::inside(int image_width_px, int image_height_px) const {
  return x >= 0 && y >= 0 && x + width <= image_width_px && y + height <= image_height_px;
}

CurveFigureLayout lay_out_curve_figure(const std::vector<CurvePanel>& panels,
                                       const CurveFigureOptions& options) {
  if (panels.empty()) throw InputError("learning curves: no panel to draw");
  std::vector<PlotFrame> ranges;
  for (std::size_t p = 0; p < panels.size(); ++p)
    ranges.push_back(data_range(panels[p].series, options.marks,
                                panels.size() > 1 ? " (panel " + std::to_string(p + 1) + ")" : ""));
  const int w = options.width_px, h = options.height_px;
  std::string why;
  if (w > 0 && h > 0)
    if (auto layout = try_layout(panels, options, ranges, w, h, why)) return std::move(*layout);
  // Too small: of the sizes at least as wide and as high as asked that hold it, the one of
  // least area. A size that holds the figure holds it wider or higher too, so each width
  // (in steps of 10 px) has a least height, found by bisection.
  std::string ignored;
  const auto holds = [&](int width, int height) {
    return try_layout(panels, options, ranges, width, height, ignored).has_value();
  };
  const int at_least_w = std::max(w, 16), at_least_h = std::max(h, 16);
  int fit_w = 0, fit_h = 0;
  for (int cw = at_least_w; cw <= kMaxSizePx; cw += 10) {
    if (fit_w > 0 && static_cast<long>(cw) * at_least_h >= static_cast<long>(fit_w) * fit_h) break;
    if (!holds(cw, kMaxSizePx)) continue;
    int low = at_least_h, high = kMaxSizePx;
    while (low < high) {
      const int mid = low + (high - low) / 2;
      if (holds(cw, mid))
        high = mid;
      else
        low = mid + 1;
    }
    if (fit_w == 0 || static_cast<long>(cw) * low < static_cast<long>(fit_w) * fit_h) {
      fit_w = cw;
      fit_h = low;
    }
  }
  const std::string asked = std::to_string(w) + "x" + std::to_string(h);
  if (fit_w == 0)
    throw InputError("learning curves: a panel of " + asked + " px is too small to draw " +
                     std::to_string(panels.size()) + " panel" + (panels.size() == 1 ? "" : "s") +
                     " legibly (" + why + "), and no size up to " + std::to_string(kMaxSizePx) +
                     " px holds it");
  throw InputError("learning curves: a panel of " + asked + " px is too small to draw " +
                   std::to_string(panels.size()) + " panel" + (panels.size() == 1 ? "" : "s") +
                   " legibly (" + why + "); the smallest size at least " + asked + " is " +
                   std::to_string(fit_w) + "x" + std::to_string(fit_h));
}

}  // namespace fragaria::render
