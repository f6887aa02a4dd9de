// Damped least-squares inverse kinematics on a RobotModel, one step at a time:
// dq = J^T (J J^T + lambda^2 I)^-1 e for a point fixed in one link (position error)
// and, optionally, that link's orientation (rotation-vector error, weighted). Used by
// the grasp's reach-in (PickingEnv) and by the scripted policy. No allocation per
// call after construction.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "sim/robot_model.h"

namespace fragaria::sim {

class DlsIk {
 public:
  // moving_dofs: the configuration entries IK may change (e.g. the 7 arm joints).
  DlsIk(const RobotModel& model, std::vector<int> moving_dofs);

  // link_poses: every link's pose in one frame (e.g. the world); the targets are in the
  // same frame. target_orientation may be null (position only). Writes one change per
  // moving dof into dq_moving. Returns the position error's norm before the step.
  double step(const std::vector<Eigen::Isometry3d>& link_poses, int link,
              const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& target_position,
              const Eigen::Matrix3d* target_orientation, double orientation_weight,
              double damping, std::span<double> dq_moving);

  const std::vector<int>& moving_dofs() const { return moving_; }

 private:
  const RobotModel& model_;
  std::vector<int> moving_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> full_jacobian_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  Eigen::VectorXd dq_;
};

// Rotation vector (axis * angle) of R_target * R_now^T: the world-frame rotation that
// takes `now` to `target`.
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& now, const Eigen::Matrix3d& target);

}  // namespace fragaria::sim
