#include "app/tui/canvas.h"

#include <algorithm>

namespace fragaria::app::tui {

std::u32string decode_utf8(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int extra = c < 0x80           ? 0
                      : (c >> 5) == 0x6  ? 1
                      : (c >> 4) == 0xE  ? 2
                      : (c >> 3) == 0x1E ? 3
                                         : -1;
    if (extra < 0 || i + extra >= s.size()) {  // not a lead byte, or cut off
      out += U'\uFFFD';
      ++i;
      continue;
    }
    char32_t g = extra == 0 ? c : c & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) {
        ok = false;
        break;
      }
      g = (g << 6) | (b & 0x3F);
    }
    if (!ok) {
      out += U'\uFFFD';
      ++i;
      continue;
    }
    out += g;
    i += extra + 1;
  }
  return out;
}

void append_utf8(std::string& out, char32_t g) {
  if (g < 0x80) {
    out += static_cast<char>(g);
  } else if (g < 0x800) {
    out += static_cast<char>(0xC0 | (g >> 6));
    out += static_cast<char>(0x80 | (g & 0x3F));
  } else if (g < 0x10000) {
    out += static_cast<char>(0xE0 | (g >> 12));
    out += static_cast<char>(0x80 | ((g >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (g & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (g >> 18));
    out += static_cast<char>(0x80 | ((g >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((g >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (g & 0x3F));
  }
}

Canvas::Canvas(int width, int height)
    : width_(std::max(0, width)),
      height_(std::max(0, height)),
      cells_(static_cast<std::size_t>(width_) * height_) {}

void Canvas::put(int row, int col, char32_t glyph, Style style) {
  if (row < 0 || row >= height_ || col < 0 || col >= width_) return;
  cells_[row * width_ + col] = {glyph, style};
}

int Canvas::text(int row, int col, std::string_view utf8, int max_glyphs, Style style) {
  if (row < 0 || row >= height_ || max_glyphs <= 0) return 0;
  int drawn = 0;
  for (char32_t g : decode_utf8(utf8)) {
    if (drawn >= max_glyphs || col + drawn >= width_) break;
    put(row, col + drawn, g, style);
    ++drawn;
  }
  return drawn;
}

void Canvas::fill(const Rect& r, Style style) {
  for (int row = r.row; row < r.bottom(); ++row) {
    for (int col = r.col; col < r.right(); ++col) put(row, col, U' ', style);
  }
}

void Canvas::hline(int row, int col, int width, Style style) {
  for (int i = 0; i < width; ++i) put(row, col + i, kHLine, style);
}

void Canvas::title_rule(int row, int col, int width, std::string_view title) {
  if (width <= 2) return;
  hline(row, col, width);
  std::string padded = " ";
  padded += title;
  padded += ' ';
  text(row, col + 1, padded, width - 2, kBoldStyle);
}

void Canvas::frame(const Rect& r, std::string_view title) {
  if (r.width < 2 || r.height < 2) return;
  fill(r);
  hline(r.row, r.col, r.width, kBoldStyle);
  hline(r.bottom() - 1, r.col, r.width, kBoldStyle);
  for (int row = r.row; row < r.bottom(); ++row) {
    put(row, r.col, kVLine, kBoldStyle);
    put(row, r.right() - 1, kVLine, kBoldStyle);
  }
  put(r.row, r.col, kTopLeft, kBoldStyle);
  put(r.row, r.right() - 1, kTopRight, kBoldStyle);
  put(r.bottom() - 1, r.col, kBottomLeft, kBoldStyle);
  put(r.bottom() - 1, r.right() - 1, kBottomRight, kBoldStyle);
  if (!title.empty()) {
    std::string padded = " ";
    padded += title;
    padded += ' ';
    text(r.row, r.col + 2, padded, r.width - 4, kBoldStyle);
  }
}

void Canvas::blit(const Canvas& from, int row, int col) {
  for (int r = 0; r < from.height(); ++r) {
    for (int c = 0; c < from.width(); ++c) {
      const ScreenCell& cell = from.at(r, c);
      put(row + r, col + c, cell.glyph, cell.style);
    }
  }
}

std::string Canvas::row_text(int row) const {
  std::string out;
  if (row < 0 || row >= height_) return out;
  for (int c = 0; c < width_; ++c) append_utf8(out, at(row, c).glyph);
  return out;
}

std::string Canvas::to_string() const {
  std::string out;
  for (int r = 0; r < height_; ++r) {
    out += row_text(r);
    out += '\n';
  }
  return out;
}

}  // namespace fragaria::app::tui
