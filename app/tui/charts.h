// Text charts for the dashboard: column charts of a series (Unicode eighth blocks,
// or '#' in ASCII), with marks at the columns where a live change applied, and a
// line plot of the Dynamic L2 schedule. Each returned line holds exactly `width`
// glyphs (UTF-8 encoded); utf8_length counts them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fragaria::app::tui {

struct ChartOptions {
  int width = 40;  // glyph columns
  int height = 6;  // rows of bars (plus one axis/mark row)
  bool unicode = true;
  // Lower and upper ends of the value axis; when equal, taken from the data (lower end
  // min(0, min value)).
  double y_min = 0.0, y_max = 0.0;
};

// The series value for each column: with more values than columns, consecutive values are
// averaged into buckets; with fewer, one column per value (left-aligned).
std::vector<double> bucket_series(const std::vector<double>& values, int width);
// The column (0-based) that series index `index` of `count` falls into.
int bucket_column(std::int64_t index, std::int64_t count, int width);

// height rows of bars, then one row with a mark ('^' or '▲') under each column listed in
// `mark_columns`. Empty cells above a marked column show a thin line ('|' or '┆').
std::vector<std::string> column_chart(const std::vector<double>& values,
                                      const std::vector<int>& mark_columns,
                                      const ChartOptions& options);

// lambda(t) over t in [0, total_steps], `height` rows, with the current step as a column
// of '│' (or '|'). Used for the DL2 schedule preview in the parameter panel.
std::vector<std::string> schedule_plot(double lambda0, double horizon_steps, double total_steps,
                                       double current_step, const ChartOptions& options);

// Glyphs in a UTF-8 string (continuation bytes not counted).
int utf8_length(const std::string& text);

// Breaks text into lines of at most `width` characters at spaces; a word longer than a line
// is cut.
std::vector<std::string> wrap_words(const std::string& text, int width);

}  // namespace fragaria::app::tui

namespace fragaria::app::tui {

// One events.jsonl line (a flat JSON object) as the event log shows it:
// `{"step":4000,"type":"param","key":"reward.delta1","value":80,"previous":100}` becomes
// "step 4000  param  reward.delta1 = 80 (was 100)"; other types list their fields as
// key=value. A line that is not such an object is returned as it is.
std::string format_event(const std::string& json_line);
// The fields of such a line in order (string values unquoted); empty if it is not one.
std::vector<std::pair<std::string, std::string>> event_fields(const std::string& json_line);

// Breaks text into lines of at most `width` characters at spaces; a word longer than a line
// is cut.
std::vector<std::string> wrap_words(const std::string& text, int width);

}  // namespace fragaria::app::tui
