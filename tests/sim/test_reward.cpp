// Reward terms (paper Section 2.2) and the angle error (Eq. 1) on hand-computed cases.
#include "sim/reward.h"

#include <gtest/gtest.h>

#include "sim/input/settings.h"

#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

namespace fragaria::sim {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

TEST(AngleError, KnownRotationsAgainstIdentityTarget) {
  // theta_error = pi - 2 arccos|q_P . q_T| with q_T = identity.
  EXPECT_NEAR(angle_error_rad(Eigen::Quaterniond::Identity()), kPi, 1e-12);
  EXPECT_NEAR(angle_error_rad(about({1, 0, 0}, kPi / 2)), kPi / 2, 1e-12);
  EXPECT_NEAR(angle_error_rad(about({1, 0, 0}, kPi)), 0.0, 1e-7);
  EXPECT_NEAR(angle_error_rad(about({0, 0, 1}, kPi)), 0.0, 1e-7);
  // 150 deg about y: |q . 1| = cos 75 deg, theta_P = 150 deg, error 30 deg.
  EXPECT_NEAR(angle_error_rad(about({0, 1, 0}, 5 * kPi / 6)), kPi / 6, 1e-12);
  // Past a half turn the angle comes back: 200 deg is 160 deg the other way, error 20 deg.
  EXPECT_NEAR(angle_error_rad(about({1, 1, 0}, 200 * kPi / 180)), 20 * kPi / 180, 1e-12);
}

TEST(AngleError, SignOfTheQuaternionDoesNotMatter) {
  const Eigen::Quaterniond q = about({0.3, -0.2, 0.9}, 2.2);
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_DOUBLE_EQ(angle_error_rad(q), angle_error_rad(minus_q));
  // |q . 1| = |cos(1.1)|: pi - 2.2
  EXPECT_NEAR(angle_error_rad(q), kPi - 2.2, 1e-12);
}

TEST(AngleError, AgainstAGeneralTarget) {
  // q_P = q_T * half turn about x: theta_P = pi, error 0; q_P = q_T: error pi.
  const Eigen::Quaterniond q_t = about({0, 0, 1}, 0.7);
  EXPECT_NEAR(angle_error_rad(q_t * about({1, 0, 0}, kPi), q_t), 0.0, 1e-7);
  EXPECT_NEAR(angle_error_rad(q_t, q_t), kPi, 1e-7);
  EXPECT_NEAR(quaternion_angle_rad(about({0, 1, 0}, 0.4), about({0, 1, 0}, -0.3)), 0.7, 1e-12);
  // Unnormalised inputs are normalised first.
  const Eigen::Quaterniond scaled(2.0 * about({1, 0, 0}, kPi / 2).coeffs());
  EXPECT_NEAR(angle_error_rad(scaled), kPi / 2, 1e-12);
}

TEST(RewardDistance, PaperTermsByHand) {
  const RewardParams p;  // delta1 100, delta2 150, delta3 20, d_phi 0.3
  DistanceInputs in;
  in.distance_m = 0.1;
  in.target_z_m = 0.30;
  in.end_effector_z_m = 0.25;  // 5 cm below the target
  in.angle_error_rad = 0.2;
  in.finger_height_difference_m = 0.01;  // ignored by the paper's form
  // -100 (0.4)^2 - 150 (0.05) - 20 (0.04) = -16 - 7.5 - 0.8
  EXPECT_NEAR(reward_distance(in, p), -24.3, 1e-9);
  in.end_effector_z_m = 0.4;  // above the target: no height penalty
  EXPECT_NEAR(reward_distance(in, p), -16.8, 1e-9);
}

TEST(RewardDistance, AuthorsLevelGripperVariant) {
  RewardParams p;
  p.delta3_on_finger_level = true;
  DistanceInputs in;
  in.distance_m = 0.0;
  in.target_z_m = 0.3;
  in.end_effector_z_m = 0.3;
  in.angle_error_rad = 0.5;
  in.finger_height_difference_m = 0.05;
  // -100 (0.3)^2 - 0 - 0.01 (0.5)^2 = -9 - 0.0025; the level term apart: -20 (0.05)^2 = -0.05
  EXPECT_NEAR(reward_distance(in, p), -9.0025, 1e-12);
  EXPECT_NEAR(reward_finger_level(0.05, p), -0.05, 1e-12);
  EXPECT_EQ(reward_finger_level(0.05, RewardParams{}), 0.0);  // the paper has no such term
}

// authors-world.md: r = -(10 (d + 0.3))^2 - 150 max(z_target - max(z_f1, z_f2), 0)
// - 0.01 theta_error (not squared).
TEST(RewardDistance, AuthorsFormByHand) {
  const RewardParams p = RewardParams::authors_code();
  DistanceInputs in;
  in.distance_m = 0.05;
  in.target_z_m = 0.30;
  in.end_effector_z_m = 0.25;    // the mean of the fingers: 5 cm below the target ...
  in.highest_finger_z_m = 0.28;  // ... the higher finger only 2 cm
  in.angle_error_rad = 0.4;
  // -(10 x 0.35)^2 - 150 x 0.02 - 0.01 x 0.4 = -12.25 - 3 - 0.004
  EXPECT_NEAR(reward_distance(in, p), -15.254, 1e-12);
  in.highest_finger_z_m = 0.31;  // above the target: no height term
  EXPECT_NEAR(reward_distance(in, p), -12.254, 1e-12);
  // Each switch alone: theta squared again; z_P from the end-effector again.
  RewardParams q = p;
  q.theta_error_squared = true;
  EXPECT_NEAR(reward_distance(in, q), -12.25 - 0.01 * 0.16, 1e-12);
  q = p;
  q.height_from_highest_finger = false;
  EXPECT_NEAR(reward_distance(in, q), -12.254 - 150 * 0.05, 1e-12);
}

TEST(RewardTruncation, MinusTwoUntilTheEpisodeEnds) {
  const RewardParams p;
  EXPECT_EQ(reward_truncation(false, p), -2.0);
  EXPECT_EQ(reward_truncation(true, p), 0.0);
}

// authors-world.md: -2 every step, the last one too.
TEST(RewardTruncation, AuthorsMinusTwoOnEveryStep) {
  RewardParams p;
  p.truncation_penalty_on_last_step = true;
  EXPECT_EQ(reward_truncation(false, p), -2.0);
  EXPECT_EQ(reward_truncation(true, p), -2.0);
}

Contact touch(ContactKind kind, int object, int link = 7) {
  Contact c;
  c.kind = kind;
  c.object_index = object;
  c.arm_link = link;
  return c;
}

TEST(RewardCollision, OneValuePerStepTheMostSevere) {
  const RewardParams p;
  EXPECT_EQ(reward_collision({}, 0, p), 0.0);
  const std::vector<Contact> target_only{touch(ContactKind::TargetFruit, 0),
                                         touch(ContactKind::Stalk, 0)};
  EXPECT_EQ(reward_collision(target_only, 0, p), 0.0);  // the target and its own stalk are free
  const std::vector<Contact> other_stalk{touch(ContactKind::Stalk, 3)};
  EXPECT_EQ(reward_collision(other_stalk, 0, p), -5.0);
  const std::vector<Contact> ripe_and_leaf{touch(ContactKind::OtherRipeFruit, 2),
                                           touch(ContactKind::Leaf, 1)};
  EXPECT_EQ(reward_collision(ripe_and_leaf, 0, p), -25.0);
  const std::vector<Contact> many{touch(ContactKind::Leaf, 1), touch(ContactKind::Ridge, -1),
                                  touch(ContactKind::OtherRipeFruit, 2)};
  EXPECT_EQ(reward_collision(many, 0, p), -100.0);
  EXPECT_EQ(reward_collision(std::vector<Contact>{touch(ContactKind::SelfCollision, 3, 6)}, 0, p),
            -5.0);
  EXPECT_EQ(reward_collision(std::vector<Contact>{touch(ContactKind::Floor, -1)}, 0, p), -100.0);
  EXPECT_EQ(reward_collision(std::vector<Contact>{touch(ContactKind::UnripeFruit, 4)}, 0, p),
            -100.0);
}

TEST(RewardCollision, SumOverDistinctObjects) {
  RewardParams p;
  p.collision_sum_over_objects = true;
  // Two leaves (5 + 5), the same ripe fruit by two links (25 once), the ridge (100),
  // self-collision 3-6 reported from both sides (5 once).
  const std::vector<Contact> contacts{touch(ContactKind::Leaf, 0),
                                      touch(ContactKind::Leaf, 1),
                                      touch(ContactKind::OtherRipeFruit, 2, 7),
                                      touch(ContactKind::OtherRipeFruit, 2, 8),
                                      touch(ContactKind::Ridge, -1),
                                      touch(ContactKind::SelfCollision, 6, 3),
                                      touch(ContactKind::SelfCollision, 3, 6),
                                      touch(ContactKind::TargetFruit, 0)};
  EXPECT_EQ(reward_collision(contacts, 0, p), -140.0);
}

// authors-world.md: -100 for each unripe plant, the floor and the ridge, -5 for the leaves
// all together, -5 for a self collision; the counter adds one per penalised kind.
TEST(RewardCollision, AuthorsOnePenaltyPerKind) {
  RewardParams p;
  p.collision_per_kind = true;
  const std::vector<Contact> contacts{touch(ContactKind::Leaf, 0),
                                      touch(ContactKind::Leaf, 1),
                                      touch(ContactKind::UnripeFruit, 4, 7),
                                      touch(ContactKind::UnripeFruit, 4, 8),
                                      touch(ContactKind::UnripeFruit, 5, 8),
                                      touch(ContactKind::Floor, -1),
                                      touch(ContactKind::Ridge, -1),
                                      touch(ContactKind::SelfCollision, 6, 3),
                                      touch(ContactKind::TargetFruit, 0),
                                      touch(ContactKind::Stalk, 0)};
  // 5 (the leaves once) + 100 + 100 (two unripe plants) + 100 (floor) + 100 (ridge) + 5 (self)
  EXPECT_EQ(reward_collision(contacts, 0, p), -410.0);
  EXPECT_EQ(collision_count(contacts, 0, p), 6);
  // Another ripe plant is a kind of its own (the touch pick's -25).
  const std::vector<Contact> ripe{touch(ContactKind::OtherRipeFruit, 2),
                                  touch(ContactKind::OtherRipeFruit, 3)};
  EXPECT_EQ(reward_collision(ripe, 0, p), -25.0);
  EXPECT_EQ(collision_count(ripe, 0, p), 1);
  // The target and its own stalk are free and not counted.
  const std::vector<Contact> free{touch(ContactKind::TargetFruit, 0), touch(ContactKind::Stalk, 0)};
  EXPECT_EQ(collision_count(free, 0, p), 0);
  // The paper's counter: one per step with any penalised contact.
  const RewardParams paper;
  EXPECT_EQ(collision_count(contacts, 0, paper), 1);
  EXPECT_EQ(collision_count(free, 0, paper), 0);
}

TEST(RewardSuccess, GrowingAndConstantSchemes) {
  RewardParams p;
  EXPECT_EQ(success_reward(0, p), 500.0);
  EXPECT_EQ(success_reward(3, p), 2000.0);  // the fourth pick: 500 x 4
  p.success_reward_grows = false;
  p.success_reward = 300.0;
  EXPECT_EQ(success_reward(3, p), 300.0);
}

TEST(RewardSuccess, AuthorsHomeDistanceAndTouchBonus) {
  RewardParams p;
  EXPECT_EQ(home_distance_reward(0.2, p), 0.0);
  EXPECT_EQ(touch_pick_reward(1, p), 0.0);
  p = RewardParams::authors_code();
  EXPECT_NEAR(home_distance_reward(0.2, p), -4.0, 1e-12);  // -(10 x 0.2)^2
  // authors-world.md: +100/(i + 1) for each fruit picked so far, the touched one included.
  EXPECT_NEAR(touch_pick_reward(0, p), 100.0, 1e-12);
  EXPECT_NEAR(touch_pick_reward(1, p), 150.0, 1e-12);
  EXPECT_NEAR(touch_pick_reward(3, p), 100.0 + 50.0 + 100.0 / 3 + 25.0, 1e-12);
  p.touch_pick_bonus_sum = false;  // the touched one's term alone
  EXPECT_NEAR(touch_pick_reward(3, p), 25.0, 1e-12);
}

// authors-world.md: a failed grasp pays -2 / (picked + 1)^3.
TEST(RewardSuccess, FailedGraspPenalty) {
  RewardParams p;
  EXPECT_EQ(failed_grasp_reward(0, p), -2.0);
  EXPECT_EQ(failed_grasp_reward(3, p), -2.0);
  p.failed_grasp_penalty_scaled = true;
  EXPECT_EQ(failed_grasp_reward(0, p), -2.0);
  EXPECT_EQ(failed_grasp_reward(1, p), -0.25);
  EXPECT_EQ(failed_grasp_reward(3, p), -2.0 / 64.0);
}

TEST(RewardTerms, TotalIsTheSum) {
  RewardTerms t{-1.5, -2.0, -25.0, 500.0};
  EXPECT_DOUBLE_EQ(t.total(), 471.5);
}

// The declarations (sim/input/setting.h) bind every field once, with defaults inside their ranges.
TEST(TaskParams, EverySettingIsDeclaredWithItsDefaultInRange) {
  RewardParams r;
  GraspParams g;
  input::Settings s;
  s.section(kRewardSection, r);
  s.section(kGraspSection, g);
  EXPECT_EQ(s.keys().size(), 30u + 8u);
  EXPECT_TRUE(s.problems().empty());
  // Writing through the settings changes the struct; reading gives the shortest form.
  s.set("reward.delta1", "42", "test");
  EXPECT_EQ(r.delta1, 42.0);
  EXPECT_EQ(s.get("grasp.grasp_radius_m"), "0.08");
  EXPECT_EQ(s.info("reward.theta_error_weight").applies_if, "reward.delta3_on_finger_level");
  EXPECT_EQ(s.info("grasp.grasp_radius_m").unit, "m");
  EXPECT_TRUE(s.info("grasp.grasp_radius_m").live);
  // A value outside the declared range is refused and the old one kept.
  EXPECT_THROW(s.set("reward.delta1", "-5", "test"), input::SettingError);
  EXPECT_EQ(r.delta1, 42.0);
  // The closing's physics does not apply to the instant grasp.
  EXPECT_EQ(s.info("grasp.finger_force_n").applies_if, "grasp.instant");
  EXPECT_FALSE(s.info("grasp.finger_force_n").applies_if_value);
  // One collision rule at a time: the struct's own rule, named in its section.
  s.set("reward.collision_per_kind", "true", "test");
  try {
    s.set("reward.collision_sum_over_objects", "true", "--set");
    ADD_FAILURE() << "both collision rules accepted";
  } catch (const input::SettingError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set: reward.collision_sum_over_objects = true: expected collision_per_kind and "
              "collision_sum_over_objects not both true (one collision rule at a time)");
  }
  EXPECT_FALSE(r.collision_sum_over_objects);
}

// Two steps with a target and one ending step; sums: d 0.1 and 0.2, theta^2 0.13, two picks
// (the first and the second: ordinals 1 + 2), -4 of other success terms.
RewardFactors two_picks() {
  RewardFactors f;
  f.distance_steps = 2;
  f.distance_m = 0.3;
  f.distance_sq_m2 = 0.05;
  f.below_target_m = 0.02;
  f.below_target_highest_finger_m = 0.01;
  f.angle_rad = 0.5;
  f.angle_sq_rad2 = 0.13;
  f.finger_level_steps = 2;
  f.finger_level_sq_m2 = 0.0004;
  f.steps = 3;
  f.ending_steps = 1;
  f.picks = 2;
  f.pick_ordinals = 3;
  f.other_success = -4;
  return f;
}

TEST(RewardFactors, ThePapersWeightsByHand) {
  // r_dis: -100 (0.05 + 2 0.3 0.3 + 2 0.09) - 150 0.02 - 20 0.13 = -41 - 3 - 2.6;
  // r_tru: -2 on the two steps that do not end; r_suc: 500 (1 + 2) - 4.
  EXPECT_NEAR(reward_from_factors(two_picks(), RewardParams{}), -46.6 - 4 + 1496, 1e-12);
  RewardParams p;
  p.delta1 = 80;
  p.d_phi_m = 0.2;  // -80 (0.05 + 0.12 + 0.08) = -20
  EXPECT_NEAR(reward_from_factors(two_picks(), p), -20 - 3 - 2.6 - 4 + 1496, 1e-12);
}

TEST(RewardFactors, TheAuthorsSwitchesByHand) {
  RewardParams p;
  p.delta3_on_finger_level = true;   // -(0.01 0.5 + 20 0.0004)
  p.theta_error_squared = false;
  p.height_from_highest_finger = true;  // -150 0.01
  p.truncation_penalty_on_last_step = true;  // -2 on all three steps
  p.success_reward_grows = false;  // 500 a pick
  EXPECT_NEAR(reward_from_factors(two_picks(), p), -41 - 1.5 - 0.013 - 6 + 996, 1e-12);
}

TEST(RewardFactors, SumsAddUp) {
  RewardFactors a = two_picks();
  a += two_picks();
  EXPECT_EQ(a.steps, 6);
  EXPECT_EQ(a.pick_ordinals, 6);
  EXPECT_DOUBLE_EQ(a.distance_sq_m2, 0.1);
  EXPECT_DOUBLE_EQ(a.other_success, -8);
}

}  // namespace
}  // namespace fragaria::sim
