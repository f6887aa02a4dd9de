// PickingEnv: observation, action clipping, target choice, the grasp and pick logic,
// reward terms on constructed situations, truncation, live parameters, determinism
// (repeat and history-free reset) and no allocation in a plain step.
#include "sim/picking_env.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <string>

#include "sim/scene_file.h"

// Counting allocations made while `g_count_allocations` is set.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  if (g_count_allocations) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace fragaria::sim {
namespace {

const std::string kFour = std::string(FRAGARIA_SOURCE_DIR) + "/scenes/four.toml";

// The home TCP of the arm on its pedestal (franka-panda.md: (0.5376, 0, 0.2269) + 0.2 m).
const Eigen::Vector3d kHomeTcp(0.5376, 0.0, 0.4269);

// No ridge, no leaves, no randomisation; fruit as given.
SceneSpec constructed(std::vector<FruitSpec> fruits, std::vector<LeafSpec> leaves = {}) {
  SceneSpec spec;
  spec.source_path = std::string(FRAGARIA_SOURCE_DIR) + "/scenes/unit-test.toml";
  spec.ridge.enabled = false;
  spec.randomisation.fruit_offset_m.setZero();
  spec.fruits = std::move(fruits);
  spec.leaves = std::move(leaves);
  return spec;
}

FruitSpec fruit_at(const Eigen::Vector3d& p, bool ripe = true, double stalk = 0.02) {
  FruitSpec f;
  f.position_m = p;
  f.ripe = ripe;
  f.stalk_length_m = stalk;
  return f;
}

const std::vector<float> kZero(7, 0.0f);

TEST(PickingEnv, SizesObservationAndNearestTarget) {
  PickingEnv env(load_scene(kFour), EnvParams{});
  EXPECT_EQ(env.observation_size(), 10);
  EXPECT_EQ(env.action_size(), 7);
  EXPECT_EQ(env.target_count(), 4);
  const auto& obs = env.reset(7);
  ASSERT_EQ(obs.size(), 10u);
  const double home[7] = {0, 0, 0, -2.546, 0, 3.0, 0.75};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(obs[i], home[i], 1e-6);
  // The target is the ripe fruit nearest the end-effector, worked out here by hand.
  const auto& fruits = env.episode_scene().fruits;
  int nearest = -1;
  double best = 1e9;
  for (int i = 0; i < static_cast<int>(fruits.size()); ++i) {
    if (!fruits[i].ripe) continue;
    const double d = (fruits[i].position_m - kHomeTcp).norm();
    if (d < best) best = d, nearest = i;
  }
  EXPECT_EQ(env.last_step().target_index, nearest);
  for (int k = 0; k < 3; ++k)
    EXPECT_FLOAT_EQ(obs[7 + k], static_cast<float>(fruits[nearest].position_m[k]));
  // Randomisation moved the fruit off the file's layout.
  EXPECT_NE(fruits[0].position_m, env.scene().fruits[0].position_m);
}

TEST(PickingEnv, ActionsAreClippedAndAddedToTheCurrentAngles) {
  EnvParams params;
  params.action_limit_rad = 0.2;
  PickingEnv env(constructed({fruit_at({0.6, 0.3, 0.3})}), params);
  env.reset(1);
  const double q1 = env.world().arm_joint_positions()[0];
  const double q4 = env.world().arm_joint_positions()[3];
  std::vector<float> action(7, 0.0f);
  action[0] = 5.0f;  // clipped to +0.2
  action[3] = 1.0f;  // +0.2 would pass joint 4's upper limit 0? no: -2.546 + 0.2 is fine
  env.step(action);
  EXPECT_NEAR(env.world().arm_targets()[0], q1 + 0.2, 1e-12);
  EXPECT_NEAR(env.world().arm_targets()[3], q4 + 0.2, 1e-12);
  // NaN is treated as no increment.
  action.assign(7, std::nanf(""));
  const double now = env.world().arm_joint_positions()[1];
  env.step(action);
  EXPECT_NEAR(env.world().arm_targets()[1], now, 1e-12);
}

TEST(PickingEnv, DistanceRewardOnAConstructedSituation) {
  // One ripe fruit 0.2 m below the home TCP: d_t = 0.2, the end-effector above it.
  PickingEnv env(constructed({fruit_at(kHomeTcp - Eigen::Vector3d(0, 0, 0.2))}), EnvParams{});
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_NEAR(r.distance_m, 0.2, 2e-3);
  // Eq. 2: -100 (0.2 + 0.3)^2 - 150 * 0 - 20 theta^2, theta ~ 0.008 at home.
  EXPECT_NEAR(r.terms.distance, -25.0, 0.25);
  const double expected =
      -100.0 * std::pow(r.distance_m + 0.3, 2) - 20.0 * r.angle_error_rad * r.angle_error_rad;
  EXPECT_NEAR(r.terms.distance, expected, 1e-9);
  EXPECT_LT(r.angle_error_rad, 0.02);
  EXPECT_DOUBLE_EQ(r.terms.truncation, -2.0);
  EXPECT_DOUBLE_EQ(r.terms.collision, 0.0);
  EXPECT_DOUBLE_EQ(r.terms.success, 0.0);
  EXPECT_DOUBLE_EQ(r.reward, r.terms.distance - 2.0);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.step_index, 1);

  // The fruit above the end-effector: the height term max(z_T - z_P, 0) counts.
  PickingEnv above(constructed({fruit_at(kHomeTcp + Eigen::Vector3d(0.0, 0.25, 0.1))}),
                   EnvParams{});
  above.reset(0);
  const StepResult& a = above.step(kZero);
  EXPECT_NEAR(a.terms.distance,
              -100.0 * std::pow(a.distance_m + 0.3, 2) -
                  150.0 * (a.target_m.z() - a.end_effector_m.z()) -
                  20.0 * a.angle_error_rad * a.angle_error_rad,
              1e-9);
  EXPECT_NEAR(a.target_m.z() - a.end_effector_m.z(), 0.1, 3e-3);
}

TEST(PickingEnv, CollisionRewardTakesTheWorstTouch) {
  // A leaf across the jaws through both pads (leaves do not stop the arm) and, in a
  // second scene, an unripe fruit pressed into a pad as well.
  LeafSpec leaf;
  leaf.position_m = kHomeTcp;
  leaf.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.5707963, Eigen::Vector3d::UnitZ()));
  leaf.length_m = 0.14;  // along world y at home, where the jaws open
  const FruitSpec far_target = fruit_at({0.6, -0.3, 0.3});
  {
    PickingEnv env(constructed({far_target}, {leaf}), EnvParams{});
    env.reset(0);
    const StepResult& r = env.step(kZero);
    bool leaf_seen = false;
    for (const auto& c : r.contacts) leaf_seen |= c.kind == ContactKind::Leaf;
    EXPECT_TRUE(leaf_seen);
    EXPECT_DOUBLE_EQ(r.terms.collision, -5.0);
  }
  {
    // Pads at |y| 0.041..0.053 from the TCP; a 3 cm fruit centred 6 cm out overlaps one.
    const FruitSpec unripe = fruit_at(kHomeTcp + Eigen::Vector3d(0, 0.06, 0), false);
    PickingEnv env(constructed({far_target, unripe}, {leaf}), EnvParams{});
    env.reset(0);
    const StepResult& r = env.step(kZero);
    bool unripe_seen = false, leaf_seen = false;
    for (const auto& c : r.contacts) {
      unripe_seen |= c.kind == ContactKind::UnripeFruit && c.object_index == 1;
      leaf_seen |= c.kind == ContactKind::Leaf;
    }
    ASSERT_TRUE(unripe_seen);
    EXPECT_TRUE(leaf_seen);
    EXPECT_DOUBLE_EQ(r.terms.collision, -100.0);  // the worst of -5 and -100
  }
}

TEST(PickingEnv, GraspInTheJudgmentAreaPicksAndSendsHome) {
  // The target hangs between the open fingers at home; a second one waits elsewhere.
  const FruitSpec between = fruit_at(kHomeTcp);
  const FruitSpec other = fruit_at({0.6, -0.25, 0.3});
  PickingEnv env(constructed({between, other}), EnvParams{});
  env.reset(0);
  ASSERT_EQ(env.last_step().target_index, 0);
  const StepResult& r = env.step(kZero);
  EXPECT_TRUE(r.grasp_attempted);
  EXPECT_EQ(r.picks, 1);
  ASSERT_EQ(r.pick_angle_errors_rad.size(), 1u);
  EXPECT_LT(r.pick_angle_errors_rad[0], 0.02);
  EXPECT_EQ(r.picked_fruits[0], 0);
  EXPECT_DOUBLE_EQ(r.terms.success, 500.0);  // R_0 = 500 x 1
  EXPECT_FALSE(env.world().fruit_present(0));
  EXPECT_EQ(r.target_index, 1);  // re-chosen after the pick
  EXPECT_FALSE(r.terminated);
  // Back home with open fingers.
  EXPECT_LT((env.world().end_effector_position() - kHomeTcp).norm(), 2e-3);
  EXPECT_NEAR(env.world().finger_opening_m(), 0.04, 1e-9);
  EXPECT_FLOAT_EQ(r.observation[7], 0.6f);
}

TEST(PickingEnv, PickingTheLastTargetEndsTheEpisodeWithSuccess) {
  PickingEnv env(constructed({fruit_at(kHomeTcp)}), EnvParams{});
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(r.final_grasp_correct);
  EXPECT_DOUBLE_EQ(r.terms.truncation, 0.0);  // the ending step pays no r_tru
  EXPECT_TRUE(env.episode_over());
}

TEST(PickingEnv, AClosingThatHoldsNothingFails) {
  // A grasp radius so large that the jaws close 0.2 m from the fruit (no reach-in).
  EnvParams params;
  params.grasp.grasp_radius_m = 0.3;
  params.reach_in_duration_s = 0.0;
  PickingEnv env(constructed({fruit_at(kHomeTcp - Eigen::Vector3d(0, 0, 0.2))}), params);
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_TRUE(r.grasp_attempted);
  EXPECT_TRUE(r.failed_grasp);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.final_grasp_correct);
  EXPECT_DOUBLE_EQ(r.terms.success, -2.0);  // the small failed-grasp penalty
  EXPECT_EQ(r.picks, 0);
}

TEST(PickingEnv, AngleLimitGatesTheGrasp) {
  EnvParams params;
  params.grasp.angle_error_limit_rad = 0.001;  // home is ~0.008 off
  PickingEnv env(constructed({fruit_at(kHomeTcp)}), params);
  env.reset(0);
  EXPECT_FALSE(env.step(kZero).grasp_attempted);
  // Live: relax the limit; the next step grasps.
  GraspParams relaxed = params.grasp;
  relaxed.angle_error_limit_rad = 0.5;
  env.set_grasp_params(relaxed);
  EXPECT_EQ(env.step(kZero).picks, 1);
  relaxed.grasp_radius_m = -1.0;
  EXPECT_THROW(env.set_grasp_params(relaxed), std::invalid_argument);
}

TEST(PickingEnv, TruncationAtFiveHundredSteps) {
  PickingEnv env(constructed({fruit_at({0.6, -0.3, 0.3})}), EnvParams{});
  env.reset(0);
  const StepResult* r = nullptr;
  for (int i = 1; i < 500; ++i) {
    r = &env.step(kZero);
    ASSERT_FALSE(r->truncated) << i;
    ASSERT_DOUBLE_EQ(r->terms.truncation, -2.0);
  }
  r = &env.step(kZero);
  EXPECT_EQ(r->step_index, 500);
  EXPECT_TRUE(r->truncated);
  EXPECT_FALSE(r->terminated);
  EXPECT_DOUBLE_EQ(r->terms.truncation, 0.0);
  EXPECT_FALSE(r->final_grasp_correct);
}

TEST(PickingEnv, LiveRewardParamsApplyFromTheNextStep) {
  PickingEnv env(constructed({fruit_at(kHomeTcp - Eigen::Vector3d(0, 0, 0.2))}), EnvParams{});
  env.reset(0);
  EXPECT_LT(env.step(kZero).terms.distance, -20.0);
  RewardParams p;
  p.delta1 = 0.0;
  p.truncation_penalty = 3.0;
  env.set_reward_params(p);
  const StepResult& r = env.step(kZero);
  EXPECT_GT(r.terms.distance, -0.01);  // only the small angle term is left
  EXPECT_DOUBLE_EQ(r.terms.truncation, -3.0);
  p.d_phi_m = -1.0;
  EXPECT_THROW(env.set_reward_params(p), std::invalid_argument);
  EnvParams bad;
  bad.max_steps = 0;
  EXPECT_THROW(PickingEnv(load_scene(kFour), bad), std::invalid_argument);
}

// Runs an episode's first `steps` steps with seeded random actions; returns every
// observation value and reward, in order.
std::vector<double> trace(PickingEnv& env, std::uint64_t seed, int steps) {
  std::vector<double> out;
  std::mt19937_64 rng(seed * 7919 + 1);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  const auto& obs = env.reset(seed);
  out.insert(out.end(), obs.begin(), obs.end());
  std::vector<float> action(7);
  for (int i = 0; i < steps; ++i) {
    for (auto& a : action) a = u(rng);
    const StepResult& r = env.step(action);
    out.insert(out.end(), r.observation.begin(), r.observation.end());
    out.push_back(r.reward);
    out.push_back(r.terms.distance);
    out.push_back(r.terms.collision);
    if (r.terminated || r.truncated) break;
  }
  return out;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(PickingEnv, DeterministicAndResetDoesNotDependOnHistory) {
  const SceneSpec spec = load_scene(kFour);
  PickingEnv fresh(spec, EnvParams{});
  const auto first = trace(fresh, 3, 120);
  PickingEnv again(spec, EnvParams{});
  EXPECT_TRUE(bitwise_equal(first, trace(again, 3, 120)));
  // An env that ran other episodes first.
  PickingEnv used(spec, EnvParams{});
  trace(used, 11, 80);
  trace(used, 5, 150);
  EXPECT_TRUE(bitwise_equal(first, trace(used, 3, 120)));
  // A different seed gives a different episode.
  EXPECT_FALSE(bitwise_equal(first, trace(used, 4, 120)));
}

// What the weighted terms multiply, summed over an episode of random actions, gives back
// the episode's r_dis + r_tru + r_suc under the paper's weights and under the authors'.
TEST(PickingEnv, RewardFactorsGiveBackTheWeightedTerms) {
  const SceneSpec spec = load_scene(kFour);
  for (const RewardParams& rp : {RewardParams{}, RewardParams::authors_code()}) {
    EnvParams params;
    params.reward = rp;
    params.max_steps = 80;
    PickingEnv env(spec, params);
    env.reset(7);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    std::vector<float> a(7);
    RewardFactors sum;
    double weighted = 0;
    int steps = 0;
    while (true) {
      for (float& x : a) x = u(rng);
      const StepResult& r = env.step(a);
      sum += r.factors;
      weighted += r.terms.distance + r.terms.truncation + r.terms.success;
      ++steps;
      if (r.terminated || r.truncated) break;
    }
    EXPECT_EQ(sum.steps, steps);
    EXPECT_EQ(sum.ending_steps, 1);
    EXPECT_GT(sum.distance_sq_m2, 0.0);
    EXPECT_NEAR(reward_from_factors(sum, rp), weighted, 1e-9 * std::abs(weighted));
  }
}

TEST(PickingEnv, PlainStepsDoNotAllocate) {
  PickingEnv env(constructed({fruit_at({0.6, -0.3, 0.3})}), EnvParams{});
  env.reset(0);
  env.step(kZero);
  std::vector<float> action(7, 0.01f);
  g_allocations = 0;
  g_count_allocations = true;
  for (int i = 0; i < 50; ++i) {
    action[0] = (i % 2 ? 0.02f : -0.02f);
    env.step(action);
  }
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(PickingEnv, StepsWithContactsDoNotAllocate) {
  // A leaf across the jaws at home (as above) and an unripe fruit pressed into a pad: every
  // step has contacts, with two links on the leaf, summed over distinct objects.
  LeafSpec leaf;
  leaf.position_m = kHomeTcp;
  leaf.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.5707963, Eigen::Vector3d::UnitZ()));
  leaf.length_m = 0.14;
  const FruitSpec unripe = fruit_at(kHomeTcp + Eigen::Vector3d(0, 0.06, 0), false);
  EnvParams params;
  params.reward.collision_sum_over_objects = true;
  PickingEnv env(constructed({fruit_at({0.6, -0.3, 0.3}), unripe}, {leaf}), params);
  env.reset(0);
  env.step(kZero);
  int steps_with_contacts = 0;
  g_allocations = 0;
  g_count_allocations = true;
  for (int i = 0; i < 20; ++i) steps_with_contacts += env.step(kZero).contacts.empty() ? 0 : 1;
  g_count_allocations = false;
  EXPECT_EQ(steps_with_contacts, 20);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace fragaria::sim
