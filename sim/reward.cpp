// The paper's reward terms (Section 2.2) and angle error (Eq. 1).
#include "sim/reward.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace fragaria::sim {

double quaternion_angle_rad(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const double dot = std::abs(q_a.normalized().coeffs().dot(q_b.normalized().coeffs()));
  // Rounding can push |dot| of equal orientations just above 1.
  return 2.0 * std::acos(std::min(dot, 1.0));
}

double angle_error_rad(const Eigen::Quaterniond& q_p, const Eigen::Quaterniond& q_t) {
  const Eigen::Quaterniond q_p_opposite(-q_p.w(), -q_p.x(), -q_p.y(), -q_p.z());
  const double theta_p = quaternion_angle_rad(q_p, q_t);
  const double theta_p_opposite = quaternion_angle_rad(q_p_opposite, q_t);
  return std::numbers::pi - std::min(theta_p, theta_p_opposite);  // Eq. 1
}

double reward_distance(const DistanceInputs& in, const RewardParams& p) {
  const double approach = in.distance_m + p.d_phi_m;
  const double z_p = p.height_from_highest_finger ? in.highest_finger_z_m : in.end_effector_z_m;
  const double below_target = std::max(in.target_z_m - z_p, 0.0);
  const double theta_sq = in.angle_error_rad * in.angle_error_rad;
  double attitude = p.delta3 * theta_sq;  // Eq. 2
  if (p.delta3_on_finger_level)
    attitude = p.theta_error_weight * (p.theta_error_squared ? theta_sq : in.angle_error_rad);
  return -p.delta1 * approach * approach - p.delta2 * below_target - attitude;
}

double reward_finger_level(double finger_height_difference_m, const RewardParams& p) {
  if (!p.delta3_on_finger_level) return 0.0;
  return -p.delta3 * finger_height_difference_m * finger_height_difference_m;
}

double reward_truncation(bool episode_ends_this_step, const RewardParams& p) {
  if (p.truncation_penalty_on_last_step) return -p.truncation_penalty;
  return episode_ends_this_step ? 0.0 : -p.truncation_penalty;  // Eq. 3
}

double collision_penalty(ContactKind kind, bool is_target_stalk, const RewardParams& p) {
  switch (kind) {
    case ContactKind::TargetFruit:
      return 0.0;
    case ContactKind::OtherRipeFruit:
      return p.penalty_other_ripe;
    case ContactKind::UnripeFruit:
      return p.risk_unripe;
    case ContactKind::Stalk:
      return is_target_stalk ? 0.0 : p.risk_stalk;
    case ContactKind::Leaf:
      return p.risk_leaf;
    case ContactKind::Ridge:
      return p.risk_ridge;
    case ContactKind::Floor:
      return p.risk_floor;
    case ContactKind::SelfCollision:
      return p.risk_self_collision;
  }
  return 0.0;
}

namespace {

struct CollisionTally {
  double largest = 0.0;       // the most severe penalty touched
  double object_sum = 0.0;    // one penalty per distinct object
  double kind_sum = 0.0;      // one penalty per kind (each unripe fruit a kind)
  int penalised_kinds = 0;    // kinds with a penalty
};

CollisionTally tally_collisions(std::span<const Contact> contacts, int target_fruit_index,
                                const RewardParams& p) {
  // The object a contact touched, (kind, index); self-collisions as the unordered link pair.
  auto object_of = [](const Contact& c) {
    int object = c.object_index;
    if (c.kind == ContactKind::SelfCollision)
      object = std::min(c.arm_link, c.object_index) * 1000 + std::max(c.arm_link, c.object_index);
    return std::pair<int, int>(static_cast<int>(c.kind), object);
  };
  // The authors' kinds: each unripe fruit apart, every other kind as one.
  auto kind_of = [](const Contact& c) {
    const int object = c.kind == ContactKind::UnripeFruit ? c.object_index : -1;
    return std::pair<int, int>(static_cast<int>(c.kind), object);
  };
  CollisionTally t;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const bool target_stalk = c.kind == ContactKind::Stalk && target_fruit_index >= 0 &&
                              c.object_index == target_fruit_index;
    const double penalty = collision_penalty(c.kind, target_stalk, p);
    if (penalty <= 0.0) continue;
    t.largest = std::max(t.largest, penalty);
    // An object touched by several links (or listed twice) is paid once. A step has a few
    // contacts, so a scan of the earlier ones is cheaper than a set and allocates nothing.
    const auto object = object_of(c);
    const auto kind = kind_of(c);
    bool first_object = true, first_kind = true;
    for (std::size_t j = 0; j < i; ++j) {
      const Contact& e = contacts[j];
      const bool e_target_stalk = e.kind == ContactKind::Stalk && target_fruit_index >= 0 &&
                                  e.object_index == target_fruit_index;
      if (collision_penalty(e.kind, e_target_stalk, p) <= 0.0) continue;
      first_object = first_object && object_of(e) != object;
      first_kind = first_kind && kind_of(e) != kind;
    }
    if (first_object) t.object_sum += penalty;
    if (first_kind) {
      t.kind_sum += penalty;
      ++t.penalised_kinds;
    }
  }
  return t;
}

}  // namespace

double reward_collision(std::span<const Contact> contacts, int target_fruit_index,
                        const RewardParams& p) {
  const CollisionTally t = tally_collisions(contacts, target_fruit_index, p);
  if (p.collision_per_kind) return -t.kind_sum;
  return -(p.collision_sum_over_objects ? t.object_sum : t.largest);  // Eq. 4
}

int collision_count(std::span<const Contact> contacts, int target_fruit_index,
                    const RewardParams& p) {
  const CollisionTally t = tally_collisions(contacts, target_fruit_index, p);
  if (p.collision_per_kind) return t.penalised_kinds;
  return t.largest > 0.0 ? 1 : 0;
}

double success_reward(int picks_before, const RewardParams& p) {
  const double multiple = p.success_reward_grows ? static_cast<double>(picks_before + 1) : 1.0;
  return p.success_reward * multiple;  // R_i of Eq. 5
}

double home_distance_reward(double home_to_next_target_m, const RewardParams& p) {
  if (!p.home_distance_penalty) return 0.0;
  const double scaled = p.home_distance_weight * home_to_next_target_m;
  return -scaled * scaled;
}

double touch_pick_reward(int picks_before, const RewardParams& p) {
  if (!p.touch_picks_ripe) return 0.0;
  if (!p.touch_pick_bonus_sum) return p.touch_pick_bonus / static_cast<double>(picks_before + 1);
  double sum = 0.0;
  for (int i = 0; i <= picks_before; ++i) sum += p.touch_pick_bonus / static_cast<double>(i + 1);
  return sum;
}

double failed_grasp_reward(int picked, const RewardParams& p) {
  if (!p.failed_grasp_penalty_scaled) return -p.failed_grasp_penalty;
  const double n = static_cast<double>(picked + 1);
  return -p.failed_grasp_penalty / (n * n * n);
}

RewardFactors& RewardFactors::operator+=(const RewardFactors& o) {
  distance_steps += o.distance_steps;
  distance_m += o.distance_m;
  distance_sq_m2 += o.distance_sq_m2;
  below_target_m += o.below_target_m;
  below_target_highest_finger_m += o.below_target_highest_finger_m;
  angle_rad += o.angle_rad;
  angle_sq_rad2 += o.angle_sq_rad2;
  finger_level_steps += o.finger_level_steps;
  finger_level_sq_m2 += o.finger_level_sq_m2;
  steps += o.steps;
  ending_steps += o.ending_steps;
  picks += o.picks;
  pick_ordinals += o.pick_ordinals;
  other_success += o.other_success;
  return *this;
}

double reward_from_factors(const RewardFactors& f, const RewardParams& p) {
  // Eq. 2 summed: sum (d + d_phi)^2 = sum d^2 + 2 d_phi sum d + n d_phi^2.
  const double approach_sq = f.distance_sq_m2 + 2.0 * p.d_phi_m * f.distance_m +
                             static_cast<double>(f.distance_steps) * p.d_phi_m * p.d_phi_m;
  const double below =
      p.height_from_highest_finger ? f.below_target_highest_finger_m : f.below_target_m;
  double attitude = p.delta3 * f.angle_sq_rad2;
  if (p.delta3_on_finger_level)
    attitude = p.theta_error_weight * (p.theta_error_squared ? f.angle_sq_rad2 : f.angle_rad) +
               p.delta3 * f.finger_level_sq_m2;
  const double distance = -p.delta1 * approach_sq - p.delta2 * below - attitude;
  // Eq. 3: every step, or every step that does not end the episode.
  const int penalised = p.truncation_penalty_on_last_step ? f.steps : f.steps - f.ending_steps;
  const double truncation = -p.truncation_penalty * static_cast<double>(penalised);
  // Eq. 5: R_i = success_reward (i + 1), or success_reward.
  const double multiples =
      p.success_reward_grows ? static_cast<double>(f.pick_ordinals) : static_cast<double>(f.picks);
  return distance + truncation + p.success_reward * multiples + f.other_success;
}

}  // namespace fragaria::sim
