// The scripted picker: DLS IK on the robot model, from the observation alone.
#include "sim/scripted_policy.h"

#include <algorithm>
#include <cmath>

#include "sim/inverse_kinematics.h"

namespace fragaria::sim {

namespace {

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// The horizontal jaw line (of four, every 45 degrees) whose hand and open pads, placed
// for a top-down grasp of the target, keep the most clearance from the other fruit.
Eigen::Vector3d choose_jaw_direction(const World& world, int target, const Eigen::Vector3d& at) {
  Eigen::Vector3d best = Eigen::Vector3d::UnitX();
  double best_clearance = -1e9;
  for (int k = 0; k < 4; ++k) {
    const double yaw = k * 0.25 * 3.141592653589793;
    const Eigen::Vector3d jaw(std::cos(yaw), std::sin(yaw), 0.0);
    double clearance = 1e9;
    for (int f = 0; f < world.fruit_count(); ++f) {
      if (f == target || !world.fruit_present(f)) continue;
      const Eigen::Vector3d p = world.fruit_position(f);
      const double r = 0.5 * std::max(world.spec().fruits[f].diameter_m, world.spec().fruits[f].length_m);
      // Hand: a bar 0.2 m across the jaws, 7.5 cm above the pad centres, radius 3 cm.
      const Eigen::Vector3d hand_c = at + Eigen::Vector3d(0, 0, 0.075);
      clearance = std::min(clearance, segment_distance(p, hand_c - 0.07 * jaw, hand_c + 0.07 * jaw) - 0.03 - r);
      // Open pads: vertical bars at +-4.7 cm along the jaws.
      for (double side : {-1.0, 1.0}) {
        const Eigen::Vector3d pad = at + side * 0.047 * jaw;
        clearance = std::min(clearance, segment_distance(p, pad - Eigen::Vector3d(0, 0, 0.025),
                                                         pad + Eigen::Vector3d(0, 0, 0.045)) - 0.012 - r);
      }
    }
    if (clearance > best_clearance + 1e-9) {
      best_clearance = clearance;
      best = jaw;
    }
  }
  return best;
}

}  // namespace

struct ScriptedPolicy::Impl {
  const PickingEnv& env;
  ScriptedPolicyParams params;
  const RobotModel& robot;
  Eigen::Isometry3d base;
  int link;
  Eigen::Vector3d point;
  std::vector<int> arm_dofs;
  double finger_opening;
  DlsIk ik;
  std::vector<double> q;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> dq;
  std::vector<double> q_goal;
  double step_duration_s;
  int planned_target = -2;
  Eigen::Vector3d jaw_direction = Eigen::Vector3d::UnitX();

  Impl(const PickingEnv& env, ScriptedPolicyParams p)
      : env(env),
        params(p),
        robot(env.world().robot()),
        base(env.world().base_pose()),
        link(env.world().end_effector_link()),
        point(env.world().end_effector_point_in_link()),
        arm_dofs(env.world().arm_dof_indices().begin(), env.world().arm_dof_indices().end()),
        finger_opening(env.scene().robot.home_finger_opening_m),
        ik(robot, arm_dofs),
        step_duration_s(env.scene().physics.timestep_s * env.scene().physics.substeps_per_action) {
    q.assign(robot.dof_count(), finger_opening);
    dq.assign(arm_dofs.size(), 0.0);
  }
};

ScriptedPolicy::ScriptedPolicy(const PickingEnv& env, ScriptedPolicyParams params)
    : impl_(std::make_unique<Impl>(env, params)) {}
ScriptedPolicy::~ScriptedPolicy() = default;

void ScriptedPolicy::act(std::span<const float> observation, std::span<float> action) {
  Impl& s = *impl_;
  const std::size_t n = s.arm_dofs.size();
  for (std::size_t i = 0; i < n; ++i) s.q[s.arm_dofs[i]] = observation[i];
  const Eigen::Vector3d target(observation[n], observation[n + 1], observation[n + 2]);

  forward_kinematics(s.robot, s.q, s.poses);
  for (auto& p : s.poses) p = s.base * p;
  const Eigen::Isometry3d& hand = s.poses[s.link];
  const Eigen::Vector3d ee = hand * s.point;

  // Fingers down (hand z = -world z); the jaw direction (hand y) is chosen once per
  // target to keep the hand and pads clear of the other fruit. Of the two hands with
  // that jaw line take the one nearer the current yaw, so the wrist never turns far.
  const int target_index = s.env.world().target_fruit();
  if (target_index != s.planned_target) {
    s.planned_target = target_index;
    s.jaw_direction = choose_jaw_direction(s.env.world(), target_index, target);
  }
  const double sign = hand.linear().col(1).dot(s.jaw_direction) >= 0 ? 1.0 : -1.0;
  Eigen::Matrix3d down;
  down.col(1) = sign * s.jaw_direction;
  down.col(2) = -Eigen::Vector3d::UnitZ();
  down.col(0) = down.col(1).cross(down.col(2));

  // Above the fruit first (turning the hand on the way), then straight down onto it;
  // the env's grasp judgment takes over inside the grasp radius.
  const Eigen::Vector2d horizontal = (target - ee).head<2>();
  const double turn_left = rotation_error(hand.linear(), down).norm();
  Eigen::Vector3d goal = target + Eigen::Vector3d(0, 0, s.params.approach_height_m);
  if (horizontal.norm() < s.params.align_tolerance_m && turn_left < 0.15 && ee.z() > target.z())
    goal = target;
  Eigen::Vector3d step = goal - ee;
  if (step.norm() > s.params.max_cartesian_step_m)
    step *= s.params.max_cartesian_step_m / step.norm();
  const Eigen::Vector3d ee_goal = ee + step;
  // Turn at most this much per step, so position and orientation progress together.
  const Eigen::Vector3d turn = rotation_error(hand.linear(), down);
  Eigen::Matrix3d hand_goal = down;
  if (turn.norm() > 0.2)
    hand_goal = Eigen::AngleAxisd(0.2, turn.normalized()).toRotationMatrix() * hand.linear();

  // Solve for this step's configuration on the model (a few DLS iterations).
  s.q_goal = s.q;
  for (int it = 0; it < 8; ++it) {
    s.ik.step(s.poses, s.link, s.point, ee_goal, &hand_goal, s.params.orientation_weight,
              s.params.damping, s.dq);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& joint = s.robot.joints[s.robot.dof_joints[s.arm_dofs[i]]];
      double& v = s.q_goal[s.arm_dofs[i]];
      v = std::clamp(v + s.dq[i], joint.lower, joint.upper);
    }
    forward_kinematics(s.robot, s.q_goal, s.poses);
    for (auto& p : s.poses) p = s.base * p;
  }
  // Scale the whole move so that every joint can make it in one step at its velocity
  // limit: the joints then arrive together and the hand follows the intended path.
  double scale = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& joint = s.robot.joints[s.robot.dof_joints[s.arm_dofs[i]]];
    const double reach = 0.9 * joint.velocity_limit * s.step_duration_s;
    const double move = std::abs(s.q_goal[s.arm_dofs[i]] - s.q[s.arm_dofs[i]]);
    if (move > reach && reach > 0) scale = std::min(scale, reach / move);
  }
  for (std::size_t i = 0; i < n && i < action.size(); ++i) {
    const double move = scale * (s.q_goal[s.arm_dofs[i]] - s.q[s.arm_dofs[i]]);
    action[i] = static_cast<float>(std::clamp(s.params.gain * move, -0.5, 0.5));
  }
}

}  // namespace fragaria::sim
