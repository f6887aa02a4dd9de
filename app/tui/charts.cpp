#include "app/tui/charts.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "app/tui/params_panel.h"

namespace fragaria::app::tui {
namespace {

// U+2581..U+2588: one to eight eighths of a cell.
const char* const kEighths[9] = {" ",      "\u2581", "\u2582", "\u2583", "\u2584",
                                 "\u2585", "\u2586", "\u2587", "\u2588"};

void value_range(const std::vector<double>& values, const ChartOptions& options, double& lo,
                 double& hi) {
  lo = options.y_min;
  hi = options.y_max;
  if (lo == hi) {
    lo = 0.0;
    hi = 0.0;
    for (double v : values) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (hi <= lo) hi = lo + 1.0;
}

}  // namespace

int utf8_length(const std::string& text) {
  int n = 0;
  for (unsigned char c : text) n += (c & 0xC0) != 0x80;
  return n;
}

std::vector<double> bucket_series(const std::vector<double>& values, int width) {
  const auto count = static_cast<std::int64_t>(values.size());
  if (width <= 0) return {};
  if (count <= width) return values;
  std::vector<double> sums(width, 0.0);
  std::vector<int> counts(width, 0);
  for (std::int64_t i = 0; i < count; ++i) {
    const int c = bucket_column(i, count, width);
    sums[c] += values[i];
    ++counts[c];
  }
  for (int c = 0; c < width; ++c) sums[c] = counts[c] ? sums[c] / counts[c] : 0.0;
  return sums;
}

int bucket_column(std::int64_t index, std::int64_t count, int width) {
  if (count <= width) return static_cast<int>(index);
  return static_cast<int>(std::min<std::int64_t>(width - 1, index * width / count));
}

std::vector<std::string> column_chart(const std::vector<double>& values,
                                      const std::vector<int>& mark_columns,
                                      const ChartOptions& options) {
  const int width = std::max(1, options.width);
  const int height = std::max(1, options.height);
  const auto columns = bucket_series(values, width);
  double lo = 0, hi = 0;
  value_range(columns, options, lo, hi);
  std::vector<bool> marked(width, false);
  for (int c : mark_columns) {
    if (c >= 0 && c < width) marked[c] = true;
  }
  // Height of each column in eighths of a cell.
  std::vector<int> eighths(width, -1);  // -1: no data
  for (int c = 0; c < static_cast<int>(columns.size()); ++c) {
    const double v = std::isfinite(columns[c]) ? columns[c] : lo;
    const double fraction = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    eighths[c] = static_cast<int>(std::lround(fraction * height * 8));
  }
  std::vector<std::string> lines;
  for (int row = height - 1; row >= 0; --row) {  // top row first
    std::string line;
    for (int c = 0; c < width; ++c) {
      const int in_cell = eighths[c] < 0 ? 0 : std::clamp(eighths[c] - row * 8, 0, 8);
      if (in_cell == 0) {
        line += marked[c] ? (options.unicode ? "\u2506" : "|") : " ";
      } else if (options.unicode) {
        line += kEighths[in_cell];
      } else {
        line += in_cell >= 4 ? "#" : (row == 0 ? "_" : " ");
      }
    }
    lines.push_back(line);
  }
  std::string axis;
  for (int c = 0; c < width; ++c) {
    axis += marked[c] ? (options.unicode ? "\u25b2" : "^") : (options.unicode ? "\u2500" : "-");
  }
  lines.push_back(axis);
  return lines;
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
  // Flat objects only: "key": number | string | true/false/null; strings may hold \" escapes.
  std::vector<std::pair<std::string, std::string>> fields;
  std::size_t i = line.find('{');
  if (i == std::string::npos) return {};
  ++i;
  auto skip_space = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  };
  auto read_string = [&](std::string& out) {
    if (i >= line.size() || line[i] != '"') return false;
    for (++i; i < line.size() && line[i] != '"'; ++i) {
      if (line[i] == '\\' && i + 1 < line.size()) ++i;
      out += line[i];
    }
    if (i >= line.size()) return false;
    ++i;
    return true;
  };
  for (;;) {
    skip_space();
    if (i < line.size() && line[i] == '}') break;
    std::string key, value;
    if (!read_string(key)) return {};
    skip_space();
    if (i >= line.size() || line[i] != ':') return {};
    ++i;
    skip_space();
    if (i < line.size() && line[i] == '"') {
      if (!read_string(value)) return {};
    } else {
      while (i < line.size() && line[i] != ',' && line[i] != '}') value += line[i++];
      while (!value.empty() && value.back() == ' ') value.pop_back();
      if (value.empty()) return {};
    }
    fields.emplace_back(std::move(key), std::move(value));
    skip_space();
    if (i < line.size() && line[i] == ',') {
      ++i;
      continue;
    }
    if (i < line.size() && line[i] == '}') break;
    return {};
  }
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
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!lines.back().empty() && static_cast<int>(lines.back().size() + 1 + w.size()) > width)
      lines.emplace_back();
    if (!lines.back().empty()) lines.back() += ' ';
    lines.back() += w;
    while (static_cast<int>(lines.back().size()) > width) {  // a word longer than a line
      std::string rest = lines.back().substr(static_cast<std::size_t>(width));
      lines.back().resize(static_cast<std::size_t>(width));
      lines.push_back(std::move(rest));
    }
  }
  return lines;
}

}  // namespace fragaria::app::tui
