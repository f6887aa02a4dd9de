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
  std::vector<int> runs;               // how many runs had this epoch (no band under 2)
  std::vector<double> raw_mean;        // when smoothed: the unsmoothed mean, drawn faint
};

// Epoch by epoch over the runs that reached it: x is the mean x of those runs,
// mean and standard error of y. Runs may differ in length. Throws
// std::invalid_argument when a run's x and y differ in length or there are no runs.
CurveSeries mean_and_standard_error(std::string name,
                                    const std::vector<std::vector<double>>& x_per_run,
                                    const std::vector<std::vector<double>>& y_per_run);

// The legend's count of a group's seeds from each run's length in epochs: "3 seeds", or,
// when runs end early, how many remain after each end: "3 seeds, 2 after epoch 10, 1 after
// epoch 15" (where one remains there is no band). One run: "1 seed".
std::string seeds_text(const std::vector<std::size_t>& epochs_per_run);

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
  int width_px = 960;  // of one panel; the figure's legend and note take their share of it
  int height_px = 600;
  std::string title;
  std::string x_label = "environment steps";
  std::string y_label;
  std::string legend_title;      // a heading before the legend's entries, e.g. "K" (Figure 9)
  std::string note;              // at the bottom, e.g. what the bands are ('\n': lines)
  std::vector<CurveMark> marks;  // drawn in every panel
};

// Data -> pixel mapping of a plot's axes.
struct PlotFrame {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  int left_px = 0, top_px = 0, right_px = 1, bottom_px = 1;  // the axes' rectangle
  Eigen::Vector2d pixel(double x, double y) const;
};

// How series i is drawn, so that series stay apart for colour-blind readers and in
// greyscale: a colour (8, from Okabe and Ito's and Paul Tol's colour-blind-safe palettes,
// ordered so that the first six differ clearly also under simulated protanopia,
// deuteranopia and tritanopia), a dash pattern and a marker (6 of each, in turn).
enum class CurveMarker { kCircle, kSquare, kTriangle, kDiamond, kTriangleDown, kCross };
struct SeriesStyle {
  Rgb colour{};
  std::vector<int> dash_px;  // lengths along the line, drawn and left out in turn; empty: solid
  CurveMarker marker = CurveMarker::kCircle;
};
SeriesStyle series_style(std::size_t index);
Rgb series_colour(std::size_t index);  // series_style(index).colour

// One panel of a figure: its own title ("(a) picking success rate"), y label and series.
struct CurvePanel {
  std::string title;
  std::string y_label;
  std::vector<CurveSeries> series;
};

// The layout of a curve figure, in figure pixels.
struct PixelBox {
  int x = 0, y = 0, width = 0, height = 0;
  bool overlaps(const PixelBox& other) const;  // they share a pixel
  bool inside(int image_width_px, int image_height_px) const;
};

// Lines of text at one scale filling `box`, each centred in it (or starting at its left);
// a vertical block reads from bottom to top and `box` is its extent as drawn.
struct TextBox {
  std::vector<std::string> lines;
  double scale = 0.5;
  int thickness = 1;
  bool vertical = false;
  bool centred = true;
  PixelBox box;
};

struct CurvePanelLayout {
  PlotFrame frame;  // the axes and their data ranges
  TextBox title, x_label, y_label;
  std::vector<double> x_ticks, y_ticks;
  double x_step = 1, y_step = 1;
  std::vector<TextBox> x_tick_labels, y_tick_labels;
  std::vector<TextBox> mark_labels;  // one per options.marks, in the strip above the axes
};

struct LegendEntryLayout {
  PixelBox swatch;  // a stretch of the series' line, dashed as it, with its marker
  TextBox name;
};

struct CurveFigureLayout {
  int width_px = 0, height_px = 0;
  TextBox title;  // over the panels; no lines when there is none
  std::vector<CurvePanelLayout> panels;
  PixelBox legend;  // the one legend of all panels, under them, its entries in a grid
  TextBox legend_title;
  std::vector<LegendEntryLayout> legend_entries;  // one per series
  TextBox note;  // at the bottom: under the legend, or beside it on its left
};

// Where plot_curve_panels puts everything, without drawing: panels side by side, each
// options.width_px x options.height_px, under options.title when it is set; under the
// panels one legend for all of them, its entries in as many columns as fit, and the note
// under it (or beside it, the legend then on the right, when that takes less height).
// Panels share their series by index: the legend names series i as the panels do (names
// that differ are joined with " / "). Text is wrapped, shrunk or at last shortened to fit,
// never dropped; data stay inside the axes and no text overlaps another or the axes.
// Throws std::invalid_argument for no panel, a panel without points, a mark of no series,
// or a size too small to draw legibly (axes under 160 x 120 px, a legend entry wider than
// the figure), naming the size of least area, at least as large as asked, that holds it.
CurveFigureLayout lay_out_curve_figure(const std::vector<CurvePanel>& panels,
                                       const CurveFigureOptions& options);

// Panels side by side as laid out by lay_out_curve_figure: grid, ticks, labels, per series
// a standard-error band (where two or more runs remain) under its mean line, dashed and
// marked as series_style says, the faint unsmoothed mean when smoothed, the marks, one
// legend and the note. `layout` receives the layout drawn.
Image plot_curve_panels(const std::vector<CurvePanel>& panels, const CurveFigureOptions& options,
                        CurveFigureLayout* layout = nullptr);

// One panel with options.title as its title and options.y_label, drawn as plot_curve_panels;
// `frame` receives its axes.
Image plot_curves(const std::vector<CurveSeries>& series, const CurveFigureOptions& options = {},
                  PlotFrame* frame = nullptr);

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
