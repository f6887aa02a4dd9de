// Where the dashboard's panels and the dialogs go on a screen of any size (80x24 and up):
// pure functions of the size and of how much the variable panels hold, so that every size
// is tested without a terminal.
//
// The dashboard has two columns. The left one (the wider from 100 columns on) holds the
// metrics and the two charts, which share all of its height: charts first. The right one
// holds the last episode, the learner, the recent episodes and the event log; the event log
// gets the rows the episodes do not need, so an empty log takes two rows and no more. One
// panel can take the whole body instead (zoom).
#pragma once

#include <array>
#include <optional>

#include "app/tui/canvas.h"

namespace fragaria::app::tui {

enum class Panel { Metrics, Success, Reward, Episode, Learner, Episodes, Events };
inline constexpr int kPanelCount = 7;

// "Success rate", ...: what the key help and the zoom status call a panel.
const char* panel_name(Panel panel);
// The key that zooms a panel: '1' for the first, up to '7'.
inline char panel_key(Panel panel) {
  return static_cast<char>('1' + static_cast<int>(panel));
}

struct DashboardLayout {
  std::array<Rect, kPanelCount> panels{};  // an empty rectangle: not shown
  const Rect& operator[](Panel p) const { return panels[static_cast<int>(p)]; }
};

// Rows the fixed panels take, their title rows included: the last episode and the learner
// take two more lines (one more) when their column is narrow and their figures wrap.
inline constexpr int kMetricsRows = 4;
inline int episode_panel_rows(int width) {
  return width >= 64 ? 3 : 5;
}
inline int learner_panel_rows(int width) {
  return width >= 54 ? 3 : 4;
}

// The panels in `body`. `event_lines`: lines the event log would show (0 when empty);
// `episode_lines`: recent episodes to list. With `zoomed`, that panel takes all of `body`.
DashboardLayout dashboard_layout(const Rect& body, int event_lines, int episode_lines,
                                 std::optional<Panel> zoomed);

// A dialog whose text needs `content_width` x `content_height` cells, centred on `screen`
// inside a frame (one cell of border and one of margin each side), never larger than the
// screen less one cell all round.
Rect dialog_rect(const Rect& screen, int content_width, int content_height);

}  // namespace fragaria::app::tui
