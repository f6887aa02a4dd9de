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
  const double below_target = std::max(in.target_z_m - in.end_effector_z_m, 0.0);
  const double theta_sq = in.angle_error_rad * in.angle_error_rad;
  double attitude = p.delta3 * theta_sq;  // Eq. 2
  if (p.delta3_on_finger_level) {
    const double dz = in.finger_height_difference_m;
    attitude = p.delta3 * dz * dz + p.theta_error_weight * theta_sq;
  }
  return -p.delta1 * approach * approach - p.delta2 * below_target - attitude;
}

double reward_truncation(bool episode_ends_this_step, const RewardParams& p) {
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

double reward_collision(std::span<const Contact> contacts, int target_fruit_index,
                        const RewardParams& p) {
  // The object a contact touched, (kind, index); self-collisions as the unordered link pair.
  auto object_of = [](const Contact& c) {
    int object = c.object_index;
    if (c.kind == ContactKind::SelfCollision)
      object = std::min(c.arm_link, c.object_index) * 1000 + std::max(c.arm_link, c.object_index);
    return std::pair<int, int>(static_cast<int>(c.kind), object);
  };
  double largest = 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const bool target_stalk = c.kind == ContactKind::Stalk && target_fruit_index >= 0 &&
                              c.object_index == target_fruit_index;
    const double penalty = collision_penalty(c.kind, target_stalk, p);
    largest = std::max(largest, penalty);
    // An object touched by several links (or listed twice) is paid once. A step has a few
    // contacts, so a scan of the earlier ones is cheaper than a set and allocates nothing.
    const auto object = object_of(c);
    bool first = true;
    for (std::size_t j = 0; j < i && first; ++j) first = object_of(contacts[j]) != object;
    if (first) sum += penalty;
  }
  return -(p.collision_sum_over_objects ? sum : largest);  // Eq. 4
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
  return p.touch_pick_bonus / static_cast<double>(picks_before + 1);
}

}  // namespace fragaria::sim
