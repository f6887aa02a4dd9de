// Cameras for frames of the picking scene: a pinhole given by position,
// target, up and vertical field of view, the four presets of the paper's
// Figure 1a-d, and the projection of world points to pixels so that tests
// (and overlays) know where a point lands in an image.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>

namespace fragaria::render {

struct Camera {
  Eigen::Vector3f position{-0.6f, -1.2f, 1.0f};  // m, world frame
  Eigen::Vector3f target{0.5f, 0.1f, 0.3f};      // m, the point at the image centre
  Eigen::Vector3f up{0.0f, 0.0f, 1.0f};          // world direction shown upwards
  float fov_y_deg = 45.0f;                       // vertical field of view
  float near_m = 0.02f;
  float far_m = 30.0f;
};

// The views of the bed (x = 0.6..0.8, y = -0.3..0.5, z = 0.2..0.35) with the
// robot base at (0, 0, 0.2): from beyond the bed facing the robot (front), across the rows
// from -y (side), from above (top), and an oblique view (three-quarter).
enum class CameraPreset { Front, Side, Top, ThreeQuarter };

Camera camera_preset(CameraPreset preset);
// "front", "side", "top", "three-quarter" (also "three_quarter", "threequarter");
// throws std::invalid_argument naming the value and the accepted names.
CameraPreset parse_camera_preset(std::string_view name);
std::string to_string(CameraPreset preset);

// Right-handed view matrix (camera looks down its -z) and OpenGL perspective
// projection (depth -1..1) for width/height `aspect`.
Eigen::Matrix4f view_matrix(const Camera& camera);
Eigen::Matrix4f projection_matrix(const Camera& camera, float aspect);

// Where a world point lands in a width x height image: pixel coordinates with
// (0, 0) the top-left corner of the top-left pixel (its centre is (0.5, 0.5)).
// Empty when the point is behind the camera (or nearer than near_m).
std::optional<Eigen::Vector2f> project_to_pixel(const Camera& camera, int width_px, int height_px,
                                                const Eigen::Vector3f& world_point);

// The same for any combined view-projection matrix (used by the figures).
std::optional<Eigen::Vector2f> project_to_pixel(const Eigen::Matrix4f& view_projection,
                                                int width_px, int height_px,
                                                const Eigen::Vector3f& world_point);

}  // namespace fragaria::render
