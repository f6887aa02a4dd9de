// The dashboard: metrics, the success-rate and reward charts, the last episode's reward
// terms, the learner, recent episodes and the event log, placed by dashboard_layout.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/tui/charts.h"
#include "app/tui/views.h"

namespace fragaria::app::tui {
namespace {

std::string fmt(const char* format, double v) {
  return format_number(format, v);
}

// The first of `titles` that fits in `width` (the last one, cut, if none does), with the
// panel's zoom key in front.
std::string pick_title(Panel panel, const std::vector<std::string>& titles, int width) {
  const std::string key = std::string("[") + panel_key(panel) + "] ";
  for (const auto& t : titles) {
    if (static_cast<int>(key.size() + t.size()) + 4 <= width) return key + t;
  }
  return key + titles.back();
}

void draw_chart_panel(Canvas& cv, const Rect& r, Panel panel, const TuiModel& model,
                      const ViewFacts& facts) {
  if (r.height < 2) return;
  const auto& snap = *facts.snap;
  const bool success = panel == Panel::Success;
  EpochChart chart;
  chart.series.push_back(epoch_series(snap, success ? EpochMetric::SuccessRate : EpochMetric::Reward));
  const auto& values = chart.series.front().values;
  chart.epochs_total =
      std::max(static_cast<int>(snap.progress.epochs), static_cast<int>(values.size()));
  chart.smoothing = model.smoothing;
  chart.unicode = facts.unicode;
  if (success) {
    chart.fixed_range = true;
    chart.y_min = 0.0;
    chart.y_max = 1.0;
    chart.unit = AxisUnit::Percent;
  }
  std::string last;
  if (!values.empty()) {
    last = success ? fmt("%.0f%%", 100.0 * values.back()) : fmt("%.0f", values.back());
  }
  const std::string ema = model.smoothing > 0 ? "  EMA " + fmt("%.2g", model.smoothing) : "";
  std::string extra;
  if (!last.empty()) extra += "  last " + last;
  extra += ema;
  if (!snap.change_steps.empty())
    extra += facts.unicode ? "  \u25b2 live change" : "  ^ live change";
  const std::string full = success ? "Success rate PS (% of the epoch's episodes)"
                                   : "Reward per epoch (sum of step rewards)";
  const std::string brief = success ? "Success rate PS (%)" : "Reward per epoch";
  const std::vector<std::string> titles = {full + extra, brief + extra, brief + ema, brief};
  cv.title_rule(r.row, r.col, r.width, pick_title(panel, titles, r.width));
  draw_epoch_chart(cv, {r.row + 1, r.col, r.height - 1, r.width - 1}, chart);
}

void draw_metrics(Canvas& cv, const Rect& r, const rl::TrainerSnapshot& snap) {
  const auto& cur = snap.current;
  const bool any = !snap.epochs.empty();
  const std::string last_reward = any ? fmt("%.1f", snap.epochs.back().reward) : "-";
  const std::string last_success = any ? fmt("%.3f", snap.epochs.back().success_rate) : "-";
  cv.title_rule(
      r.row, r.col, r.width,
      pick_title(Panel::Metrics, {"Metrics (this epoch | last finished)", "Metrics (now | last)"},
                 r.width));
  const int w = r.width - 2;
  int row = r.row + 1;
  if (row < r.bottom())
    cv.text(row++, r.col + 1, "AR reward  " + fmt("%.1f", cur.reward) + " | " + last_reward, w);
  if (row < r.bottom())
    cv.text(row++, r.col + 1, "PS success " + fmt("%.3f", cur.success_rate) + " | " + last_success,
            w);
  if (row < r.bottom())
    cv.text(row++, r.col + 1,
            "AE " + fmt("%.4f", cur.angle_error) + " rad  FS " + std::to_string(cur.first_success) +
                "  TO " + std::to_string(cur.timeout) + "  col " + std::to_string(cur.collision),
            w);
}

// "name value" (built by appending: GCC 12 warns falsely on "literal" + temporary here).
std::string item(const char* name, const std::string& value) {
  std::string s = name;
  s += ' ';
  s += value;
  return s;
}

// Items ("picks 2/4", "alpha 0.83") joined two spaces apart into lines of `width`.
std::vector<std::string> pack(const std::vector<std::string>& items, int width) {
  std::vector<std::string> lines;
  for (const auto& item : items) {
    if (item.empty()) continue;
    if (!lines.empty() && static_cast<int>(lines.back().size() + 2 + item.size()) <= width) {
      lines.back() += "  " + item;
    } else {
      lines.push_back(item);
    }
  }
  return lines;
}

// Lines under the title of `r`, as many as fit.
void draw_lines(Canvas& cv, const Rect& r, const std::vector<std::string>& lines, Style style) {
  for (int i = 0; i < static_cast<int>(lines.size()) && r.row + 1 + i < r.bottom(); ++i)
    cv.text(r.row + 1 + i, r.col + 1, lines[i], r.width - 2, style);
}

void draw_episode(Canvas& cv, const Rect& r, const rl::TrainerSnapshot& snap) {
  cv.title_rule(
      r.row, r.col, r.width,
      pick_title(Panel::Episode, {"Last episode: reward terms", "Last episode"}, r.width));
  const int w = r.width - 2;
  if (snap.recent_episodes.empty()) {
    draw_lines(cv, r, {"no episode has ended yet"}, kDimStyle);
    return;
  }
  const auto& e = snap.recent_episodes.back();
  auto lines =
      pack({std::string("#") + std::to_string(e.episode), std::to_string(e.steps) + " steps",
            item("return", fmt("%.1f", e.episode_return)),
            item("picks", std::to_string(e.picks) + "/" + std::to_string(e.targets)),
            e.success ? "success" : "", e.truncated ? "truncated" : ""},
           w);
  if (!snap.episode_terms) {
    lines.push_back("(no episode_terms.csv)");
  } else {
    for (auto& l : pack({item("r_dis", fmt("%.1f", e.r_dis)), item("r_tru", fmt("%.1f", e.r_tru)),
                         item("r_col", fmt("%.1f", e.r_col)), item("r_suc", fmt("%.1f", e.r_suc))},
                        w))
      lines.push_back(std::move(l));
  }
  draw_lines(cv, r, lines, kNormal);
}

void draw_learner(Canvas& cv, const Rect& r, const rl::TrainerSnapshot& snap, bool controllable) {
  if (!controllable) {
    // A watched run: its learner.csv's newest row (the means of that epoch's updates).
    cv.title_rule(r.row, r.col, r.width,
                  pick_title(Panel::Learner, {"Learner (learner.csv, last epoch)", "Learner"},
                             r.width));
    if (snap.learner.empty()) {
      draw_lines(cv, r, {"no learner.csv rows yet"}, kDimStyle);
      return;
    }
    const rl::LearnerRow& l = snap.learner.back();
    draw_lines(cv, r,
               pack({item("critic loss", fmt("%.4g", l.critic_loss)),
                     item("actor loss", fmt("%.4g", l.actor_loss)),
                     item("updates", std::to_string(l.updates)), item("alpha", fmt("%.4g", l.alpha)),
                     item("lambda", fmt("%.3g", l.lambda)), item("DL2 term", fmt("%.3g", l.dl2_term)),
                     item("entropy", fmt("%.4g", l.entropy)),
                     item("epoch", std::to_string(snap.learner.size()))},
                    r.width - 2),
               kNormal);
    return;
  }
  cv.title_rule(r.row, r.col, r.width, pick_title(Panel::Learner, {"Learner"}, r.width));
  draw_lines(
      cv, r,
      pack({item("critic loss", fmt("%.4g", snap.critic_loss)),
            item("actor loss", fmt("%.4g", snap.actor_loss)),
            item("updates", std::to_string(snap.updates)), item("alpha", fmt("%.4g", snap.alpha)),
            item("lambda", fmt("%.3g", snap.lambda)), item("DL2 term", fmt("%.3g", snap.dl2_term))},
           r.width - 2),
      kNormal);
}

void draw_episodes(Canvas& cv, const Rect& r, const rl::TrainerSnapshot& snap) {
  cv.title_rule(r.row, r.col, r.width, pick_title(Panel::Episodes, {"Recent episodes"}, r.width));
  if (r.height < 2) return;
  const int w = r.width - 2;
  cv.text(r.row + 1, r.col + 1, "   #  steps   return picks ok", w, kDimStyle);
  const int rows = r.height - 2;
  const int n = static_cast<int>(snap.recent_episodes.size());
  int row = r.row + 2;
  for (int i = std::max(0, n - rows); i < n; ++i) {
    const auto& e = snap.recent_episodes[i];
    char buf[96];
    std::snprintf(buf, sizeof buf, "%4lld %6d %8.1f %2d/%-2d %s", static_cast<long long>(e.episode),
                  e.steps, e.episode_return, e.picks, e.targets, e.success ? "yes" : "");
    cv.text(row++, r.col + 1, buf, w, e.success ? Style{Color::Good, 0} : kNormal);
  }
}

void draw_events(Canvas& cv, const Rect& r, const TuiModel& model,
                 const std::vector<LogLine>& lines) {
  const int total = static_cast<int>(lines.size());
  const int rows = r.height - 1;
  const int scroll = std::clamp(model.event_scroll, 0, std::max(0, total - rows));
  std::string title = "Events";
  if (scroll > 0) title += " (" + std::to_string(scroll) + " lines back; Home: newest)";
  cv.title_rule(r.row, r.col, r.width,
                pick_title(Panel::Events, {title + "  up/down scroll", title}, r.width));
  if (rows <= 0) return;
  if (lines.empty()) {
    cv.text(r.row + 1, r.col + 1, "no events yet", r.width - 2, kDimStyle);
    return;
  }
  const int end = total - scroll;
  int row = r.row + 1;
  for (int i = std::max(0, end - rows); i < end; ++i) {
    cv.text(row++, r.col + 1, lines[i].text, r.width - 2,
            lines[i].error ? Style{Color::Error, attr::kBold} : kNormal);
  }
}

}  // namespace

ChartSeries epoch_series(const rl::TrainerSnapshot& snap, EpochMetric metric) {
  ChartSeries s;
  for (const auto& e : snap.epochs)
    s.values.push_back(metric == EpochMetric::SuccessRate ? e.success_rate : e.reward);
  const std::int64_t per_epoch =
      snap.progress.epochs > 0 ? std::max<std::int64_t>(1, snap.progress.total_steps / snap.progress.epochs)
                               : 1;
  // A change at step t applies within epoch t / steps_per_epoch (0-based).
  for (auto step : snap.change_steps) s.change_epochs.push_back(static_cast<int>(step / per_epoch));
  return s;
}

std::vector<LogLine> event_log_lines(const rl::TrainerSnapshot& snap, int width) {
  std::vector<LogLine> out;
  width = std::max(8, width);
  for (const auto& line : snap.recent_events) {
    const bool error = line.find("\"error\"") != std::string::npos;
    const auto wrapped = wrap_words(format_event(line), width);
    for (std::size_t i = 0; i < wrapped.size(); ++i) {
      if (i == 0) {
        out.push_back({wrapped[0], error});
      } else {
        // Continuation lines are indented, so wrapped again at the narrower width.
        for (const auto& part : wrap_words(wrapped[i], width - 2))
          out.push_back({"  " + part, error});
      }
    }
  }
  return out;
}

void draw_dashboard(Canvas& cv, const Rect& body, const TuiModel& model, const ViewFacts& facts) {
  if (!facts.snap) {
    cv.text(body.row + 1, 2,
            facts.training_available
                ? "No training run. Press n to start one, e for the scene editor."
                : "This build of fragaria has no trainer yet; the scene editor (Tab or e) works.",
            body.width - 4);
    return;
  }
  const auto& snap = *facts.snap;
  // The event log's width is known only from the layout, which needs its line count: the
  // right column's width does not depend on it, so measure with a first layout.
  const DashboardLayout probe = dashboard_layout(body, 0, 0, model.zoomed);
  const Rect events_probe = model.zoomed ? body : probe[Panel::Events];
  const auto log = event_log_lines(snap, events_probe.width - 2);
  const int episodes = static_cast<int>(snap.recent_episodes.size());
  const DashboardLayout layout =
      dashboard_layout(body, static_cast<int>(log.size()), episodes, model.zoomed);
  for (int i = 0; i < kPanelCount; ++i) {
    const Panel panel = static_cast<Panel>(i);
    const Rect& r = layout[panel];
    if (r.empty()) continue;
    switch (panel) {
      case Panel::Metrics:
        draw_metrics(cv, r, snap);
        break;
      case Panel::Success:
      case Panel::Reward:
        draw_chart_panel(cv, r, panel, model, facts);
        break;
      case Panel::Episode:
        draw_episode(cv, r, snap);
        break;
      case Panel::Learner:
        draw_learner(cv, r, snap, facts.controllable);
        break;
      case Panel::Episodes:
        draw_episodes(cv, r, snap);
        break;
      case Panel::Events:
        draw_events(cv, r, model, log);
        break;
    }
  }
}

}  // namespace fragaria::app::tui
