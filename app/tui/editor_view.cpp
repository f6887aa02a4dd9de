// The scene editor: the top and side views on the left; on the right the items (or the
// randomisation ranges), the selected item and the problem list, which scrolls (J/K).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/tui/charts.h"
#include "app/tui/views.h"

namespace fragaria::app::tui {
namespace {

Style ink_style(Ink ink) {
  switch (ink) {
    case Ink::Ridge:
      return {Color::Ridge, 0};
    case Ink::Reach:
      return {Color::Reach, attr::kDim};
    case Ink::Base:
      return kBoldStyle;
    case Ink::Ripe:
      return {Color::Ripe, attr::kBold};
    case Ink::Unripe:
      return {Color::Unripe, 0};
    case Ink::Leaf:
      return {Color::Leaf, 0};
    case Ink::Selected:
      return {Color::Default, attr::kReverse | attr::kBold};
    case Ink::Problem:
      return {Color::Problem, attr::kBold | attr::kUnderline};
    case Ink::None:
      return kNormal;
  }
  return kNormal;
}

void draw_grid(Canvas& cv, const CellGrid& g, int row, int col) {
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      cv.put(row + r, col + c, static_cast<unsigned char>(g.glyph(c, r)), ink_style(g.ink(c, r)));
    }
  }
}

}  // namespace

void draw_editor(Canvas& cv, const Rect& body, const SceneEditor& e) {
  const int side_w = std::clamp(body.width / 4, 34, 60);  // items, selected, problems
  const int views_w = body.width - side_w - 1;
  const int top = body.row, bottom = body.bottom();
  const int view_h = (body.height - 2) / 2;
  cv.title_rule(top, body.col, views_w,
                "Top view (up: +x, left: +y)  " +
                    std::filesystem::path(e.file).filename().string() +
                    (e.dirty ? " [modified]" : ""));
  draw_grid(cv, top_view(e, views_w, view_h), top + 1, body.col);
  cv.title_rule(top + 1 + view_h, body.col, views_w, "Side view (right: +x, up: +z)");
  draw_grid(cv, side_view(e, views_w, body.height - 2 - view_h), top + 2 + view_h, body.col);

  const int c = body.col + views_w + 1;
  const int n = item_count(e);
  // The side column: the list (items or ranges), 3 rows for the selection, and the rest
  // (at least 7 rows) for the problems.
  const int list_need = 1 + (e.ranges_mode ? range_count() + 2 : std::max(1, n));
  const int list_rows = std::clamp(list_need, 2, std::max(2, body.height - 3 - 7));
  int row = top;
  if (e.ranges_mode) {
    cv.title_rule(row++, c, side_w, "Randomisation (Esc back)");
    for (int i = 0; i <= range_count() && row < top + list_rows; ++i) {
      const bool focused = i == e.range_focused;
      std::string value = i == range_count() ? (e.spec.randomisation.redraw_layout_y ? "yes" : "no")
                                             : range_value(e.spec.randomisation, i);
      if (focused && e.range_editing) value = e.range_text + "_";
      char buf[96];
      std::snprintf(buf, sizeof buf, "%-20s %s",
                    i == range_count() ? "redraw layout y" : range_label(i).c_str(), value.c_str());
      cv.text(row++, c, buf, side_w, focused ? kReverseStyle : kNormal);
    }
    if (!e.range_error.empty() && row < top + list_rows)
      cv.text(row++, c, e.range_error, side_w, {Color::Error, 0});
  } else {
    cv.title_rule(row++, c, side_w,
                  std::string("Items ([ ] select, ") + (e.fine ? "fine" : "coarse") + ")");
    const int rows = list_rows - 1;
    const int first = std::clamp(e.selected - rows / 2, 0, std::max(0, n - rows));
    for (int i = first; i < n && i < first + rows; ++i) {
      const bool bad = !item_problems(e, i).empty();
      const std::string label =
          (bad ? "! " : "  ") + item_key(e, i) + " " +
          (item_is_fruit(e, i) ? (e.spec.fruits[i].ripe ? "ripe" : "unripe") : "leaf");
      cv.text(row++, c, label, side_w,
              i == e.selected ? kReverseStyle
              : bad           ? Style{Color::Problem, attr::kBold}
                              : kNormal);
    }
  }
  row = top + list_rows;
  cv.title_rule(row++, c, side_w, "Selected");
  const auto summary = wrap_words(item_summary(e, e.selected), side_w);
  for (std::size_t i = 0; i < summary.size() && i < 2; ++i) cv.text(row + i, c, summary[i], side_w);
  row += 2;

  // The selected item's problems, or all of them when it has none; J/K scroll.
  auto list = e.selected >= 0 ? item_problems(e, e.selected) : std::vector<sim::SceneProblem>{};
  const bool own = !list.empty();
  if (!own) list = e.problems;
  // Every problem's first line starts with "- "; continuation lines are indented.
  std::vector<std::string> lines;
  for (const auto& p : list) {
    const auto wrapped = wrap_words(p.key_path + ": " + p.message, side_w - 2);
    for (std::size_t i = 0; i < wrapped.size(); ++i)
      lines.push_back((i == 0 ? "- " : "  ") + wrapped[i]);
  }
  const int rows = bottom - row - 1;
  const int total = static_cast<int>(lines.size());
  const int scroll = std::clamp(e.problem_scroll, 0, std::max(0, total - rows));
  std::string title = "Problems (" + std::to_string(e.problems.size());
  if (own && static_cast<int>(list.size()) < static_cast<int>(e.problems.size()))
    title += ", " + std::to_string(list.size()) + " of the selected";
  title += ")";
  if (total > rows)
    title += " " + std::to_string(scroll + 1) + "-" +
             std::to_string(std::min(total, scroll + rows)) + "/" + std::to_string(total) + " J/K";
  cv.title_rule(row++, c, side_w, title);
  if (e.problems.empty()) {
    cv.text(row, c, "none", side_w, {Color::Good, 0});
    return;
  }
  for (int i = scroll; i < total && row < bottom; ++i)
    cv.text(row++, c, lines[i], side_w, {Color::Problem, 0});
}

}  // namespace fragaria::app::tui
