// The task's tunable constants: the reward terms ([reward]) and the grasp judgment
// ([grasp]). Defaults are the paper's formulation with the constants the authors ran
// (shared/facts/paper-setup.md); the authors' code variants are options, and
// RewardParams::authors_code() switches them all on.
#pragma once

#include <cmath>
#include <string>

namespace fragaria::sim {

// Paper Section 2.2: r_t = r_suc + r_col + r_tru + r_dis.
struct RewardParams {
  // r_dis = -delta1 (d_t + d_phi)^2 - delta2 max(z_T - z_P, 0) - delta3 theta_error^2  (Eq. 2)
  double delta1 = 100.0;
  double delta2 = 150.0;
  double delta3 = 20.0;
  double d_phi_m = 0.3;
  // Authors' code: delta3 weighs the squared height difference of the two fingers (a
  // level-gripper term) and theta_error^2 gets only theta_error_weight.
  bool delta3_on_finger_level = false;
  double theta_error_weight = 0.01;  // used only when delta3_on_finger_level
  // The theta_error term squared (Eq. 2); false: theta_error itself (the authors' code).
  bool theta_error_squared = true;
  // z_P of Eq. 2 is the higher finger's measured point instead of the end-effector's
  // (the authors' code: max(z_finger1, z_finger2)).
  bool height_from_highest_finger = false;

  // r_tru = -truncation_penalty every step before the episode ends (Eq. 3).
  double truncation_penalty = 2.0;
  // Also on the step that ends the episode (the authors' code: -2 on every step).
  bool truncation_penalty_on_last_step = false;

  // r_col (Eq. 4): -25 for a non-target ripe fruit, -risk for obstacles.
  double penalty_other_ripe = 25.0;
  double risk_unripe = 100.0;
  double risk_floor = 100.0;
  double risk_ridge = 100.0;
  double risk_leaf = 5.0;
  double risk_self_collision = 5.0;
  double risk_stalk = 5.0;  // another fruit's stalk (the target's own stalk costs nothing);
                            // not in the paper (no stalks there), priced like a leaf
  // Paper: one value per step, the most severe touched. true: the sum over touched objects.
  bool collision_sum_over_objects = false;
  // The authors' code: the sum of one penalty per kind touched, each unripe fruit a kind of
  // its own and all leaves one kind (the floor, the ridge, another ripe fruit, stalks, self
  // collisions one each); the collision counter counts each of them. Excludes
  // collision_sum_over_objects.
  bool collision_per_kind = false;
  // The authors' code: a fruit's stalk touched by an arm link other than the hand and the
  // fingers costs this, once per step (0: no such term). Not on a failed grasp's step.
  double stalk_touch_by_arm_penalty = 0.0;

  // r_suc: the pick with 0-based index i adds R_i = success_reward * (grows ? i + 1 : 1).
  // The paper leaves R_i open; the authors' code added 500 x (number picked so far).
  double success_reward = 500.0;
  bool success_reward_grows = true;
  // Authors' code: once after a pick, -(home_distance_weight * |home end-effector - next
  // target|)^2.
  bool home_distance_penalty = false;
  double home_distance_weight = 10.0;
  // Authors' code: touching another ripe fruit takes it away as picked, adding
  // touch_pick_bonus / (i + 1) (i = fruit picked before it) to the -penalty_other_ripe.
  bool touch_picks_ripe = false;
  double touch_pick_bonus = 100.0;
  // Authors' code: only the first other ripe fruit found touching is taken in a step.
  bool touch_pick_first_only = false;
  // Authors' code: the touch bonus is the sum of touch_pick_bonus / (i + 1) over every fruit
  // picked so far, the touched one included (i = 0, 1, ...), not the touched one's term alone.
  bool touch_pick_bonus_sum = false;
  // A closing of the jaws that holds nothing ends the episode with this penalty
  // (the facts say only "small"; the size of the per-step truncation penalty).
  double failed_grasp_penalty = 2.0;
  // Authors' code: the failed-grasp penalty divided by (picked so far + 1)^3.
  bool failed_grasp_penalty_scaled = false;

  // Everything the authors' code did differently from the paper's text (the reward's part
  // of scenes/configs/authors.toml).
  static RewardParams authors_code() {
    RewardParams p;
    p.delta3_on_finger_level = true;
    p.theta_error_squared = false;
    p.height_from_highest_finger = true;
    p.truncation_penalty_on_last_step = true;
    p.collision_per_kind = true;
    p.stalk_touch_by_arm_penalty = 5.0;
    p.home_distance_penalty = true;
    p.touch_picks_ripe = true;
    p.touch_pick_first_only = true;
    p.touch_pick_bonus_sum = true;
    p.failed_grasp_penalty_scaled = true;
    return p;
  }

  // Each setting declared once (sim/input/setting.h): key, label, unit, range, live, doc.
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
    v.field("delta1", s.delta1).range(0.0, 1e4).live()
        .label("delta1 (distance)").doc("weight of the squared distance (d_t + d_phi)^2 (Eq. 2)");
    v.field("delta2", s.delta2).range(0.0, 1e4).live()
        .label("delta2 (height)").doc("weight of the height shortfall max(z_T - z_P, 0) (Eq. 2)");
    v.field("delta3", s.delta3).range(0.0, 1e4).live()
        .label("delta3 (angle)")
        .doc("weight of theta_error^2 (Eq. 2); of the finger level with delta3_on_finger_level");
    v.field("d_phi_m", s.d_phi_m).range(0.0, 10.0).unit("m").live()
        .label("d_phi").doc("offset added to the distance before squaring (Eq. 2)");
    v.field("delta3_on_finger_level", s.delta3_on_finger_level).live()
        .label("delta3 finger level")
        .doc("authors' code: delta3 weighs the squared height difference of the two fingers");
    v.field("theta_error_weight", s.theta_error_weight).range(0.0, 1e4).live()
        .applies_if(s.delta3_on_finger_level).label("theta_error weight")
        .doc("weight of the theta_error term when delta3 is on the finger level");
    v.field("theta_error_squared", s.theta_error_squared).live()
        .label("theta_error squared")
        .doc("the theta_error term squared (Eq. 2; false: theta_error itself, the authors' code)");
    v.field("height_from_highest_finger", s.height_from_highest_finger).live()
        .label("z_P highest finger")
        .doc("z_P of Eq. 2 is the higher finger's point, not the end-effector's (authors' code)");
    v.field("truncation_penalty", s.truncation_penalty).range(0.0, 1e4).live()
        .label("truncation penalty").doc("r_tru per step before the episode ends (Eq. 3)");
    v.field("truncation_penalty_on_last_step", s.truncation_penalty_on_last_step).live()
        .label("truncation on last step")
        .doc("r_tru also on the step that ends the episode (the authors' code)");
    v.field("penalty_other_ripe", s.penalty_other_ripe).range(0.0, 1e4).live()
        .label("other ripe fruit").doc("r_col for touching a ripe fruit that is not the target (Eq. 4)");
    v.field("risk_unripe", s.risk_unripe).range(0.0, 1e4).live()
        .label("risk unripe").doc("r_col for touching an unripe fruit (Eq. 4)");
    v.field("risk_floor", s.risk_floor).range(0.0, 1e4).live()
        .label("risk floor").doc("r_col for touching the floor (Eq. 4)");
    v.field("risk_ridge", s.risk_ridge).range(0.0, 1e4).live()
        .label("risk ridge").doc("r_col for touching the soil ridge (Eq. 4)");
    v.field("risk_leaf", s.risk_leaf).range(0.0, 1e4).live()
        .label("risk leaf").doc("r_col for touching a leaf (Eq. 4)");
    v.field("risk_self_collision", s.risk_self_collision).range(0.0, 1e4).live()
        .label("risk self-collision").doc("r_col for the arm touching itself (Eq. 4)");
    v.field("risk_stalk", s.risk_stalk).range(0.0, 1e4).live()
        .label("risk stalk").doc("r_col for touching another fruit's stalk (not in the paper)");
    v.field("collision_sum_over_objects", s.collision_sum_over_objects).live()
        .label("sum collisions")
        .doc("r_col sums over the objects touched (false: the most severe one, as the paper)");
    v.field("collision_per_kind", s.collision_per_kind).live()
        .label("collision per kind")
        .doc("authors' code: one penalty per kind touched (each unripe fruit, the leaves, ...)");
    v.rule({"collision_per_kind", "collision_sum_over_objects"}, [&s] {
      return s.collision_per_kind && s.collision_sum_over_objects
                 ? std::string("expected collision_per_kind and collision_sum_over_objects not "
                               "both true (one collision rule at a time)")
                 : std::string();
    });
    v.field("stalk_touch_by_arm_penalty", s.stalk_touch_by_arm_penalty).range(0.0, 1e4).live()
        .label("stalk touched by arm")
        .doc("authors' code: a stalk touched by an arm link other than the hand (0: none)");
    v.field("success_reward", s.success_reward).range(0.0, 1e6).live()
        .label("success reward").doc("R_i of the pick with index i (r_suc)");
    v.field("success_reward_grows", s.success_reward_grows).live()
        .label("success grows").doc("R_i = success_reward x (i + 1) (false: success_reward)");
    v.field("home_distance_penalty", s.home_distance_penalty).live()
        .label("home dist. penalty")
        .doc("authors' code: once after a pick, -(weight x |home - next target|)^2");
    v.field("home_distance_weight", s.home_distance_weight).range(0.0, 1e4).live()
        .applies_if(s.home_distance_penalty).label("home distance weight")
        .doc("weight of the home-to-next-target distance");
    v.field("touch_picks_ripe", s.touch_picks_ripe).live()
        .label("touch picks ripe")
        .doc("authors' code: touching another ripe fruit takes it away as picked");
    v.field("touch_pick_bonus", s.touch_pick_bonus).range(0.0, 1e6).live()
        .applies_if(s.touch_picks_ripe).label("touch-pick bonus")
        .doc("bonus / (i + 1) added for a fruit picked by touch");
    v.field("touch_pick_first_only", s.touch_pick_first_only).live()
        .applies_if(s.touch_picks_ripe).label("touch picks first only")
        .doc("authors' code: only the first other ripe fruit found touching is taken in a step");
    v.field("touch_pick_bonus_sum", s.touch_pick_bonus_sum).live()
        .applies_if(s.touch_picks_ripe).label("touch bonus sum")
        .doc("authors' code: the bonus sums bonus / (i + 1) over every fruit picked so far");
    v.field("failed_grasp_penalty", s.failed_grasp_penalty).range(0.0, 1e4).live()
        .label("failed grasp penalty").doc("penalty of a closing that holds nothing (ends the episode)");
    v.field("failed_grasp_penalty_scaled", s.failed_grasp_penalty_scaled).live()
        .label("failed grasp scaled")
        .doc("authors' code: the failed-grasp penalty divided by (picked so far + 1)^3");
  }
};

// When the jaws close and when a pick holds.
struct GraspParams {
  // The grasp judgment area: d_t below this radius (paper-setup.md: 0.08 m) ...
  double grasp_radius_m = 0.08;
  // ... and the angle error of Eq. 1 below this limit. The authors' code checked only the
  // distance; the paper gates on the angle too. 0.5 rad (29 deg) rejects clearly tilted
  // grasps while staying well above the errors trained policies reach (paper: mean AE about
  // 0.1 rad, 76% of picks below 0.05 rad), so it does not change the task they learned.
  // Set to pi (3.1416) to check distance only, as the authors' code did.
  double angle_error_limit_rad = 0.5;
  // The authors' grasp: the fingers are set shut at once (no physics, no reach-in) and the
  // distance is measured again; the pick holds if it is still below hold_radius_m.
  bool instant = false;
  // The closing: each finger driven towards 0 at this speed with at most this force
  // (Franka Hand: 70 N continuous; 20 N is gentle for fruit).
  double finger_close_speed_mps = 0.1;
  double finger_force_n = 20.0;
  // Physics time allowed for the closing before the hold is judged.
  double close_duration_s = 0.5;
  // The hold: both finger pads touch the target fruit or its stalk (if required) and the
  // fruit is still within hold_radius_m of the end-effector with the jaws closed.
  bool hold_requires_both_pads = true;
  double hold_radius_m = 0.08;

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
    v.field("grasp_radius_m", s.grasp_radius_m).above(0.0).max(1.0).unit("m").live()
        .label("grasp radius").doc("the jaws close when d_t is below this radius");
    v.field("angle_error_limit_rad", s.angle_error_limit_rad).above(0.0).max(3.1416).unit("rad")
        .live().label("angle error limit")
        .doc("... and the angle error (Eq. 1) below this limit (pi: distance only)");
    v.field("instant", s.instant).live().label("instant grasp")
        .doc("authors' grasp: fingers set shut at once, the distance measured again");
    v.field("finger_close_speed_mps", s.finger_close_speed_mps).above(0.0).max(10.0).unit("m/s")
        .live().applies_unless(s.instant).label("finger speed").doc("speed of each finger while closing");
    v.field("finger_force_n", s.finger_force_n).above(0.0).max(1000.0).unit("N").live()
        .applies_unless(s.instant)
        .label("finger force").doc("force limit of each finger while closing");
    v.field("close_duration_s", s.close_duration_s).above(0.0).max(10.0).unit("s").live()
        .applies_unless(s.instant)
        .label("close duration").doc("physics time of the closing before the hold is judged");
    v.field("hold_requires_both_pads", s.hold_requires_both_pads).live()
        .applies_unless(s.instant)
        .label("hold needs both pads")
        .doc("a hold needs both finger pads on the target fruit or its stalk");
    v.field("hold_radius_m", s.hold_radius_m).above(0.0).max(1.0).unit("m").live()
        .label("hold radius").doc("a held fruit is within this distance of the end-effector");
  }
};

inline constexpr const char* kRewardSection = "reward";
inline constexpr const char* kGraspSection = "grasp";

}  // namespace fragaria::sim
