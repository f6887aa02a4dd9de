// The runs tab: every run the TUI holds in a list (htop's columns: what, how far, how
// well, what state), and their success rates and rewards overlaid on two charts.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/tui/views.h"

namespace fragaria::app::tui {

ChartSeries run_style(int index) {
  static const Color colors[] = {Color::Good,  Color::Accent, Color::Ripe,
                                 Color::Reach, Color::Unripe, Color::Problem};
  static const char32_t glyphs[] = {U'\u2022', U'+', U'x', U'o', U'#', U'@'};
  static const char ascii[] = {'*', '+', 'x', 'o', '#', '@'};
  ChartSeries s;
  s.color = colors[index % 6];
  s.glyph = glyphs[index % 6];
  s.ascii = ascii[index % 6];
  return s;
}

void draw_runs(Canvas& cv, const Rect& body, const TuiModel& model, const ViewFacts& facts) {
  const int n = static_cast<int>(facts.runs.size());
  // The list: a title, the column names, a row per run (at most a third of the body).
  const int list_rows = std::clamp(2 + n, 3, std::max(3, body.height / 3));
  cv.title_rule(body.row, body.col, body.width,
                "Runs (up/down choose, Enter show on the dashboard, x stop; n starts one)");
  const int w = body.width - 2;
  // The run's name takes what the other columns leave (they take 66 with the state).
  const int name_w = std::clamp(w - 66, 10, 40);
  char header[200];
  std::snprintf(header, sizeof header, "  %-2s %-*s %-8s %8s %7s %5s %8s  %s", "#", name_w, "run",
                "algo", "step", "epoch", "PS", "AR", "state");
  cv.text(body.row + 1, body.col + 1, header, w, kDimStyle);
  if (n == 0) {
    cv.text(body.row + 2, body.col + 1, "no run yet: n starts one", w, kDimStyle);
    return;
  }
  const int rows = list_rows - 2;
  const int choice = std::clamp(model.run_choice, 0, n - 1);
  const int first = std::clamp(choice - rows / 2, 0, std::max(0, n - rows));
  for (int i = first; i < n && i < first + rows; ++i) {
    const auto& run = facts.runs[i];
    const auto& s = *run.snap;
    std::string name = std::filesystem::path(s.run_dir).filename().string();
    if (static_cast<int>(name.size()) > name_w) name = name.substr(0, name_w - 1) + "~";
    const std::string epoch =
        std::to_string(s.progress.epoch) + "/" + std::to_string(s.progress.epochs);
    const bool any = !s.epochs.empty();
    const std::string ps = any ? format_number("%.2f", s.epochs.back().success_rate) : "-";
    const std::string ar = any ? format_number("%.0f", s.epochs.back().reward) : "-";
    std::string state = run.controllable ? run_state_name(s.state) : "watching";
    if (run.current) state += ", shown";
    if (!run.fork_parent.empty())
      state += ", fork of " + run.fork_parent + " at " + std::to_string(run.fork_step);
    char line[240];
    std::snprintf(line, sizeof line, "%s %-2d %-*s %-8s %8lld %7s %5s %8s  %s",
                  i == choice ? ">" : " ", i + 1, name_w, name.c_str(), s.algo.c_str(),
                  static_cast<long long>(s.progress.step), epoch.c_str(), ps.c_str(), ar.c_str(),
                  state.c_str());
    const ChartSeries look = run_style(i);
    const int row = body.row + 2 + (i - first);
    cv.text(row, body.col + 1, line, w, i == choice ? kReverseStyle : kNormal);
    // The run's glyph in its colour, as the charts draw it.
    cv.put(row, body.col + 1, facts.unicode ? look.glyph : static_cast<char32_t>(look.ascii),
           {look.color, attr::kBold});
  }

  // The two metrics of every run over the same epochs.
  const int chart_top = body.row + list_rows;
  const int chart_rows = body.bottom() - chart_top;
  int total = 0;
  for (const auto& run : facts.runs)
    total = std::max({total, static_cast<int>(run.snap->progress.epochs),
                      static_cast<int>(run.snap->epochs.size())});
  for (int k = 0; k < 2; ++k) {
    const bool success = k == 0;
    const int top = chart_top + (success ? 0 : chart_rows / 2);
    const int height = success ? chart_rows / 2 : chart_rows - chart_rows / 2;
    if (height < 2) continue;
    EpochChart chart;
    for (int i = 0; i < n; ++i) {
      ChartSeries s = run_style(i);
      const ChartSeries data = epoch_series(
          *facts.runs[i].snap, success ? EpochMetric::SuccessRate : EpochMetric::Reward);
      s.values = data.values;
      s.change_epochs = data.change_epochs;
      // A fork's start has its own mark (its changes apply there too).
      const auto& snap = *facts.runs[i].snap;
      if (facts.runs[i].fork_step >= 0 && snap.progress.epochs > 0) {
        const std::int64_t per_epoch =
            std::max<std::int64_t>(1, snap.progress.total_steps / snap.progress.epochs);
        s.fork_epoch = static_cast<int>(facts.runs[i].fork_step / per_epoch);
      }
      chart.series.push_back(std::move(s));
    }
    chart.points = true;  // one run too, as the list's glyph shows it
    chart.epochs_total = total;
    chart.smoothing = model.smoothing;
    chart.unicode = facts.unicode;
    if (success) {
      chart.fixed_range = true;
      chart.unit = AxisUnit::Percent;
    }
    std::string title =
        success ? "Success rate PS (%) of every run" : "Reward per epoch of every run";
    if (model.smoothing > 0) title += "  EMA " + format_number("%.2g", model.smoothing);
    const std::string legend = facts.unicode
                                   ? "  \u25b2 live change, \u25c6 fork, in the run's colour"
                                   : "  ^ live change, F fork, in the run's colour";
    if (utf8_length(title + legend) + 4 <= body.width) title += legend;
    cv.title_rule(top, body.col, body.width, title);
    draw_epoch_chart(cv, {top + 1, body.col, height - 1, body.width - 1}, chart);
  }
}

}  // namespace fragaria::app::tui
