// World: the changing state of one picking scene, built from a SceneSpec. It owns
// every Bullet object (a btMultiBodyDynamicsWorld with the arm as a fixed-base
// multibody, the floor, the ridge, the fruit with their stalks, the leaves), steps
// the physics, servoes the joints, and answers queries: joint angles, link poses,
// the end-effector, contacts classified by what the arm touched, and what the
// renderer draws. The spec is the model; the World is the data (cf. MuJoCo).
// Bullet stays inside world.cpp. World frame z up; metres, radians, seconds.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <vector>

#include "sim/contacts.h"
#include "sim/robot_model.h"
#include "sim/scene_spec.h"
#include "sim/visual.h"

namespace fragaria::sim {

// What one of the world's bodies is (VisualInstance::object_id indexes World::objects()).
struct WorldObject {
  enum class Kind { ArmLink, Fruit, Stalk, Leaf, Ridge, Floor, Box } kind = Kind::Floor;
  int index = -1;  // ArmLink: RobotModel link; Fruit/Stalk: SceneSpec::fruits; Leaf: leaves;
                   // Box: boxes
};

class World {
 public:
  // Builds the scene. `robot` may be given to share one parsed URDF between worlds;
  // otherwise spec.robot.urdf is loaded (relative to the scene file's folder). The arm
  // starts at spec.robot.home_joints with the fingers at home_finger_opening_m.
  // Throws std::invalid_argument on a bad robot or mesh file.
  explicit World(const SceneSpec& spec, std::shared_ptr<const RobotModel> robot = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const SceneSpec& spec() const;
  const RobotModel& robot() const;
  const std::shared_ptr<const RobotModel>& robot_ptr() const;

  // --- the arm -------------------------------------------------------------------
  // Arm joints: the model's configuration entries that are not fingers (7 for the Panda).
  int arm_joint_count() const;
  std::span<const double> arm_joint_positions() const;  // rad, after the last physics step
  std::span<const double> arm_lower_limits() const;
  std::span<const double> arm_upper_limits() const;
  // All configuration entries of the model (arm, then finger openings in model order).
  std::span<const double> configuration() const;
  // Servo targets for the arm (clipped to the limits); the per-joint servo drives each
  // joint towards its target at most at the joint's velocity limit, with at most its
  // torque limit.
  void set_arm_targets(std::span<const double> targets_rad);
  std::span<const double> arm_targets() const;
  // Drive each finger towards `opening_m` (0 closed, 0.04 open) at most at speed_mps
  // with at most force_n.
  void set_finger_command(double opening_m, double speed_mps, double force_n);
  double finger_opening_m() const;  // mean of the two fingers
  // Puts the arm at q (rad) and the fingers at the opening, at rest, targets there.
  void teleport_arm(std::span<const double> q_rad, double finger_opening_m);
  // Puts only the fingers at the opening, at once (the arm keeps its state).
  void teleport_fingers(double finger_opening_m);

  // --- physics -------------------------------------------------------------------
  // Runs `substeps` physics steps of spec.physics.timestep_s. The contacts of the arm
  // are collected over all of them (contacts() is cleared at the start of the call).
  void step(int substeps);
  const std::vector<Contact>& contacts() const;
  double time_s() const;

  // --- fruit and the target ------------------------------------------------------
  int fruit_count() const;
  bool fruit_present(int fruit) const;
  // Takes the fruit (and its stalk) out of the world: it was picked.
  void remove_fruit(int fruit);
  Eigen::Vector3d fruit_position(int fruit) const;  // centre of the fruit body now
  Eigen::Isometry3d fruit_pose(int fruit) const;    // the fruit body's frame now
  // The fruit's target point now (FruitSpec::target_offset_m in its frame).
  Eigen::Vector3d fruit_target_point(int fruit) const;
  // Which fruit the contacts call TargetFruit (-1: none; every ripe one is OtherRipeFruit).
  void set_target_fruit(int fruit);
  int target_fruit() const;

  // --- poses ---------------------------------------------------------------------
  Eigen::Isometry3d base_pose() const;
  Eigen::Isometry3d link_pose(int link) const;               // world frame, URDF link frame
  const std::vector<Eigen::Isometry3d>& link_poses() const;  // every link, world frame
  // The same link's pose as the physics engine has it (its collider), for checking that
  // the multibody and the model's kinematics agree.
  Eigen::Isometry3d physics_link_pose(int link) const;
  // The configuration entries of the arm joints (arm_joint_positions() order).
  std::span<const int> arm_dof_indices() const;
  // The end-effector as a point fixed in one link (the hand, midway between the finger
  // joints), for inverse kinematics: link_pose(link) * point == end_effector_position().
  int end_effector_link() const;
  Eigen::Vector3d end_effector_point_in_link() const;
  int left_finger_link() const;  // -1 if the robot has no such link
  int right_finger_link() const;
  // Paper: the end-effector is the mean of the two finger positions (the finger frames
  // sit at the pad centres in panda.urdf, so this is the TCP; RobotSpec::finger_point_m
  // moves the measured point of each finger); without fingers, the last link's origin.
  Eigen::Vector3d end_effector_position() const;
  // Each finger's measured point (RobotSpec::finger_point_m in its frame, mirrored in y
  // for the right finger), world frame; the last link's origin without fingers.
  Eigen::Vector3d left_finger_point() const;
  Eigen::Vector3d right_finger_point() const;
  // Whether a link is the hand or one of its fingers (by its URDF name).
  bool is_hand_link(int link) const;
  // The finger link's world orientation (q_P of Eq. 1; the left finger, which has the
  // hand's orientation).
  Eigen::Quaterniond finger_orientation() const;
  // z of the left finger's point minus z of the right one's (the authors' level-gripper term).
  double finger_height_difference_m() const;

  // --- drawing -------------------------------------------------------------------
  const std::vector<WorldObject>& objects() const;
  // Every body present, with its mesh, pose, scale and material.
  std::vector<VisualInstance> visuals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragaria::sim
