// Figure 7: points drawn where the panel view says, in the right colours,
// with their projections on the walls; the requested size; the legend.
#include <gtest/gtest.h>

#include "render/figures.h"

namespace fragaria::render {
namespace {

bool near_colour(Rgb a, Rgb b, int tolerance) {
  return std::abs(a[0] - b[0]) <= tolerance && std::abs(a[1] - b[1]) <= tolerance &&
         std::abs(a[2] - b[2]) <= tolerance;
}

// Mean position of the pixels near `colour` within `radius` of `around`.
std::optional<Eigen::Vector2d> centroid(const Image& image, Rgb colour, Eigen::Vector2d around,
                                        int radius, int tolerance) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = std::max(0, int(around.y()) - radius);
       y < std::min(image.height, int(around.y()) + radius); ++y)
    for (int x = std::max(0, int(around.x()) - radius);
         x < std::min(image.width, int(around.x()) + radius); ++x)
      if (near_colour(image.at(x, y), colour, tolerance)) {
        sum += Eigen::Vector2d(x + 0.5, y + 0.5);
        ++n;
      }
  if (n == 0) return std::nullopt;
  return sum / n;
}

GraspFigureOptions small_options() {
  GraspFigureOptions options;
  options.panel_width_px = 400;
  options.panel_height_px = 380;
  options.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.4, -0.3, 0.1), Eigen::Vector3d(0.8, 0.5, 0.5));
  options.point_size_px = 8.0f;
  options.projection_point_size_px = 6.0f;
  return options;
}

TEST(FigureGraspTest, PointsLandWhereTheViewProjectsThem) {
  const Eigen::Vector3d good(0.6, 0.1, 0.3), bad(0.5, 0.35, 0.42);
  GraspPanel panel;
  panel.title = "test";
  panel.points = {{good, true}, {bad, false}};
  std::vector<GraspPanelView> views;
  const Image image = plot_grasp_scatter({panel}, small_options(), &views);
  ASSERT_EQ(views.size(), 1u);
  const GraspPanelView& view = views[0];

  const Eigen::Vector2d red_at = view.pixel(good);
  const auto red = centroid(image, kCorrectColour, red_at, 12, 40);
  ASSERT_TRUE(red) << "no red pixels near " << red_at.transpose();
  EXPECT_LT((*red - red_at).norm(), 1.5);
  const Eigen::Vector2d black_at = view.pixel(bad);
  const auto black = centroid(image, kIncorrectColour, black_at, 12, 40);
  ASSERT_TRUE(black);
  EXPECT_LT((*black - black_at).norm(), 1.5);

  // The XY projection of the good point lies on the floor (z at the bottom of the box).
  Eigen::Vector3d on_floor = good;
  on_floor.z() = view.bounds.min().z();
  const Eigen::Vector2d orange_at = view.pixel(on_floor);
  // Projections are half transparent over the light-grey floor pane.
  const auto orange = centroid(image, {250, 185, 110}, orange_at, 12, 45);
  ASSERT_TRUE(orange) << "no orange pixels near " << orange_at.transpose();
  EXPECT_LT((*orange - orange_at).norm(), 1.5);
  // And nothing red where there is no point.
  EXPECT_FALSE(
      centroid(image, kCorrectColour, view.pixel(Eigen::Vector3d(0.75, -0.25, 0.15)), 6, 40));
}

TEST(FigureGraspTest, ProjectionWallsFaceAwayFromTheViewer) {
  std::vector<GraspPanelView> views;
  GraspFigureOptions options = small_options();
  options.azimuth_deg = -60.0;  // camera on the +x, -y side
  plot_grasp_scatter({GraspPanel{}}, options, &views);
  EXPECT_EQ(views[0].wall_side[0], 0);  // YZ wall at x min
  EXPECT_EQ(views[0].wall_side[1], 1);  // XZ wall at y max
  EXPECT_EQ(views[0].wall_side[2], 0);  // floor at z min
}

TEST(FigureGraspTest, PanelsLayOutInRowsAndKeepTheirSize) {
  std::vector<GraspPanel> panels(5);
  const char* const titles[] = {"(a)", "(b)", "(c)", "(d)", "(e)"};
  for (std::size_t i = 0; i < panels.size(); ++i) panels[i].title = titles[i];
  GraspFigureOptions options = small_options();
  options.columns = 3;
  std::vector<GraspPanelView> views;
  const Image image = plot_grasp_scatter(panels, options, &views);
  EXPECT_EQ(image.width, 3 * 400);
  EXPECT_GT(image.height, 2 * 380);  // two rows plus the legend strip
  EXPECT_LT(image.height, 2 * 380 + 80);
  ASSERT_EQ(views.size(), 5u);
  EXPECT_EQ(views[4].origin_x_px, 400);
  EXPECT_GT(views[4].origin_y_px, 380);
}

TEST(FigureGraspTest, LegendShowsEveryColour) {
  const Image image = plot_grasp_scatter({GraspPanel{}}, small_options());
  // The legend strip is below the panel; every marker colour appears there.
  for (const Rgb colour : {kCorrectColour, kIncorrectColour, kProjectionXyColour,
                           kProjectionXzColour, kProjectionYzColour, kTargetRegionColour}) {
    int count = 0;
    for (int y = 380; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) count += near_colour(image.at(x, y), colour, 10);
    EXPECT_GT(count, 10) << int(colour[0]) << "," << int(colour[1]) << "," << int(colour[2]);
  }
}

TEST(FigureGraspTest, TargetRegionIsMarked) {
  GraspPanel panel;
  panel.target_region =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.55, -0.1, 0.25), Eigen::Vector3d(0.65, 0.3, 0.35));
  std::vector<GraspPanelView> views;
  const Image image = plot_grasp_scatter({panel}, small_options(), &views);
  // A corner of the box is drawn in the target colour.
  const auto corner =
      centroid(image, kTargetRegionColour, views[0].pixel(panel.target_region->max()), 4, 60);
  EXPECT_TRUE(corner);
}

TEST(FigureGraspTest, RejectsNoPanels) {
  EXPECT_THROW(plot_grasp_scatter({}), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::render
