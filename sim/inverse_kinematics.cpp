// Damped least-squares IK steps.
#include "sim/inverse_kinematics.h"

namespace fragaria::sim {

Eigen::Vector3d rotation_error(const Eigen::Matrix3d& now, const Eigen::Matrix3d& target) {
  const Eigen::AngleAxisd aa(target * now.transpose());
  return aa.axis() * aa.angle();
}

DlsIk::DlsIk(const RobotModel& model, std::vector<int> moving_dofs)
    : model_(model), moving_(std::move(moving_dofs)) {
  full_jacobian_.resize(6, model.dof_count());
  jacobian_.resize(6, static_cast<Eigen::Index>(moving_.size()));
  dq_.resize(static_cast<Eigen::Index>(moving_.size()));
}

double DlsIk::step(const std::vector<Eigen::Isometry3d>& link_poses, int link,
                   const Eigen::Vector3d& point_in_link, const Eigen::Vector3d& target_position,
                   const Eigen::Matrix3d* target_orientation, double orientation_weight,
                   double damping, std::span<double> dq_moving) {
  // Geometric Jacobian of the point, written in place (no temporaries).
  full_jacobian_.setZero();
  const Eigen::Vector3d point = link_poses[link] * point_in_link;
  for (int l = link; l > 0;) {
    const auto& joint = model_.joints[model_.links[l].parent_joint];
    if (joint.dof_index >= 0) {
      const Eigen::Isometry3d& child = link_poses[joint.child_link];
      const Eigen::Vector3d axis = child.linear() * joint.axis;
      if (joint.type == JointType::Revolute) {
        full_jacobian_.col(joint.dof_index).head<3>() = axis.cross(point - child.translation());
        full_jacobian_.col(joint.dof_index).tail<3>() = axis;
      } else {
        full_jacobian_.col(joint.dof_index).head<3>() = axis;
      }
    }
    l = joint.parent_link;
  }
  for (std::size_t i = 0; i < moving_.size(); ++i)
    jacobian_.col(static_cast<Eigen::Index>(i)) = full_jacobian_.col(moving_[i]);

  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = target_position - point;
  if (target_orientation) {
    error.tail<3>() = orientation_weight *
                      rotation_error(link_poses[link].linear(), *target_orientation);
    jacobian_.bottomRows<3>() *= orientation_weight;
  } else {
    error.tail<3>().setZero();
    jacobian_.bottomRows<3>().setZero();
  }
  Eigen::Matrix<double, 6, 6> jjt;
  // Coefficient-wise products: small, and no GEMM blocking buffers.
  jjt.noalias() = jacobian_.lazyProduct(jacobian_.transpose());
  jjt.diagonal().array() += damping * damping;
  const Eigen::Matrix<double, 6, 1> y = jjt.ldlt().solve(error);
  dq_.noalias() = jacobian_.transpose().lazyProduct(y);
  for (std::size_t i = 0; i < moving_.size() && i < dq_moving.size(); ++i)
    dq_moving[i] = dq_[static_cast<Eigen::Index>(i)];
  return error.head<3>().norm();
}

}  // namespace fragaria::sim
