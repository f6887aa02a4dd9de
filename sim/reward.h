// The reward terms of the paper (Section 2.2) and the angle error of Eq. 1, as pure
// functions of plain values. PickingEnv gathers the inputs each step; these say what
// they are worth. Every constant comes from RewardParams (sim/task_params.h).
#pragma once

#include <Eigen/Geometry>
#include <span>

#include "sim/contacts.h"
#include "sim/task_params.h"

namespace fragaria::sim {

// The four terms of one step, reported one by one; r_t is their sum (Eq. 6).
struct RewardTerms {
  double distance = 0.0;    // r_dis
  double truncation = 0.0;  // r_tru
  double collision = 0.0;   // r_col
  double success = 0.0;     // r_suc (picks, the authors' home-distance penalty, touch bonuses,
                            //        the failed-grasp penalty)
  double total() const { return distance + truncation + collision + success; }
};

// What the weighted terms of the reward multiply, free of the weights, summed over steps
// (one step's, or a whole episode's): from these and a RewardParams, reward_from_factors gives
// r_dis + r_tru + r_suc again under any delta1..delta3, d_phi, theta_error_weight, truncation
// penalty and success reward (and their switches), so that recorded episodes can be re-scored
// under new weights without running them again. r_col is not a weighted sum of counts (the
// paper's term takes the largest penalty of a step); it stays as recorded.
struct RewardFactors {
  int distance_steps = 0;       // steps with a target, on which r_dis was judged
  double distance_m = 0;        // sum of d_t
  double distance_sq_m2 = 0;    // sum of d_t^2
  double below_target_m = 0;    // sum of max(z_T - z_P, 0), z_P the end-effector's
  double below_target_highest_finger_m = 0;  // the same with z_P the higher finger's
  double angle_rad = 0;         // sum of theta_error (Eq. 1)
  double angle_sq_rad2 = 0;     // sum of theta_error^2
  int finger_level_steps = 0;   // steps on which the level-gripper term is judged
  double finger_level_sq_m2 = 0;  // sum of the fingers' height difference^2 on those
  int steps = 0;                // every step
  int ending_steps = 0;         // steps that ended the episode
  int picks = 0;                // picks by grasp (Eq. 5's R_i)
  int pick_ordinals = 0;        // sum of (picks_before + 1) over those picks
  double other_success = 0;     // the rest of r_suc as it was given: touch bonuses, the
                                // home-distance and the failed-grasp terms
  RewardFactors& operator+=(const RewardFactors& o);
};

// r_dis + r_tru + r_suc of the steps summed in `f`, under `p`.
double reward_from_factors(const RewardFactors& f, const RewardParams& p);

// Rotation angle between two orientations, 2 arccos|q_a . q_b|, in [0, pi].
// Inputs are normalised first; the sign of either quaternion does not matter.
double quaternion_angle_rad(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b);

// Paper Eq. 1: theta_error = pi - min(theta_P, theta_P'), theta_P = 2 arccos|q_P . q_T|,
// theta_P' = 2 arccos|q_P' . q_T| with q_P' = -q_P the opposite quaternion of the same
// orientation. Because of the absolute value theta_P' = theta_P, so this is
// pi - 2 arccos|q_P . q_T|: zero when q_P is a half turn away from q_T, pi when they are equal.
// With the authors' q_T = identity and q_P the finger link's world orientation, the error is
// small for a gripper turned upside down (fingers pointing to the ground), e.g. 0.008 rad at
// the home pose. q_P: finger link orientation (world); q_T: target orientation.
double angle_error_rad(const Eigen::Quaterniond& q_p,
                       const Eigen::Quaterniond& q_t = Eigen::Quaterniond::Identity());

// Inputs of r_dis for one step.
struct DistanceInputs {
  double distance_m = 0.0;                  // d_t: end-effector (mean of the two fingers) to target
  double target_z_m = 0.0;                  // z_T
  double end_effector_z_m = 0.0;            // z_P
  double highest_finger_z_m = 0.0;          // the higher finger's z (authors' variant of z_P)
  double angle_error_rad = 0.0;             // theta_error (Eq. 1)
  double finger_height_difference_m = 0.0;  // z of one finger minus the other (authors' variant)
};

// Eq. 2: -delta1 (d_t + d_phi)^2 - delta2 max(z_T - z_P, 0) - delta3 theta_error^2; with
// delta3_on_finger_level the last term is theta_error_weight theta_error^2 (theta_error
// itself unless theta_error_squared) and delta3 goes to reward_finger_level. z_P is the
// higher finger's z with height_from_highest_finger.
double reward_distance(const DistanceInputs& in, const RewardParams& p);

// The authors' level-gripper term: -delta3 dz_fingers^2 with delta3_on_finger_level, else 0.
double reward_finger_level(double finger_height_difference_m, const RewardParams& p);

// Eq. 3: -truncation_penalty on every step that does not end the episode (by truncation or
// completion), 0 on the step that ends it (-truncation_penalty on every step with
// truncation_penalty_on_last_step).
double reward_truncation(bool episode_ends_this_step, const RewardParams& p);

// The penalty (a positive number) for touching one object of this kind; 0 for the target
// fruit and for the target's own stalk.
double collision_penalty(ContactKind kind, bool is_target_stalk, const RewardParams& p);

// Eq. 4 over the step's contacts: minus the largest penalty among them (the paper's one
// value per step), or minus the sum over distinct touched objects (kind, object_index)
// with collision_sum_over_objects. target_fruit_index: SceneSpec::fruits index of the
// current target (-1: none), used to recognise the target's stalk.
// With collision_per_kind: minus the sum of one penalty per kind touched (each unripe fruit
// its own kind, all leaves one kind).
double reward_collision(std::span<const Contact> contacts, int target_fruit_index,
                        const RewardParams& p);

// What the collision counter adds for a step: 1 if the step had a penalised contact (the
// paper's "steps with a collision"), or with collision_per_kind the number of penalised
// kinds touched (each unripe fruit its own kind, all leaves one).
int collision_count(std::span<const Contact> contacts, int target_fruit_index,
                    const RewardParams& p);

// Eq. 5: R_i for the pick with 0-based index picks_before (fruit picked before it in the
// episode): success_reward * (picks_before + 1) if success_reward_grows, else success_reward.
double success_reward(int picks_before, const RewardParams& p);

// Authors' code, once after a pick: -(home_distance_weight * distance)^2 with distance from
// the end-effector's home position to the next target; 0 unless home_distance_penalty.
double home_distance_reward(double home_to_next_target_m, const RewardParams& p);

// Authors' code, touching another ripe fruit takes it: +touch_pick_bonus / (picks_before + 1),
// or with touch_pick_bonus_sum the sum of touch_pick_bonus / (i + 1) for i = 0 ..
// picks_before; 0 unless touch_picks_ripe. (The -penalty_other_ripe comes through
// reward_collision.)
double touch_pick_reward(int picks_before, const RewardParams& p);

// A closing that holds nothing: -failed_grasp_penalty, divided by (picked + 1)^3 with
// failed_grasp_penalty_scaled (picked: fruit picked before it in the episode).
double failed_grasp_reward(int picked, const RewardParams& p);

}  // namespace fragaria::sim
