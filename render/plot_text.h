// Text of the figures, in OpenCV's Hershey simplex font: its size in pixels, and a label
// fitted into a width, first wrapped at spaces, then shrunk, and only then shortened with
// "...", so that a label is never dropped or cut by the image's edge.
#pragma once

#include <string>
#include <vector>

namespace fragaria::render {

// Pixels of `text` at `scale` (1.0: the font's 22 px capitals) and stroke `thickness`.
int text_width_px(const std::string& text, double scale, int thickness = 1);
int text_ascent_px(double scale, int thickness = 1);   // baseline to the capitals' top
int text_descent_px(double scale, int thickness = 1);  // baseline to the descenders' bottom
// Baseline to baseline of lines at `scale`: ascent, descent and a gap.
int text_line_height_px(double scale, int thickness = 1);

// Lines of at most width_px at `scale`, broken at spaces and at each '\n'. A word wider
// than width_px is a line of its own, as it is (fit_text shortens it).
std::vector<std::string> wrap_text(const std::string& text, int width_px, double scale,
                                   int thickness = 1);

struct FittedText {
  std::vector<std::string> lines;
  double scale = 0.5;
  int thickness = 1;
  int width_px = 0;        // of the widest line
  int line_height_px = 0;  // baseline to baseline
  int ascent_px = 0, descent_px = 0;
  bool shortened = false;  // words were cut and "..." put in their place
  // From the first line's top to the last one's descenders.
  int height_px() const {
    return lines.empty()
               ? 0
               : line_height_px * static_cast<int>(lines.size() - 1) + ascent_px + descent_px;
  }
};

// `text` in at most max_lines lines no wider than width_px, at the largest scale from
// `scale` down to min_scale (steps of 0.05) where it fits. Two lines break before a
// parenthesis when both halves fit ("picking success rate" / "(successful / ended
// episodes)"), else where the longer line is shortest; more lines keep the words before a
// parenthesis on the first line, at a smaller scale if need be, and break between them only
// when no scale lets them stay together. What does not fit at min_scale is
// shortened: the last line ends in "...". An empty text gives no lines.
FittedText fit_text(const std::string& text, int width_px, double scale, double min_scale,
                    int max_lines, int thickness = 1);

}  // namespace fragaria::render
