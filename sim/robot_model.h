// RobotModel: a robot description (URDF) as plain values, and pure forward
// kinematics on it. The URDF is read with urdfdom; revolute, continuous, prismatic
// and fixed joints and box / cylinder / sphere / capsule / mesh collision geometry
// are supported (capsules are written pybullet-style, <capsule radius length>, the
// length between the two cap centres along the shape's z). The World builds its
// Bullet multibody from this; the scripted policy and the tests use its kinematics.
// Lengths in metres, angles in radians, masses in kilograms.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <string>
#include <vector>

namespace fragaria::sim {

enum class JointType { Revolute, Prismatic, Fixed };

enum class ShapeType { Box, Cylinder, Sphere, Capsule, Mesh };

// One collision element of a link, placed in the link frame.
struct CollisionShape {
  ShapeType type = ShapeType::Box;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // shape frame in the link frame
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();      // Box: full extents
  double radius_m = 0.0;                                     // Cylinder, Sphere, Capsule
  double length_m = 0.0;  // Cylinder: full length; Capsule: between the cap centres (along z)
  std::string mesh_path;  // Mesh: resolved against the URDF's folder
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

struct RobotLink {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();        // centre of mass in the link frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero(); // about the COM, link-frame axes
  std::vector<CollisionShape> collisions;
  int parent_joint = -1;  // index into RobotModel::joints; -1 for the root
};

struct RobotJoint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame at q = 0, in parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, in the child frame
  double lower = 0.0, upper = 0.0;  // position limits (rad or m); continuous: +-inf
  double velocity_limit = 0.0;      // rad/s or m/s (0: none given)
  double effort_limit = 0.0;        // N m or N (0: none given)
  double damping = 0.0, friction = 0.0;
  int dof_index = -1;  // index into the configuration vector q; -1 for fixed joints
};

// Links in topological order (links[0] is the root, every parent before its children);
// joints[j] leads to links[j + 1]. The configuration vector q has one entry per
// non-fixed joint, in joint order.
struct RobotModel {
  std::string name;
  std::string source_path;
  std::vector<RobotLink> links;
  std::vector<RobotJoint> joints;
  std::vector<int> dof_joints;  // joint index of each configuration entry

  int dof_count() const { return static_cast<int>(dof_joints.size()); }
  // -1 when there is no such link / joint.
  int link_index(const std::string& link_name) const;
  int joint_index(const std::string& joint_name) const;
  // Like link_index but throws std::invalid_argument naming the file when missing.
  int require_link(const std::string& link_name) const;
};

// Reads a URDF file. Throws std::invalid_argument (derived) naming the file and the
// element on malformed XML, unsupported joint types, non-positive sizes or missing
// meshes; std::runtime_error if the file cannot be read.
RobotModel load_urdf(const std::string& path);
// The same from text; source_name is used in messages and to resolve mesh paths.
RobotModel parse_urdf(const std::string& xml, const std::string& source_name);

// Pose of every link in the robot's base frame (links[0] = identity) for configuration
// q (dof_count() entries).
std::vector<Eigen::Isometry3d> forward_kinematics(const RobotModel& model,
                                                  std::span<const double> q);
// The same into a caller's buffer (resized once; no allocation after that).
void forward_kinematics(const RobotModel& model, std::span<const double> q,
                        std::vector<Eigen::Isometry3d>& link_poses);

// Geometric Jacobian (6 x dof_count: rows linear velocity, then angular velocity, base
// frame) of the point `point_in_link` fixed in link `link`, from link poses computed by
// forward_kinematics for the same q. Joints that do not move the link give zero columns.
Eigen::Matrix<double, 6, Eigen::Dynamic> point_jacobian(
    const RobotModel& model, const std::vector<Eigen::Isometry3d>& link_poses, int link,
    const Eigen::Vector3d& point_in_link);

}  // namespace fragaria::sim
