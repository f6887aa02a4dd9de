#include "render/plot_text.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace fragaria::render {
namespace {

cv::Size text_size(const std::string& text, double scale, int thickness, int* baseline) {
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, baseline);
}

std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> words;
  std::size_t at = 0;
  while (at < line.size()) {
    const std::size_t start = line.find_first_not_of(' ', at);
    if (start == std::string::npos) break;
    const std::size_t end = std::min(line.find(' ', start), line.size());
    words.push_back(line.substr(start, end - start));
    at = end;
  }
  return words;
}

std::string joined(const std::vector<std::string>& words, std::size_t from, std::size_t to) {
  std::string line;
  for (std::size_t i = from; i < to; ++i) line += (i == from ? "" : " ") + words[i];
  return line;
}

int widest(const std::vector<std::string>& lines, double scale, int thickness) {
  int w = 0;
  for (const auto& line : lines) w = std::max(w, text_width_px(line, scale, thickness));
  return w;
}

// The lines of `text` at `scale` when they fit in width_px and max_lines, else nothing.
// With `strict`, three lines or more must keep the words before a parenthesis together.
std::optional<std::vector<std::string>> fitted_lines(const std::string& text, int width_px,
                                                     double scale, int max_lines, int thickness,
                                                     bool strict) {
  std::vector<std::string> lines = wrap_text(text, width_px, scale, thickness);
  if (static_cast<int>(lines.size()) > max_lines || widest(lines, scale, thickness) > width_px)
    return std::nullopt;
  if (text.find('\n') != std::string::npos) return lines;
  if (lines.size() > 2) {
    // Three lines or more: the words before a parenthesis on the first line if they fit,
    // the parenthesis wrapped under them.
    const std::size_t open = text.find(" (");
    if (open == std::string::npos) return lines;
    const std::string head = text.substr(0, open);
    std::vector<std::string> rest = wrap_text(text.substr(open + 1), width_px, scale, thickness);
    if (text_width_px(head, scale, thickness) > width_px ||
        static_cast<int>(rest.size()) + 1 > max_lines || widest(rest, scale, thickness) > width_px)
      return strict ? std::nullopt : std::optional(lines);
    rest.insert(rest.begin(), head);
    return rest;
  }
  if (lines.size() != 2) return lines;
  // Two lines: before a parenthesis if both halves fit, else as even as they go.
  const std::vector<std::string> words = words_of(text);
  int best = std::numeric_limits<int>::max();
  bool best_at_parenthesis = false;
  for (std::size_t cut = 1; cut < words.size(); ++cut) {
    const std::string first = joined(words, 0, cut), second = joined(words, cut, words.size());
    const int w =
        std::max(text_width_px(first, scale, thickness), text_width_px(second, scale, thickness));
    if (w > width_px) continue;
    const bool at_parenthesis = words[cut].front() == '(';
    if ((at_parenthesis && !best_at_parenthesis) ||
        (at_parenthesis == best_at_parenthesis && w < best)) {
      best = w;
      best_at_parenthesis = at_parenthesis;
      lines = {first, second};
    }
  }
  return lines;
}

// `line` cut at its end until it fits width_px with "..." after it.
std::string shortened(std::string line, int width_px, double scale, int thickness) {
  while (!line.empty() && text_width_px(line + "...", scale, thickness) > width_px) {
    line.pop_back();
    while (!line.empty() && line.back() == ' ') line.pop_back();
  }
  return line + "...";
}

}  // namespace

int text_width_px(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return text.empty() ? 0 : text_size(text, scale, thickness, &baseline).width;
}

int text_ascent_px(double scale, int thickness) {
  int baseline = 0;
  return text_size("Ag", scale, thickness, &baseline).height;
}

int text_descent_px(double scale, int thickness) {
  int baseline = 0;
  text_size("Ag", scale, thickness, &baseline);
  return baseline;
}

int text_line_height_px(double scale, int thickness) {
  return text_ascent_px(scale, thickness) + text_descent_px(scale, thickness) +
         std::max(3, static_cast<int>(std::lround(6.0 * scale)));
}

std::vector<std::string> wrap_text(const std::string& text, int width_px, double scale,
                                   int thickness) {
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at <= text.size() && !text.empty()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::vector<std::string> words = words_of(text.substr(at, end - at));
    std::string line;
    for (const auto& word : words) {
      const std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && text_width_px(longer, scale, thickness) > width_px) {
        lines.push_back(line);
        line = word;
      } else {
        line = longer;
      }
    }
    lines.push_back(line);
    at = end + 1;
  }
  return lines;
}

FittedText fit_text(const std::string& text, int width_px, double scale, double min_scale,
                    int max_lines, int thickness) {
  FittedText fitted;
  fitted.thickness = thickness;
  min_scale = std::min(min_scale, scale);
  const auto result = [&](std::vector<std::string> lines, double s) {
    fitted.lines = std::move(lines);
    fitted.scale = s;
    fitted.width_px = widest(fitted.lines, s, thickness);
    fitted.line_height_px = text_line_height_px(s, thickness);
    fitted.ascent_px = text_ascent_px(s, thickness);
    fitted.descent_px = text_descent_px(s, thickness);
    return fitted;
  };
  if (text.find_first_not_of(" \n") == std::string::npos) return result({}, scale);
  max_lines = std::max(max_lines, 1);
  // The largest scale where the words before a parenthesis stay together, else where it
  // fits at all.
  for (const bool strict : {true, false})
    for (int step = 0;; ++step) {
      const double s = std::max(scale - 0.05 * step, min_scale);
      if (auto lines = fitted_lines(text, width_px, s, max_lines, thickness, strict))
        return result(std::move(*lines), s);
      if (s <= min_scale) break;
    }
  // Shortened at the smallest scale: the lines that fit, the rest cut into the last one.
  std::vector<std::string> lines = wrap_text(text, width_px, min_scale, thickness);
  if (static_cast<int>(lines.size()) > max_lines) {
    std::string rest;
    for (std::size_t i = max_lines - 1; i < lines.size(); ++i)
      rest += (rest.empty() ? "" : " ") + lines[i];
    lines.resize(max_lines - 1);
    lines.push_back(shortened(rest, width_px, min_scale, thickness));
  }
  for (auto& line : lines)
    if (text_width_px(line, min_scale, thickness) > width_px)
      line = shortened(line, width_px, min_scale, thickness);
  fitted.shortened = true;
  return result(std::move(lines), min_scale);
}

}  // namespace fragaria::render
