// Text charts for the TUI. Epoch charts (the dashboard's success rate and reward) draw
// into a Canvas: a y scale with units on the left, one bar per epoch (Unicode eighth
// blocks, or '#' in ASCII; the x axis runs over the protocol's epochs, so an epoch spans
// several columns when there is room and epochs share a column when there is not), an x axis with
// epoch numbers under it and a mark where a live change applied, and optionally an exponential
// moving average (as TensorBoard smooths its scalars) over the raw bars drawn faint. The line plot
// of the Dynamic L2 schedule returns lines of exactly `width` glyphs (UTF-8); utf8_length counts
// them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "app/tui/canvas.h"

namespace fragaria::app::tui {

// How axis labels read: plain numbers (1.5k, -40k) or fractions as percentages (0%..100%).
enum class AxisUnit { Plain, Percent };

struct ChartSeries {
  std::vector<double> values;      // one per finished epoch, the first epoch first
  std::vector<int> change_epochs;  // 0-based epochs in which a live change applied
  Color color = Color::Good;
  char32_t glyph = U'\u2022';  // its points when several series share a chart
  char ascii = '*';            // the same without Unicode
  int fork_epoch = -1;         // 0-based epoch at which the run was forked (-1: none)
};

struct EpochChart {
  std::vector<ChartSeries> series;  // one: bars; several (runs compared): points
  bool points = false;              // points even for one series
  int epochs_total = 0;             // the x axis runs to this epoch (at least the longest)
  double smoothing = 0.0;           // EMA weight in [0, 1); 0 shows the raw values only
  bool fixed_range = false;         // y from y_min to y_max, else a rounded range of the data
  double y_min = 0.0, y_max = 1.0;
  AxisUnit unit = AxisUnit::Plain;
  bool unicode = true;
};

// Draws `chart` into `area`: the scale takes the left columns, the axis and the epoch
// numbers the bottom two rows (one when the area is three rows or fewer). A single series
// is drawn as bars, every epoch with a value at least an eighth of a cell high, so the
// lowest one is never an empty column; its average, when smoothed, as dots over them.
// Several series are drawn as points in their glyphs and colours, with their change marks
// on the axis in their colours.
void draw_epoch_chart(Canvas& canvas, const Rect& area, const EpochChart& chart);

// TensorBoard's smoothing: an exponential moving average with weight `weight`, debiased
// (divided by 1 - weight^n) so the first points are not pulled towards zero. Non-finite
// values pass through and do not enter the average.
std::vector<double> ema_smooth(const std::vector<double>& values, double weight);

// A rounded axis: ticks at multiples of a 1, 2, 2.5 or 5 times 10^k step, at most
// `max_ticks` of them; `lo` and `hi` widened to multiples of the step unless `fixed`.
struct AxisTicks {
  double lo = 0, hi = 1, step = 1;
  std::vector<double> ticks;
};
AxisTicks nice_axis(double lo, double hi, int max_ticks, bool fixed);
// One tick's label, with as many decimals as `step` needs: "-40k", "2.5k", "0.02", "25%".
std::string axis_label(double value, double step, AxisUnit unit);

// The plot columns [first, last) of epoch `index` (0-based) on an axis of `epochs_total`
// epochs over `width` columns: the axis is cut evenly, so an epoch spans one or more
// columns, or shares one with its neighbours (whose values the column averages).
struct ColumnSpan {
  int first = 0, last = 0;
};
ColumnSpan epoch_columns(int index, int epochs_total, int width);
// The 0-based epochs labelled on the x axis: the first always, then every multiple of the
// smallest 1, 2, 5 x 10^k step that leaves two blanks between labels.
std::vector<int> epoch_ticks(int epochs_total, int width);

struct ChartOptions {
  int width = 40;  // glyph columns
  int height = 6;  // rows
  bool unicode = true;
};

// lambda(t) over t in [0, total_steps], `height` rows, with the current step as a column
// of '│' (or '|'). Used for the DL2 schedule preview in the parameter panel.
std::vector<std::string> schedule_plot(double lambda0, double horizon_steps, double total_steps,
                                       double current_step, const ChartOptions& options);

// Glyphs in a UTF-8 string (continuation bytes not counted).
int utf8_length(const std::string& text);

}  // namespace fragaria::app::tui

namespace fragaria::app::tui {

// One events.jsonl line (a flat JSON object) as the event log shows it:
// `{"step":4000,"type":"param","key":"reward.delta1","value":80,"previous":100}` becomes
// "step 4000  param  reward.delta1 = 80 (was 100)"; other types list their fields as
// key=value. A line that is not such an object is returned as it is.
std::string format_event(const std::string& json_line);
// The fields of such a line in order (string values unquoted); empty if it is not one.
std::vector<std::pair<std::string, std::string>> event_fields(const std::string& json_line);

// Breaks text into lines of at most `width` characters at spaces (the spacing between the
// words of a line kept as written); a word longer than a line is cut.
std::vector<std::string> wrap_words(const std::string& text, int width);

}  // namespace fragaria::app::tui
