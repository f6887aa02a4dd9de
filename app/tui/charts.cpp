#include "app/tui/charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "app/tui/params_panel.h"
#include "rl/rundir/events.h"

namespace fragaria::app::tui {
namespace {

// Cell glyphs: the ASCII fallbacks second.
char32_t glyph(bool unicode, char32_t fancy, char32_t plain) {
  return unicode ? fancy : plain;
}

int decimals_for(double step) {
  for (int d = 0; d < 6; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 6;
}

}  // namespace

int utf8_length(const std::string& text) {
  int n = 0;
  for (unsigned char c : text) n += (c & 0xC0) != 0x80;
  return n;
}

std::vector<double> ema_smooth(const std::vector<double>& values, double weight) {
  std::vector<double> out;
  out.reserve(values.size());
  double last = 0.0;
  int count = 0;
  for (double v : values) {
    if (!std::isfinite(v)) {
      out.push_back(v);
      continue;
    }
    last = last * weight + (1.0 - weight) * v;
    ++count;
    const double debias = weight >= 1.0 ? 1.0 : 1.0 - std::pow(weight, count);
    out.push_back(last / debias);
  }
  return out;
}

AxisTicks nice_axis(double lo, double hi, int max_ticks, bool fixed) {
  if (!(hi > lo)) hi = lo + 1.0;
  max_ticks = std::max(2, max_ticks);
  const double raw = (hi - lo) / (max_ticks - 1);
  double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  AxisTicks axis;
  for (int attempt = 0; attempt < 40; ++attempt) {
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      const double step = m * magnitude;
      if (step < raw * (1 - 1e-9)) continue;
      const double a = fixed ? lo : std::floor(lo / step + 1e-9) * step;
      const double b = fixed ? hi : std::ceil(hi / step - 1e-9) * step;
      std::vector<double> ticks;
      for (double t = std::ceil(a / step - 1e-9) * step; t <= b + step * 1e-9; t += step)
        ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
      if (static_cast<int>(ticks.size()) <= max_ticks || attempt == 39) {
        axis.lo = a;
        axis.hi = b > a ? b : a + step;
        axis.step = step;
        axis.ticks = std::move(ticks);
        return axis;
      }
    }
    magnitude *= 10.0;
  }
  return axis;
}

std::string axis_label(double value, double step, AxisUnit unit) {
  const char* suffix = "";
  if (unit == AxisUnit::Percent) {
    value *= 100.0;
    step *= 100.0;
    suffix = "%";
  } else if (std::abs(step) >= 1e6) {
    value /= 1e6;
    step /= 1e6;
    suffix = "M";
  } else if (std::abs(step) >= 1e3) {
    value /= 1e3;
    step /= 1e3;
    suffix = "k";
  }
  const int decimals = decimals_for(std::abs(step));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string text = buf;
  if (text.find('.') != std::string::npos) {  // "-15.0k" reads as "-15k"
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text.find_first_not_of("-0.") == std::string::npos)  // no "-0", no "0k"
    return unit == AxisUnit::Percent ? "0%" : "0";
  return text + suffix;
}

ColumnSpan epoch_columns(int index, int epochs_total, int width) {
  epochs_total = std::max(1, epochs_total);
  width = std::max(1, width);
  auto edge = [&](std::int64_t i) {
    return static_cast<int>(std::min<std::int64_t>(width, i * width / epochs_total));
  };
  const int first = std::min(width - 1, edge(index));
  return {first, std::max(first + 1, edge(index + 1))};
}

std::vector<int> epoch_ticks(int epochs_total, int width) {
  epochs_total = std::max(1, epochs_total);
  width = std::max(1, width);
  const int label_width = static_cast<int>(std::to_string(epochs_total).size());
  int step = 1;
  for (int magnitude = 1;; magnitude *= 10) {
    bool found = false;
    for (int m : {1, 2, 5}) {
      step = m * magnitude;
      const double spacing = static_cast<double>(step) * width / epochs_total;
      if (spacing >= label_width + 2 || step >= epochs_total) {
        found = true;
        break;
      }
    }
    if (found) break;
  }
  std::vector<int> ticks{0};
  for (int epoch = step; epoch <= epochs_total; epoch += step) {
    if (epoch - 1 > 0) ticks.push_back(epoch - 1);  // epoch numbers are 1-based
  }
  return ticks;
}

namespace {

// A series' value in each plot column (NaN where it has none): the epochs of a column
// averaged, an epoch repeated over the columns it spans.
std::vector<double> column_values(const std::vector<double>& values, int total, int width) {
  std::vector<double> sum(width, 0.0);
  std::vector<int> count(width, 0);
  for (int i = 0; i < static_cast<int>(values.size()); ++i) {
    if (!std::isfinite(values[i])) continue;
    const ColumnSpan span = epoch_columns(i, total, width);
    for (int c = span.first; c < span.last && c < width; ++c) {
      sum[c] += values[i];
      ++count[c];
    }
  }
  for (int c = 0; c < width; ++c)
    sum[c] = count[c] ? sum[c] / count[c] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

}  // namespace

void draw_epoch_chart(Canvas& canvas, const Rect& area, const EpochChart& chart) {
  if (area.empty()) return;
  const bool u = chart.unicode;
  int n = 0;  // the longest series
  for (const auto& s : chart.series) n = std::max(n, static_cast<int>(s.values.size()));
  const int total = std::max({chart.epochs_total, n, 1});
  const bool epoch_labels = area.height >= 4;
  const int bar_rows = std::max(1, area.height - (epoch_labels ? 2 : 1));
  const bool smooth = chart.smoothing > 0.0;
  const bool bars = chart.series.size() == 1 && !chart.points;

  double lo = chart.y_min, hi = chart.y_max;
  if (!chart.fixed_range) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const auto& s : chart.series) {
      for (double v : s.values) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!std::isfinite(lo)) {
      lo = 0.0;
      hi = 1.0;
    } else if (hi == lo) {
      const double pad = lo != 0.0 ? std::abs(lo) * 0.1 : 1.0;
      lo -= pad;
      hi += pad;
    }
  }
  const AxisTicks axis = nice_axis(lo, hi, std::clamp(bar_rows / 3 + 1, 2, 6), chart.fixed_range);
  lo = axis.lo;
  hi = axis.hi;

  // The scale: labels right-aligned, then the axis line.
  std::vector<std::string> labels;
  int label_width = 0;
  for (double t : axis.ticks) {
    labels.push_back(axis_label(t, axis.step, chart.unit));
    label_width = std::max(label_width, utf8_length(labels.back()));
  }
  int gutter = label_width + 1;
  if (area.width - gutter < 4) gutter = 0;  // too narrow for a scale: bars only
  const int plot_col = area.col + gutter;
  const int plot_w = area.width - gutter;
  const int axis_row = area.row + bar_rows;
  const Style dim{Color::Default, attr::kDim};

  if (gutter > 0) {
    std::vector<bool> labelled(bar_rows, false);
    for (std::size_t i = 0; i < axis.ticks.size(); ++i) {
      const int boundary =
          static_cast<int>(std::lround((axis.ticks[i] - lo) / (hi - lo) * bar_rows));
      const int from_bottom = std::clamp(boundary == 0 ? 0 : boundary - 1, 0, bar_rows - 1);
      if (labelled[from_bottom]) continue;
      labelled[from_bottom] = true;
      const int row = area.row + bar_rows - 1 - from_bottom;
      const int pad = label_width - utf8_length(labels[i]);
      canvas.text(row, area.col + pad, labels[i], label_width, dim);
    }
    for (int r = 0; r < bar_rows; ++r) {
      const bool tick = labelled[bar_rows - 1 - r];
      canvas.put(area.row + r, plot_col - 1,
                 tick ? glyph(u, kTeeLeft, '+') : glyph(u, kVLine, '|'), dim);
    }
    canvas.put(axis_row, plot_col - 1, glyph(u, kBottomLeft, '+'), dim);
  }

  auto fraction = [&](double v) { return std::clamp((v - lo) / (hi - lo), 0.0, 1.0); };
  // The row (from the bottom) of the cell a value falls in.
  auto value_row = [&](double v) {
    return std::clamp(static_cast<int>(std::ceil(fraction(v) * bar_rows)) - 1, 0, bar_rows - 1);
  };
  // Marks: the columns of the epochs in which a live change applied or a fork started, and
  // whose (a fork's mark wins its column).
  std::vector<int> mark_series(plot_w, -1);
  std::vector<bool> fork_mark(plot_w, false);
  const auto mark = [&](int k, int e, bool fork) {
    if (e < 0 || e >= total) return;
    const int c = epoch_columns(e, total, plot_w).first;
    if (c >= plot_w || (fork_mark[c] && !fork)) return;
    mark_series[c] = k;
    fork_mark[c] = fork;
  };
  for (int k = 0; k < static_cast<int>(chart.series.size()); ++k) {
    for (int e : chart.series[k].change_epochs) mark(k, e, false);
    mark(k, chart.series[k].fork_epoch, true);
  }
  auto mark_style = [&](int k, std::uint8_t attrs) {
    return Style{bars ? Color::Accent : chart.series[k].color, attrs};
  };
  for (int c = 0; c < plot_w; ++c) {  // the dotted line above a mark, where nothing else is
    if (mark_series[c] < 0) continue;
    for (int r = 0; r < bar_rows; ++r)
      canvas.put(area.row + r, plot_col + c, glyph(u, U'\u2506', '|'),
                 mark_style(mark_series[c], attr::kDim));
  }

  if (bars) {
    const ChartSeries& series = chart.series.front();
    const auto raw = column_values(series.values, total, plot_w);
    const auto ema = smooth ? column_values(ema_smooth(series.values, chart.smoothing), total, plot_w)
                            : std::vector<double>(plot_w, std::nan(""));
    // U+2581..U+2588: one to eight eighths of a cell.
    static const char32_t kEighths[9] = {U' ',      U'\u2581', U'\u2582', U'\u2583', U'\u2584',
                                         U'\u2585', U'\u2586', U'\u2587', U'\u2588'};
    const Style bar_style{series.color, smooth ? attr::kDim : std::uint8_t{0}};
    for (int c = 0; c < plot_w; ++c) {
      if (!std::isfinite(raw[c])) continue;
      // Every value shows at least an eighth, so the lowest is not an empty column.
      const int eighths =
          std::max(1, static_cast<int>(std::lround(fraction(raw[c]) * bar_rows * 8)));
      const int smooth_row = std::isfinite(ema[c]) ? value_row(ema[c]) : -1;
      for (int r = 0; r < bar_rows; ++r) {  // r from the bottom
        const int row = area.row + bar_rows - 1 - r;
        const int in_cell = std::clamp(eighths - r * 8, 0, 8);
        if (r == smooth_row) {
          canvas.put(row, plot_col + c, glyph(u, U'\u2022', '*'), {Color::Accent, attr::kBold});
        } else if (in_cell > 0) {
          const char32_t g = u ? kEighths[in_cell] : in_cell >= 4 ? U'#' : r == 0 ? U'_' : U' ';
          canvas.put(row, plot_col + c, g, bar_style);
        }
      }
    }
  } else {
    // Points: each series its glyph and colour, the raw values faint under the average
    // when smoothed; later series are drawn over earlier ones.
    for (const auto& series : chart.series) {
      const auto raw = column_values(series.values, total, plot_w);
      const auto ema = smooth ? column_values(ema_smooth(series.values, chart.smoothing), total,
                                              plot_w)
                              : std::vector<double>{};
      const char32_t g = u ? series.glyph : static_cast<char32_t>(series.ascii);
      for (int c = 0; c < plot_w; ++c) {
        if (!std::isfinite(raw[c])) continue;
        const int row = area.row + bar_rows - 1 - value_row(raw[c]);
        canvas.put(row, plot_col + c, g,
                   {series.color, smooth ? attr::kDim : std::uint8_t{attr::kBold}});
      }
      for (int c = 0; smooth && c < plot_w; ++c) {
        if (!std::isfinite(ema[c])) continue;
        canvas.put(area.row + bar_rows - 1 - value_row(ema[c]), plot_col + c, g,
                   {series.color, attr::kBold});
      }
    }
  }
  if (n == 0) {
    const std::string none = "no epoch has finished yet";
    canvas.text(area.row + (bar_rows - 1) / 2, plot_col + std::max(0, (plot_w - 25) / 2), none,
                plot_w, dim);
  }

  // The x axis: ticks at the labelled epochs, marks at live changes; the epoch numbers under
  // it (a label closer than two blanks to the previous one is left out, and so is its tick).
  std::vector<bool> tick_at(plot_w, false);
  std::vector<std::pair<int, std::string>> epoch_labels_at;
  int free_from = 0;  // the first column a label may use
  for (int e : epoch_ticks(total, plot_w)) {
    std::string label = std::to_string(e + 1);
    const int width = static_cast<int>(label.size());
    const int tick = epoch_columns(e, total, plot_w).first;
    const int c = std::min(tick, plot_w - width);
    if (c < free_from) continue;
    tick_at[tick] = true;
    epoch_labels_at.emplace_back(c, std::move(label));
    free_from = c + width + 2;
  }
  for (int c = 0; c < plot_w; ++c) {
    if (mark_series[c] >= 0) {
      canvas.put(axis_row, plot_col + c,
                 fork_mark[c] ? glyph(u, U'\u25c6', 'F') : glyph(u, U'\u25b2', '^'),
                 mark_style(mark_series[c], attr::kBold));
    } else {
      canvas.put(axis_row, plot_col + c,
                 tick_at[c] ? glyph(u, kTeeUp, '+') : glyph(u, kHLine, '-'), dim);
    }
  }
  if (!epoch_labels) return;
  const int label_row = axis_row + 1;
  if (gutter > 0) {
    const std::string x_unit = gutter - 1 >= 5 ? "epoch" : "ep";
    canvas.text(label_row, plot_col - 1 - utf8_length(x_unit), x_unit, gutter - 1, dim);
  }
  for (const auto& [c, label] : epoch_labels_at)
    canvas.text(label_row, plot_col + c, label, static_cast<int>(label.size()), dim);
}

std::vector<std::string> schedule_plot(double lambda0, double horizon_steps, double total_steps,
                                       double current_step, const ChartOptions& options) {
  const int width = std::max(2, options.width);
  const int height = std::max(1, options.height);
  const double span = total_steps > 0 ? total_steps : std::max(1.0, horizon_steps);
  std::vector<int> row_of(width);
  for (int c = 0; c < width; ++c) {
    const double t = span * c / (width - 1);
    const double fraction = lambda0 > 0 ? dl2_lambda(lambda0, horizon_steps, t) / lambda0 : 0.0;
    row_of[c] = static_cast<int>(std::lround(fraction * (height - 1)));
  }
  const int now =
      std::clamp(static_cast<int>(std::lround(current_step / span * (width - 1))), 0, width - 1);
  std::vector<std::string> lines;
  for (int row = height - 1; row >= 0; --row) {
    std::string line;
    for (int c = 0; c < width; ++c) {
      if (row_of[c] == row) {
        line += options.unicode ? "\u2022" : "*";
      } else if (c == now) {
        line += options.unicode ? "\u2502" : "|";
      } else {
        line += " ";
      }
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace fragaria::app::tui

namespace fragaria::app::tui {

std::vector<std::pair<std::string, std::string>> event_fields(const std::string& line) {
  std::vector<std::pair<std::string, std::string>> fields;
  if (!rl::parse_json_fields(line, fields)) return {};
  return fields;
}

std::string format_event(const std::string& line) {
  auto fields = event_fields(line);
  if (fields.empty()) return line;
  auto take = [&](const std::string& k) -> std::optional<std::string> {
    for (auto it = fields.begin(); it != fields.end(); ++it) {
      if (it->first == k) {
        std::string v = it->second;
        fields.erase(it);
        return v;
      }
    }
    return std::nullopt;
  };
  std::string out;
  if (auto step = take("step")) out += "step " + *step + "  ";
  const auto type = take("type");
  if (type) out += *type + "  ";
  if (type && *type == "param" && !fields.empty()) {
    const auto key = take("key");
    const auto value = take("value");
    const auto previous = take("previous");
    if (key && value) {
      out += *key + " = " + *value;
      if (previous) out += " (was " + *previous + ")";
      out += "  ";
    }
  }
  for (const auto& [k, v] : fields) out += k + "=" + v + " ";
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::vector<std::string> wrap_words(const std::string& text, int width) {
  width = std::max(width, 1);
  std::vector<std::string> lines{""};
  std::size_t i = 0;
  while (i < text.size()) {
    // The spaces before a word, then the word.
    const std::size_t word_start = text.find_first_not_of(' ', i);
    if (word_start == std::string::npos) break;
    const std::size_t word_end = std::min(text.find(' ', word_start), text.size());
    const std::string gap = text.substr(i, word_start - i);
    const std::string word = text.substr(word_start, word_end - word_start);
    i = word_end;
    std::string& line = lines.back();
    if (!line.empty() && static_cast<int>(line.size() + gap.size() + word.size()) > width) {
      lines.push_back(word);  // a line break takes the gap's place
    } else {
      line += line.empty() ? "" : gap;
      line += word;
    }
    while (static_cast<int>(lines.back().size()) > width) {  // a word longer than a line
      std::string rest = lines.back().substr(static_cast<std::size_t>(width));
      lines.back().resize(static_cast<std::size_t>(width));
      lines.push_back(std::move(rest));
    }
  }
  return lines;
}

}  // namespace fragaria::app::tui
