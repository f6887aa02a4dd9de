#include "app/tui/layout.h"

#include <algorithm>

namespace fragaria::app::tui {

const char* panel_name(Panel panel) {
  switch (panel) {
    case Panel::Metrics:
      return "Metrics";
    case Panel::Success:
      return "Success rate";
    case Panel::Reward:
      return "Reward";
    case Panel::Episode:
      return "Last episode";
    case Panel::Learner:
      return "Learner";
    case Panel::Episodes:
      return "Recent episodes";
    case Panel::Events:
      return "Events";
  }
  return "";
}

DashboardLayout dashboard_layout(const Rect& body, int event_lines, int episode_lines,
                                 std::optional<Panel> zoomed) {
  DashboardLayout layout;
  auto set = [&](Panel p, Rect r) { layout.panels[static_cast<int>(p)] = r; };
  if (zoomed) {
    set(*zoomed, body);
    return layout;
  }
  const int right_w = std::clamp(body.width * 2 / 5, 38, 96);
  const int left_w = body.width - right_w - 1;
  const int right_c = body.col + left_w + 1;

  set(Panel::Metrics, {body.row, body.col, kMetricsRows, left_w});
  const int chart_rows = body.height - kMetricsRows;
  set(Panel::Success, {body.row + kMetricsRows, body.col, chart_rows / 2, left_w});
  set(Panel::Reward,
      {body.row + kMetricsRows + chart_rows / 2, body.col, chart_rows - chart_rows / 2, left_w});

  int row = body.row;
  set(Panel::Episode, {row, right_c, episode_panel_rows(right_w), right_w});
  row += episode_panel_rows(right_w);
  set(Panel::Learner, {row, right_c, learner_panel_rows(right_w), right_w});
  row += learner_panel_rows(right_w);
  const int rest = body.bottom() - row;
  const int episodes_need = 2 + std::max(1, episode_lines);  // title, column names, rows
  const int events_need = 1 + std::max(1, event_lines);      // title, lines
  int events = 0;
  if (event_lines == 0) {
    events = std::min(2, rest / 2);  // the title and "no events yet"
  } else if (episodes_need + events_need <= rest) {
    events = rest - episodes_need;  // the log scrolls back into the spare rows
  } else {
    events = std::min(events_need, std::max(rest / 2, rest - episodes_need));
  }
  set(Panel::Episodes, {row, right_c, rest - events, right_w});
  set(Panel::Events, {row + rest - events, right_c, events, right_w});
  return layout;
}

Rect dialog_rect(const Rect& screen, int content_width, int content_height) {
  const int width = std::min(content_width + 4, screen.width - 2);
  const int height = std::min(content_height + 2, screen.height - 2);
  return {screen.row + (screen.height - height) / 2, screen.col + (screen.width - width) / 2,
          height, width};
}

}  // namespace fragaria::app::tui
