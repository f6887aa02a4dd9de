// ScriptedPolicy: the proof that the picking task is solvable. Damped least-squares
// inverse kinematics towards the current target, then the grasp, acting only through
// PickingEnv's action interface (7 joint increments), as a learned policy would. It
// reads nothing but the observation (joint angles, target position) and the robot's
// kinematic model.
//
// The approach: fingers pointing straight down with the jaws closing along the world
// x axis (a half turn from the identity, so the angle error of Eq. 1 is ~0; the fruit
// hang in a row along y, so the pads pass between neighbours), first to a point
// above the fruit, then straight down until the env's grasp judgment takes over.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <vector>

#include "sim/picking_env.h"

namespace fragaria::sim {

struct ScriptedPolicyParams {
  double approach_height_m = 0.14;   // above the fruit before the descent (clears stalks)
  double align_tolerance_m = 0.012;  // horizontal error below which the descent starts
  double max_cartesian_step_m = 0.04;  // end-effector travel asked for per step
  double orientation_weight = 0.5;     // of the rotation error against the position error
  double damping = 0.03;               // DLS damping (m)
  double gain = 1.0;                   // fraction of the IK step taken per action
};

class ScriptedPolicy {
 public:
  ScriptedPolicy(const PickingEnv& env, ScriptedPolicyParams params = {});
  ~ScriptedPolicy();

  // The action for an observation of env.observation_size() values; writes
  // env.action_size() joint increments (rad).
  void act(std::span<const float> observation, std::span<float> action);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragaria::sim
