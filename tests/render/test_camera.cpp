// Camera matrices and world-to-pixel projection, against hand-computed pixels.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fragaria::render {
namespace {

// Camera at the origin looking along +x, up +z, 90 degree vertical field of
// view, square 100 x 100 image: tan(45) = 1, so a point at depth 1 and height
// h lands at ndc y = h; the camera's right is -y.
Camera axis_camera() {
  Camera camera;
  camera.position = {0, 0, 0};
  camera.target = {1, 0, 0};
  camera.up = {0, 0, 1};
  camera.fov_y_deg = 90.0f;
  return camera;
}

TEST(CameraTest, TargetLandsAtTheImageCentre) {
  const auto p = project_to_pixel(axis_camera(), 100, 100, {1, 0, 0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 50.0f, 1e-4f);
  EXPECT_NEAR(p->y(), 50.0f, 1e-4f);
}

TEST(CameraTest, HandComputedPixels) {
  const Camera camera = axis_camera();
  // Half-way up at depth 1: ndc y = 0.5 -> 25 px from the top.
  auto p = project_to_pixel(camera, 100, 100, {1, 0, 0.5f});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 50.0f, 1e-4f);
  EXPECT_NEAR(p->y(), 25.0f, 1e-4f);
  // -y is the camera's right: (2, -1, 0) has ndc x = 1/2 -> 75 px.
  p = project_to_pixel(camera, 100, 100, {2, -1, 0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 75.0f, 1e-4f);
  // A 200 x 100 image keeps the vertical field of view: x scales by the aspect.
  p = project_to_pixel(camera, 200, 100, {1, -1, 0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 150.0f, 1e-3f);  // ndc x = 1 / 2
}

TEST(CameraTest, PointsBehindTheCameraDoNotProject) {
  EXPECT_FALSE(project_to_pixel(axis_camera(), 100, 100, {-1, 0, 0}));
}

TEST(CameraTest, ViewMatrixMapsTheCameraToTheOrigin) {
  Camera camera;
  camera.position = {0.3f, -1.2f, 0.8f};
  camera.target = {0.6f, 0.1f, 0.3f};
  const Eigen::Matrix4f view = view_matrix(camera);
  EXPECT_NEAR((view * camera.position.homogeneous()).head<3>().norm(), 0.0f, 1e-5f);
  // The target is straight ahead (-z) at its distance.
  const Eigen::Vector4f t = view * camera.target.homogeneous();
  EXPECT_NEAR(t.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(t.y(), 0.0f, 1e-5f);
  EXPECT_NEAR(-t.z(), (camera.target - camera.position).norm(), 1e-5f);
}

TEST(CameraTest, PresetsLookAtTheBed) {
  // The bed is around x = 0.6..0.8, y = -0.3..0.5, z = 0.2..0.35: its corners
  // and the robot base must all be in frame for every preset.
  for (const auto preset :
       {CameraPreset::Front, CameraPreset::Side, CameraPreset::Top, CameraPreset::ThreeQuarter}) {
    const Camera camera = camera_preset(preset);
    for (const Eigen::Vector3f& point :
         {Eigen::Vector3f(0.6f, -0.3f, 0.2f), Eigen::Vector3f(0.8f, 0.5f, 0.35f),
          Eigen::Vector3f(0.6f, 0.5f, 0.35f), Eigen::Vector3f(0.8f, -0.3f, 0.2f),
          Eigen::Vector3f(0.0f, 0.0f, 0.2f)}) {
      const auto p = project_to_pixel(camera, 1280, 720, point);
      ASSERT_TRUE(p) << to_string(preset);
      EXPECT_GT(p->x(), 0.0f) << to_string(preset) << " " << point.transpose();
      EXPECT_LT(p->x(), 1280.0f) << to_string(preset) << " " << point.transpose();
      EXPECT_GT(p->y(), 0.0f) << to_string(preset) << " " << point.transpose();
      EXPECT_LT(p->y(), 720.0f) << to_string(preset) << " " << point.transpose();
    }
  }
}

TEST(CameraTest, TopPresetPutsTheRobotBelowTheBed) {
  const Camera camera = camera_preset(CameraPreset::Top);
  const auto robot = project_to_pixel(camera, 1280, 720, {0, 0, 0.2f});
  const auto bed = project_to_pixel(camera, 1280, 720, {0.7f, 0, 0.3f});
  EXPECT_GT(robot->y(), bed->y());
}

TEST(CameraTest, ParsesPresetNames) {
  EXPECT_EQ(parse_camera_preset("front"), CameraPreset::Front);
  EXPECT_EQ(parse_camera_preset("side"), CameraPreset::Side);
  EXPECT_EQ(parse_camera_preset("top"), CameraPreset::Top);
  EXPECT_EQ(parse_camera_preset("three-quarter"), CameraPreset::ThreeQuarter);
  EXPECT_EQ(parse_camera_preset(to_string(CameraPreset::ThreeQuarter)), CameraPreset::ThreeQuarter);
  try {
    parse_camera_preset("diagonal");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("diagonal"), std::string::npos);
  }
}

}  // namespace
}  // namespace fragaria::render
