// PickingEnv: the strawberry-picking task on top of a World (issue 2, "Environment").
// reset(seed) builds a fresh World from the scene randomised with that seed;
// step(action) applies 7 joint increments, runs the physics, judges the grasp, and
// reports every reward term of the paper (Section 2.2) one by one.
//
// The grasp: when the end-effector (mean of the two finger positions) is within
// GraspParams::grasp_radius_m of the current target and the angle error (Eq. 1) is
// below angle_error_limit_rad, the grasp runs in the physics within that step: the
// arm reaches in (keeping the hand's orientation, the servo carries the end-effector
// to a pre-grasp point 6 cm back along the hand's approach axis from the fruit, then
// along that axis onto the fruit, for at most reach_in_duration_s; 0 turns this off),
// then the fingers close (close_duration_s). The pick holds when both
// finger pads touch the target fruit or its stalk (hold_requires_both_pads) and the
// fruit is within hold_radius_m; the fruit is then taken away and the arm put back
// at its home pose. A closing that holds nothing ends the episode with the small
// failed-grasp penalty.
//
// Determinism: the same scene, seed and actions give bitwise identical results,
// and reset(seed) does not depend on earlier episodes (the World is rebuilt).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sim/contacts.h"
#include "sim/reward.h"
#include "sim/robot_model.h"
#include "sim/scene_spec.h"
#include "sim/task_params.h"
#include "sim/world.h"

namespace fragaria::sim {

// Section [env] of a configuration, with the task's [reward] and [grasp] parameters.
struct EnvParams {
  double action_limit_rad = 0.5;  // each joint increment is clipped to +-this
  int max_steps = 500;            // truncation (paper: 500 steps per episode)
  // The grasp's reach-in: physics time the arm may take to carry the end-effector onto
  // the fruit once the judgment area is entered (0: close where it is).
  double reach_in_duration_s = 0.75;
  // Reach-in stops early once the end-effector is this close to the fruit centre.
  double reach_in_tolerance_m = 0.005;
  // The targets in the order of the scene's ripe fruit (after a sorted layout draw: nearest
  // the origin first), not the remaining ripe fruit nearest the end-effector (paper).
  bool fixed_pick_order = false;
  // d_t is the mean of the two fingers' distances to the target point, not the distance
  // of their mean (the authors' code).
  bool finger_distance_mean = false;
  // On the step that truncates the episode only r_dis (without the level-gripper term) and
  // r_tru count: no touch, grasp or contact is judged (the authors' code returns there).
  bool truncation_returns_early = false;
  // The truncating step also reports terminated, so a learner does not bootstrap past it
  // (the authors' environment set both, and stable-baselines3 then stores a terminal).
  bool truncation_terminates = false;
  // Only the contacts of the action's last physics step count (PyBullet's getContactPoints
  // after stepping), not those of every physics step.
  bool contacts_last_substep = false;
  // A fruit's stalk is part of its plant: touching it counts as touching the fruit (the
  // authors' plants are one body of fruit and branch).
  bool stalk_part_of_fruit = false;
  RewardParams reward;
  GraspParams grasp;

  template <class V>
  void for_each_field(V& v) {
    fields(*this, v);
  }
  template <class V>
  void for_each_field(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("action_limit_rad", s.action_limit_rad).above(0.0).max(3.1416).unit("rad")
        .label("action limit").doc("each joint increment is clipped to +-this");
    v.field("max_steps", s.max_steps).range(1, 1e6).unit("steps")
        .label("max steps").doc("an episode is truncated after this many steps");
    v.field("reach_in_duration_s", s.reach_in_duration_s).range(0.0, 10.0).unit("s")
        .label("reach-in duration")
        .doc("physics time to carry the end-effector onto the fruit before closing (0: none)");
    v.field("reach_in_tolerance_m", s.reach_in_tolerance_m).range(0.0, 1.0).unit("m")
        .label("reach-in tolerance").doc("the reach-in stops this close to the fruit centre");
    v.field("fixed_pick_order", s.fixed_pick_order).label("fixed pick order")
        .doc("targets in the scene's order of ripe fruit, not the nearest remaining (authors')");
    v.field("finger_distance_mean", s.finger_distance_mean).label("finger distance mean")
        .doc("d_t is the mean of the fingers' distances, not the distance of their mean (authors')");
    v.field("truncation_returns_early", s.truncation_returns_early).label("truncation returns early")
        .doc("the truncating step pays r_dis and r_tru only, nothing else judged (authors')");
    v.field("truncation_terminates", s.truncation_terminates).label("truncation terminates")
        .doc("the truncating step is also stored as terminal (the authors' environment)");
    v.field("contacts_last_substep", s.contacts_last_substep).label("contacts last substep")
        .doc("only the contacts of the action's last physics step count (PyBullet's way)");
    v.field("stalk_part_of_fruit", s.stalk_part_of_fruit).label("stalk part of fruit")
        .doc("touching a fruit's stalk counts as touching the fruit (the authors' plants)");
  }
};
inline constexpr const char* kEnvSection = "env";

// Throws std::invalid_argument naming the section, key and value when a parameter is outside
// its declared range. Input is checked where it enters (sim/input/settings.h); a value that gets
// this far out of range is a fault of the caller, not the user's.
void validate(const EnvParams& p);
void validate(const RewardParams& p);
void validate(const GraspParams& p);

// The environment's parameters for a scene: the defaults with the scene's [reward] and
// [grasp] sections (the layer a run's configuration starts from, docs/settings.md).
inline EnvParams scene_env_params(const SceneSpec& spec) {
  EnvParams p;
  p.reward = spec.reward;
  p.grasp = spec.grasp;
  return p;
}

// Everything one step reports. Vectors keep their capacity between steps.
struct StepResult {
  std::vector<float> observation;             // 7 joint angles (rad), current target position (m)
  RewardTerms terms;                          // r_dis, r_tru, r_col, r_suc of this step
  RewardFactors factors;                      // what this step's weighted terms multiply
  double reward = 0.0;                        // terms.total()
  int picks = 0;                              // fruit picked in this step
  std::vector<double> pick_angle_errors_rad;  // angle error (Eq. 1) at each of those picks
  std::vector<int> picked_fruits;             // their SceneSpec::fruits indices
  std::vector<Contact> contacts;              // classified contacts of this step
  int collision_count = 0;  // what the collision counter adds (reward.h collision_count)
  bool grasp_attempted = false;               // the jaws closed in this step
  // End-effector after the action's physics (before a pick sends the arm home): the
  // grasp point when a grasp was judged.
  Eigen::Vector3d end_effector_m = Eigen::Vector3d::Zero();
  int target_index = -1;  // current target (SceneSpec::fruits), -1: none
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();  // its target point now
  double distance_m = 0.0;                             // d_t after the action's physics
  double angle_error_rad = 0.0;                        // Eq. 1 after the action's physics
  int picked_total = 0;                                // picked so far in the episode
  bool terminated = false;                             // every target picked, or a failed grasp
  bool truncated = false;                              // max_steps reached
  bool success = false;                                // every target picked
  bool failed_grasp = false;                           // the jaws closed on nothing
  int step_index = 0;                                  // 1 for the first step of an episode
  // On the episode's last step: the final grasp point was correct (the episode ended with
  // a hold, or the end-effector ended inside the target's grasp judgment area).
  bool final_grasp_correct = false;
};

class PickingEnv {
 public:
  // Loads the robot once (spec.robot.urdf); throws std::invalid_argument on bad params.
  // With randomisation.layout_per_run the run's layout is drawn here from run_seed
  // (sim::draw_layout), and scene() is that layout.
  PickingEnv(const SceneSpec& spec, const EnvParams& params, std::uint64_t run_seed = 0);
  ~PickingEnv();
  PickingEnv(const PickingEnv&) = delete;
  PickingEnv& operator=(const PickingEnv&) = delete;

  int observation_size() const;  // 10
  int action_size() const;       // 7
  int target_count() const;      // ripe fruit in the scene

  // A new episode on the scene randomised with `seed` (sim/scene_random.h).
  const std::vector<float>& reset(std::uint64_t seed);
  // One action of action_size() joint increments (rad). Call reset() first.
  const StepResult& step(std::span<const float> action);

  // Applied from the next step; validated (std::invalid_argument).
  void set_reward_params(const RewardParams& p);
  void set_grasp_params(const GraspParams& p);
  const EnvParams& params() const;

  const SceneSpec& scene() const;          // the spec as given (with the run's layout)
  const SceneSpec& episode_scene() const;  // this episode's randomised spec
  const World& world() const;
  const StepResult& last_step() const;
  bool episode_over() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragaria::sim
