#include "render/camera.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include "sim/input/input_error.h"

namespace fragaria::render {

Camera camera_preset(CameraPreset preset) {
  Camera camera;
  switch (preset) {
    case CameraPreset::Front:
      // From beyond the bed, looking back along -x over the ridge at the
      // hanging fruit and the robot facing the camera.
      camera.position = {1.9f, 0.1f, 1.0f};
      camera.target = {0.45f, 0.1f, 0.42f};
      camera.fov_y_deg = 44.0f;
      break;
    case CameraPreset::Side:
      // Across the rows from -y: robot on the left, the bed's end on the right.
      camera.position = {0.35f, -1.75f, 0.55f};
      camera.target = {0.4f, 0.1f, 0.33f};
      camera.fov_y_deg = 40.0f;
      break;
    case CameraPreset::Top:
      // Straight down, robot at the bottom of the image, +x pointing up.
      camera.position = {0.4f, 0.1f, 2.3f};
      camera.target = {0.4f, 0.1f, 0.2f};
      camera.up = {1.0f, 0.0f, 0.0f};
      camera.fov_y_deg = 40.0f;
      break;
    case CameraPreset::ThreeQuarter:
      camera.position = {-0.55f, -1.15f, 1.05f};
      camera.target = {0.5f, 0.1f, 0.3f};
      camera.fov_y_deg = 40.0f;
      break;
  }
  return camera;
}

CameraPreset parse_camera_preset(std::string_view name) {
  if (name == "front") return CameraPreset::Front;
  if (name == "side") return CameraPreset::Side;
  if (name == "top") return CameraPreset::Top;
  if (name == "three-quarter" || name == "three_quarter" || name == "threequarter")
    return CameraPreset::ThreeQuarter;
  throw InputError("camera preset '" + std::string(name) +
                              "': expected front, side, top or three-quarter");
}

std::string to_string(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::Front:
      return "front";
    case CameraPreset::Side:
      return "side";
    case CameraPreset::Top:
      return "top";
    case CameraPreset::ThreeQuarter:
      return "three-quarter";
  }
  return "?";
}

Eigen::Matrix4f view_matrix(const Camera& camera) {
  const Eigen::Vector3f forward = (camera.target - camera.position).normalized();
  Eigen::Vector3f right = forward.cross(camera.up);
  if (right.norm() < 1e-6f) right = forward.cross(Eigen::Vector3f::UnitY());  // up parallel to view
  right.normalize();
  const Eigen::Vector3f true_up = right.cross(forward);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = true_up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -right.dot(camera.position);
  view(1, 3) = -true_up.dot(camera.position);
  view(2, 3) = forward.dot(camera.position);
  return view;
}

Eigen::Matrix4f projection_matrix(const Camera& camera, float aspect) {
  const float f = 1.0f / std::tan(camera.fov_y_deg * std::numbers::pi_v<float> / 360.0f);
  const float n = camera.near_m, far = camera.far_m;
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();
  projection(0, 0) = f / aspect;
  projection(1, 1) = f;
  projection(2, 2) = (far + n) / (n - far);
  projection(2, 3) = 2.0f * far * n / (n - far);
  projection(3, 2) = -1.0f;
  return projection;
}

std::optional<Eigen::Vector2f> project_to_pixel(const Eigen::Matrix4f& view_projection,
                                                int width_px, int height_px,
                                                const Eigen::Vector3f& world_point) {
  const Eigen::Vector4f clip = view_projection * world_point.homogeneous();
  if (clip.w() <= 1e-9f) return std::nullopt;
  const float ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  return Eigen::Vector2f((ndc_x * 0.5f + 0.5f) * width_px, (0.5f - ndc_y * 0.5f) * height_px);
}

std::optional<Eigen::Vector2f> project_to_pixel(const Camera& camera, int width_px, int height_px,
                                                const Eigen::Vector3f& world_point) {
  const Eigen::Vector4f eye = view_matrix(camera) * world_point.homogeneous();
  if (-eye.z() < camera.near_m) return std::nullopt;
  const Eigen::Matrix4f view_projection =
      projection_matrix(camera, static_cast<float>(width_px) / height_px) * view_matrix(camera);
  return project_to_pixel(view_projection, width_px, height_px, world_point);
}

}  // namespace fragaria::render
