// A screen as plain data: a grid of cells, each one glyph (a Unicode code point) with a
// style. The TUI's views draw into a Canvas; the ncurses front end copies it to the
// terminal (app/tui/screen.cpp), and tests read it back as text, so what is drawn at any
// terminal size is checked without a terminal.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::app::tui {

// The palette: the front end maps each colour to a terminal colour pair.
enum class Color : std::uint8_t {
  Default,
  Ripe,
  Unripe,
  Leaf,
  Ridge,
  Reach,
  Problem,
  Error,
  Good,
  Accent,
};

namespace attr {
inline constexpr std::uint8_t kBold = 1;
inline constexpr std::uint8_t kDim = 2;
inline constexpr std::uint8_t kReverse = 4;
inline constexpr std::uint8_t kUnderline = 8;
}  // namespace attr

struct Style {
  Color color = Color::Default;
  std::uint8_t attrs = 0;
  friend bool operator==(const Style&, const Style&) = default;
};
inline constexpr Style kNormal{};
inline constexpr Style kBoldStyle{Color::Default, attr::kBold};
inline constexpr Style kDimStyle{Color::Default, attr::kDim};
inline constexpr Style kReverseStyle{Color::Default, attr::kReverse};

// A rectangle of cells: top-left (row, col), `height` rows of `width` columns.
struct Rect {
  int row = 0, col = 0, height = 0, width = 0;
  int bottom() const { return row + height; }  // one past the last row
  int right() const { return col + width; }    // one past the last column
  bool empty() const { return height <= 0 || width <= 0; }
  bool contains(const Rect& r) const {
    return r.row >= row && r.col >= col && r.bottom() <= bottom() && r.right() <= right();
  }
  bool overlaps(const Rect& r) const {
    return !empty() && !r.empty() && r.row < bottom() && row < r.bottom() && r.col < right() &&
           col < r.right();
  }
  friend bool operator==(const Rect&, const Rect&) = default;
};

struct ScreenCell {
  char32_t glyph = U' ';
  Style style;
};

// Box-drawing glyphs the front end draws with the terminal's line characters.
inline constexpr char32_t kHLine = U'\u2500', kVLine = U'\u2502', kTopLeft = U'\u250c',
                          kTopRight = U'\u2510', kBottomLeft = U'\u2514', kBottomRight = U'\u2518',
                          kTeeLeft = U'\u2524', kTeeUp = U'\u2534';

class Canvas {
 public:
  Canvas(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  Rect bounds() const { return {0, 0, height_, width_}; }

  const ScreenCell& at(int row, int col) const { return cells_[row * width_ + col]; }
  void put(int row, int col, char32_t glyph, Style style = {});

  // UTF-8 text from (row, col): at most `max_glyphs` glyphs, clipped to the canvas. Returns
  // the number of glyphs drawn.
  int text(int row, int col, std::string_view utf8, int max_glyphs, Style style = {});
  // Every cell of `r` blank (a space) with `style`.
  void fill(const Rect& r, Style style = {});
  // A horizontal line of `width` cells.
  void hline(int row, int col, int width, Style style = {});
  // A panel title: a line across `width` cells with " title " on it ("─ title ───").
  void title_rule(int row, int col, int width, std::string_view title);
  // A box around `r` (corners, edges), its inside blanked, `title` in the top edge.
  void frame(const Rect& r, std::string_view title);
  // Copies `from` to (row, col), clipped.
  void blit(const Canvas& from, int row, int col);

  // A row as UTF-8 text (trailing blanks kept), and the whole canvas one row per line.
  std::string row_text(int row) const;
  std::string to_string() const;

 private:
  int width_, height_;
  std::vector<ScreenCell> cells_;
};

// Glyphs of a UTF-8 string (ill-formed bytes become U+FFFD) and back.
std::u32string decode_utf8(std::string_view utf8);
void append_utf8(std::string& out, char32_t glyph);

}  // namespace fragaria::app::tui
