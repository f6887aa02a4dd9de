// Figure 8: contacts of the gripper with fruit, by target / non-target and
// angle error below / at or above the threshold.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "render/figures.h"
#include "sim/input/input_error.h"

namespace fragaria::render {
namespace {

int text_width(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline).width;
}

void centred(cv::Mat& image, const std::string& text, cv::Point centre, double scale, int thickness,
             cv::Scalar colour) {
  cv::putText(image, text, cv::Point(centre.x - text_width(text, scale, thickness) / 2, centre.y),
              cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

std::string format_threshold(double threshold_rad) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", threshold_rad);
  return buffer;
}

}  // namespace

long long ConfusionCounts::total() const {
  return cells[0][0] + cells[0][1] + cells[1][0] + cells[1][1];
}

double ConfusionCounts::percent(int row, int column) const {
  const long long all = total();
  return all == 0 ? 0.0
                  : 100.0 * static_cast<double>(cells[row][column]) / static_cast<double>(all);
}

ConfusionCounts count_confusion(const std::vector<bool>& is_target,
                                const std::vector<double>& angle_error_rad, double threshold_rad) {
  if (is_target.size() != angle_error_rad.size())
    throw InputError("confusion matrix: " + std::to_string(is_target.size()) +
                                " target flags but " + std::to_string(angle_error_rad.size()) +
                                " angle errors");
  ConfusionCounts counts;
  for (std::size_t i = 0; i < is_target.size(); ++i)
    ++counts.cells[is_target[i] ? 0 : 1][angle_error_rad[i] < threshold_rad ? 0 : 1];
  return counts;
}

Rgb confusion_shade(double share) {
  share = std::clamp(share, 0.0, 1.0);
  // White through a clear blue to a dark blue (like the paper's matrices);
  // the square root spreads the small shares that most cells have.
  const Rgb stops[] = {{247, 251, 255}, {107, 174, 214}, {8, 48, 107}};
  const double t = std::sqrt(share) * 2.0;
  const int segment = t >= 1.0 ? 1 : 0;
  const double f = t - segment;
  Rgb c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(
        std::lround(stops[segment][k] + f * (stops[segment + 1][k] - stops[segment][k])));
  return c;
}

Image plot_confusion(const ConfusionCounts& counts, const ConfusionFigureOptions& options,
                     ConfusionLayout* layout) {
  if (options.width_px < 360 || options.height_px < 300)
    throw InputError("confusion matrix: size " + std::to_string(options.width_px) + "x" +
                                std::to_string(options.height_px) + ": expected at least 360x300");
  cv::Mat image(options.height_px, options.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar text(30, 30, 30);
  const int title_h = options.title.empty() ? 20 : 56;
  const int left = 170, right = 24, top = title_h + 40, bottom = 56;
  const int cell_w = (options.width_px - left - right) / 2,
            cell_h = (options.height_px - top - bottom) / 2;
  const std::string threshold = format_threshold(options.threshold_rad);
  const std::string column_names[] = {"error < " + threshold + " rad",
                                      "error >= " + threshold + " rad"};
  const std::string row_names[2][2] = {{"target", "fruit"}, {"non-target", "fruit"}};
  ConfusionLayout cells;
  for (int row = 0; row < 2; ++row)
    for (int column = 0; column < 2; ++column) {
      const cv::Rect rect(left + column * cell_w, top + row * cell_h, cell_w, cell_h);
      cells.cell_rect[row][column] = {rect.x, rect.y, rect.width, rect.height};
      const double share = counts.percent(row, column) / 100.0;
      const Rgb shade = confusion_shade(share);
      cv::rectangle(image, rect, cv::Scalar(shade[0], shade[1], shade[2]), cv::FILLED);
      cv::rectangle(image, rect, cv::Scalar(120, 120, 120), 1);
      const cv::Scalar ink = share > 0.2 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
      const cv::Point centre(rect.x + rect.width / 2, rect.y + rect.height / 2);
      centred(image, std::to_string(counts.cells[row][column]), centre + cv::Point(0, -6), 0.9, 2,
              ink);
      char percent[32];
      std::snprintf(percent, sizeof percent, "%.2f%%", counts.percent(row, column));
      centred(image, percent, centre + cv::Point(0, 28), 0.7, 1, ink);
    }
  for (int column = 0; column < 2; ++column)
    centred(image, column_names[column], cv::Point(left + column * cell_w + cell_w / 2, top - 14),
            0.6, 1, text);
  for (int row = 0; row < 2; ++row) {
    const int y = top + row * cell_h + cell_h / 2;
    centred(image, row_names[row][0], cv::Point(left / 2 + 4, y - 4), 0.6, 1, text);
    centred(image, row_names[row][1], cv::Point(left / 2 + 4, y + 20), 0.6, 1, text);
  }
  char total[64];
  std::snprintf(total, sizeof total, "%lld contacts", counts.total());
  centred(image, total, cv::Point(left + cell_w, options.height_px - 20), 0.55, 1, text);
  if (!options.title.empty())
    centred(image, options.title, cv::Point(options.width_px / 2, 34), 0.75, 2,
            cv::Scalar(0, 0, 0));
  if (layout) *layout = cells;
  Image out(image.cols, image.rows);
  for (int y = 0; y < image.rows; ++y)
    std::copy_n(image.ptr<std::uint8_t>(y), image.cols * 3,
                out.rgb.begin() + static_cast<std::ptrdiff_t>(y) * image.cols * 3);
  return out;
}

}  // namespace fragaria::render
