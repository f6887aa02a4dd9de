// The paper's figures from plain data (no files): Figure 7, the 3D scatter of
// final grasp points with their projections (drawn with OpenGL off-screen);
// Figures 6 and 9, learning curves with standard-error bands; Figure 8, the
// confusion matrix of picks. Text is drawn with OpenCV's Hershey fonts.
// Every figure function returns the image and can report where data land in
// it (pixels), so that tests check positions against the data.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/image.h"

namespace fragaria::render {

// ---- Figure 7: grasp-point scatter -------------------------------------------------------

struct GraspPoint {
  Eigen::Vector3d position_m;  // final end-effector position, world frame
  bool correct = false;        // grasp point correct (red) or not (black)
};

struct GraspPanel {
  std::string title;  // e.g. "(a) DDPG"
  std::vector<GraspPoint> points;
  std::optional<Eigen::AlignedBox3d> target_region;  // marked as a magenta wire box
};

struct GraspFigureOptions {
  int panel_width_px = 640;
  int panel_height_px = 600;
  int columns = 3;                            // panels per row (fewer when fewer panels)
  std::optional<Eigen::AlignedBox3d> bounds;  // axis ranges; default: all data, padded
  double azimuth_deg = -60.0;                 // view direction as matplotlib's 3D default
  double elevation_deg = 24.0;
  float point_size_px = 4.0f;
  float projection_point_size_px = 3.0f;
  int samples = 4;  // anti-aliasing
};

// Where panel i's 3D axes put a world point in the composed image.
struct GraspPanelView {
  Eigen::AlignedBox3d bounds;            // the axis ranges (m)
  Eigen::Matrix4f view_projection;       // of the normalised box [-0.5, 0.5]^3
  int origin_x_px = 0, origin_y_px = 0;  // top-left of the 3D viewport in the image
  int width_px = 0, height_px = 0;       // the 3D viewport
  // Which box side (per axis: 0 = min, 1 = max) holds the projection planes.
  std::array<int, 3> wall_side{};

  Eigen::Vector2d pixel(const Eigen::Vector3d& world_m) const;
  Eigen::Vector3d normalised(const Eigen::Vector3d& world_m) const;  // into [-0.5, 0.5]^3
};

// Panels laid out row by row. Red = correct, black = not; projections on the
// XY (orange), XZ (green) and YZ (blue) walls of the box; axes with ticks and
// labels in metres. Throws std::invalid_argument when there are no panels.
Image plot_grasp_scatter(const std::vector<GraspPanel>& panels,
                         const GraspFigureOptions& options = {},
                         std::vector<GraspPanelView>* views = nullptr);

// The colours of the figure (sRGB), for legends and tests.
inline constexpr Rgb kCorrectColour{220, 20, 20};
inline constexpr Rgb kIncorrectColour{0, 0, 0};
inline constexpr Rgb kProjectionXyColour{255, 140, 0};
inline constexpr Rgb kProjectionXzColour{30, 160, 60};
inline constexpr Rgb kProjectionYzColour{40, 90, 220};
inline constexpr Rgb kTargetRegionColour{200, 0, 200};

// ---- Figures 6 and 9: learning curves ----------------------------------------------------

struct CurveSeries {
  std::string name;
  std::vector<double> x;               // e.g. the epoch, or environment steps at its end
  std::vector<double> mean;            // mean over runs
  std::vector<double> standard_error;  // population sd (ddof 0) / sqrt(runs), as the paper's
                                       // tables; 0 for one run
  std::vector<int> runs;               // how many runs had this epoch
  std::vector<double> raw_mean;        // when smoothed: the unsmoothed mean, drawn faint
};

// Epoch by epoch over the runs that reached it: x is the mean x of those runs,
// mean and standard error of y. Runs may differ in length. Throws
// std::invalid_argument when a run's x and y differ in length or there are no runs.
CurveSeries mean_and_standard_error(std::string name,
                                    const std::vector<std::vector<double>>& x_per_run,
                                    const std::vector<std::vector<double>>& y_per_run);

// TensorBoard's scalar smoothing: an exponential moving average with weight `weight` in
// [0, 1) (0: none), debiased so that it starts at the first value rather than at 0:
// s_i = a_i / (1 - weight^(i+1)), a_i = weight * a_(i-1) + (1 - weight) * y_i, a_(-1) = 0.
// A constant series stays as it is; a non-finite value passes through without entering
// the average. Throws std::invalid_argument for a weight outside [0, 1).
std::vector<double> smooth_ema(const std::vector<double>& values, double weight);

// A marked moment on the x axis, e.g. a live change of a run: a dashed line in its
// series' colour from the axis up, its label in a strip above the plot.
struct CurveMark {
  double x = 0;
  std::size_t series = 0;  // whose colour
  std::string label;       // e.g. "reward.delta1 = 80"
};

struct CurveFigureOptions {
  int width_px = 960;  // of one panel
  int height_px = 600;
  std::string title;
  std::string x_label = "environment steps";
  std::string y_label;
  std::string legend_title;      // a heading over the legend's entries, e.g. "K" (Figure 9)
  std::string note;              // under the x axis, e.g. what the bands are ('\n': lines)
  std::vector<CurveMark> marks;  // drawn in every panel
};

// Data -> pixel mapping of a plot's axes.
struct PlotFrame {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  int left_px = 0, top_px = 0, right_px = 1, bottom_px = 1;  // the axes' rectangle
  Eigen::Vector2d pixel(double x, double y) const;
};

// The i-th colour of the series palette.
Rgb series_colour(std::size_t index);

// Mean lines over shaded standard-error bands, one colour per series, legend,
// labelled axes. Throws std::invalid_argument when there is no series or no point.
Image plot_curves(const std::vector<CurveSeries>& series, const CurveFigureOptions& options = {},
                  PlotFrame* frame = nullptr);

// One panel of a figure: its own title ("(a) picking success rate"), y label and series.
struct CurvePanel {
  std::string title;
  std::string y_label;
  std::vector<CurveSeries> series;
};

// Panels side by side, each options.width_px x options.height_px and drawn as plot_curves
// with the panel's title and y label (the paper's Figures 6 and 9: (a) success rate, (b)
// reward), under options.title when it is set. `frames` receives each panel's frame in
// figure pixels. Throws std::invalid_argument for no panel.
Image plot_curve_panels(const std::vector<CurvePanel>& panels, const CurveFigureOptions& options,
                        std::vector<PlotFrame>* frames = nullptr);

// ---- Figure 8: confusion matrix of picks --------------------------------------------------

struct ConfusionCounts {
  // [row][column]: row 0 target fruit, row 1 non-target fruit; column 0 angle
  // error below the threshold, column 1 at or above it.
  std::array<std::array<long long, 2>, 2> cells{};
  long long total() const;
  double percent(int row, int column) const;  // of the total; 0 when empty
};

// Counts contacts by (target?, angle error < threshold?). Throws
// std::invalid_argument when the vectors differ in length.
ConfusionCounts count_confusion(const std::vector<bool>& is_target,
                                const std::vector<double>& angle_error_rad,
                                double threshold_rad = 0.05);

struct ConfusionFigureOptions {
  int width_px = 760;
  int height_px = 620;
  std::string title;
  double threshold_rad = 0.05;
};

// Where cell (row, column) is drawn, for tests.
struct ConfusionLayout {
  std::array<std::array<std::array<int, 4>, 2>, 2> cell_rect{};  // x, y, width, height
};

// A 2 x 2 grid shaded by share, each cell with its count and percentage.
Image plot_confusion(const ConfusionCounts& counts, const ConfusionFigureOptions& options = {},
                     ConfusionLayout* layout = nullptr);

// Cell shade for a share 0..1 (white to dark blue), for tests and legends.
Rgb confusion_shade(double share);

}  // namespace fragaria::render
