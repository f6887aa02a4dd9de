// The authors' world: the preset (scenes/configs/authors.toml with scenes/authors-four.toml
// and scenes/authors-eight.toml) against shared/facts/authors-world.md, one test per fact,
// each on a constructed situation with the value worked out here by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "rl/experiment/experiment_config.h"
#include "sim/picking_env.h"
#include "sim/scene_file.h"
#include "sim/scene_random.h"

namespace fragaria::sim {
namespace {

const std::string kSource = FRAGARIA_SOURCE_DIR;
const std::string kFour = kSource + "/scenes/authors-four.toml";
const std::string kEight = kSource + "/scenes/authors-eight.toml";
const std::vector<float> kZero(7, 0.0f);

// The preset's [env], [reward] and [grasp], read as `fragaria train --config` reads them.
EnvParams preset() {
  rl::BoundConfig b;
  b.settings.load_toml_file(kSource + "/scenes/configs/authors.toml");
  return b.config.env;
}

// The fruit's box centre from the branch point, and the branch's span (authors-world.md).
const Eigen::Vector3d kFruitFromBranch(-0.126, 0.011, -0.196);

// The authors' scene with nothing random: the plants stay where they are put.
SceneSpec still(SceneSpec spec) {
  spec.randomisation.layout_per_run = false;
  spec.randomisation.fruit_offset_m.setZero();
  return spec;
}

// Moves plant i so that its target point (branch point) is at p.
void put_plant(SceneSpec& spec, int i, const Eigen::Vector3d& p) {
  FruitSpec& f = spec.fruits[i];
  f.position_m = p - f.orientation * f.target_offset_m;
}

// The two finger points of the arm at home (the world as built, before any step).
struct Fingers {
  Eigen::Vector3d left, right;
  Eigen::Vector3d mid() const { return 0.5 * (left + right); }
  // Unit vector from the left finger to the right one.
  Eigen::Vector3d axis() const { return (right - left).normalized(); }
};
Fingers home_fingers(const SceneSpec& spec) {
  const World w(spec);
  return {w.left_finger_point(), w.right_finger_point()};
}

double mean_distance(const Fingers& f, const Eigen::Vector3d& t) {
  return 0.5 * ((f.left - t).norm() + (f.right - t).norm());
}

// authors-world.md's per-step terms before any pick or contact, from the state by hand:
// -(10 (d + 0.3))^2 - 150 max(z_t - max(z_f1, z_f2), 0) - 0.01 theta - 2 - 20 dz^2.
double base_reward(const World& w, const Eigen::Vector3d& target, bool level = true) {
  const Fingers f{w.left_finger_point(), w.right_finger_point()};
  const double d = mean_distance(f, target);
  const double below = std::max(target.z() - std::max(f.left.z(), f.right.z()), 0.0);
  const Eigen::Quaterniond q = w.finger_orientation();
  const double theta = std::numbers::pi - 2.0 * std::acos(std::min(1.0, std::abs(q.w())));
  const double dz = f.left.z() - f.right.z();
  return -std::pow(10.0 * (d + 0.3), 2) - 150.0 * below - 0.01 * theta - 2.0 -
         (level ? 20.0 * dz * dz : 0.0);
}

// ---- Scene and episode ---------------------------------------------------------------

TEST(AuthorsWorld, SceneHoldsTheirBodies) {
  const SceneSpec s = load_scene(kFour);
  EXPECT_TRUE(s.floor.enabled);
  EXPECT_EQ(s.floor.height_m, 0.0);
  EXPECT_TRUE(s.ridge.enabled);
  ASSERT_EQ(s.leaves.size(), 4u);
  const Eigen::Vector3d leaves[4] = {{0.6, 0.3, 0.3}, {0.7, 0.3, 0.25}, {0.7, 0.2, 0.25},
                                     {0.6, 0.3, 0.3}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.leaves[i].position_m, leaves[i]) << i;
    EXPECT_TRUE(s.leaves[i].rigid);
  }
  EXPECT_EQ(s.leaves[0].position_m, s.leaves[3].position_m);  // the first and fourth coincide
  // The fixed box under the robot: its body at (-0.05, 0, 0), 0.4 x 0.3 x 0.6, centred
  // 0.1 below that: its top is the base's height.
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(s.boxes[0].position_m, Eigen::Vector3d(-0.05, 0.0, -0.1));
  EXPECT_EQ(s.boxes[0].size_m, Eigen::Vector3d(0.4, 0.3, 0.6));
  EXPECT_NEAR(s.boxes[0].position_m.z() + 0.5 * s.boxes[0].size_m.z(), 0.2, 1e-12);
  EXPECT_EQ(s.robot.base_position_m, Eigen::Vector3d(0.0, 0.0, 0.2));
  const std::vector<double> home{0, 0, 0, -2.546, 0, 3.0, 0.75};
  EXPECT_EQ(s.robot.home_joints, home);
  EXPECT_EQ(s.robot.home_finger_opening_m, 0.04);
  // Two unripe plants at (0.6, 0.4, 0.3) and (0.6, 0.0, 0.3), the second pitched 0.3 rad
  // about y; four ripe plants.
  ASSERT_EQ(s.fruits.size(), 6u);
  EXPECT_EQ(s.ripe_count(), 4);
  EXPECT_FALSE(s.fruits[4].ripe);
  EXPECT_FALSE(s.fruits[5].ripe);
  EXPECT_LT((s.fruits[4].target_point_m() - Eigen::Vector3d(0.6, 0.4, 0.3)).norm(), 1e-6);
  EXPECT_LT((s.fruits[5].target_point_m() - Eigen::Vector3d(0.6, 0.0, 0.3)).norm(), 1e-6);
  const Eigen::AngleAxisd pitch(s.fruits[5].orientation);
  EXPECT_NEAR(pitch.angle(), 0.3, 1e-6);
  EXPECT_LT((pitch.axis() - Eigen::Vector3d::UnitY()).norm(), 1e-6);
  EXPECT_TRUE(s.fruits[4].orientation.isApprox(Eigen::Quaterniond::Identity()));
  // PyBullet's panda: no self collision; fingers measured at their centres of mass.
  EXPECT_FALSE(s.robot.self_collision);
  EXPECT_EQ(s.robot.finger_point_m, Eigen::Vector3d(0.0, 0.01, -0.025));
  // The complex scene: eight ripe plants, the rest alike.
  const SceneSpec e = load_scene(kEight);
  EXPECT_EQ(e.ripe_count(), 8);
  EXPECT_EQ(e.fruits.size(), 10u);
  EXPECT_EQ(e.leaves.size(), 4u);
  // Both pass the scene check (their files, meshes and placements).
  EXPECT_TRUE(scene_file_problems(kFour).empty());
  EXPECT_TRUE(scene_file_problems(kEight).empty());
}

// The plant body's origin is the branch point (the target); the fruit's box centre is at
// (-0.126, 0.011, -0.196) from it, about 0.145 x 0.136 x 0.147; the branch spans x
// -0.10..0.42 and z -0.16..0.12 around it.
TEST(AuthorsWorld, PlantGeometryAroundTheBranchPoint) {
  const SceneSpec s = still(load_scene(kFour));
  const World w(s);
  for (std::size_t i = 0; i < s.fruits.size(); ++i) {
    const FruitSpec& f = s.fruits[i];
    const Eigen::Vector3d from_branch = f.orientation.conjugate() * (f.position_m - f.target_point_m());
    EXPECT_LT((from_branch - kFruitFromBranch).norm(), 1e-6) << i;
    EXPECT_LT((w.fruit_target_point(static_cast<int>(i)) - f.target_point_m()).norm(), 1e-6);
    // The branch, in the plant's frame around the branch point, as far as its surface.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const auto& p : f.stalk_path_m) {
      const Eigen::Vector3d q = p - f.target_offset_m;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    EXPECT_NEAR(lo.x(), -0.10, 1e-9);
    EXPECT_NEAR(hi.x(), 0.42, 1e-9);
    EXPECT_NEAR(lo.z(), -0.16, 1e-9);
    EXPECT_NEAR(hi.z(), 0.12, 1e-9);
  }
  // The fruit as drawn: its bounds are about 0.145 x 0.136 x 0.147 m.
  for (const auto& v : w.visuals()) {
    if (v.material != Material::RipeFruit) continue;
    const Eigen::AlignedBox3f b = [&] {
      Eigen::AlignedBox3f box;
      for (const auto& p : v.mesh->vertices) box.extend(p);
      return box;
    }();
    const Eigen::Vector3f size = b.sizes();
    EXPECT_NEAR(size.x(), 0.1405, 0.006);
    EXPECT_NEAR(size.y(), 0.1405, 0.006);
    EXPECT_NEAR(size.z(), 0.147, 0.002);
    break;
  }
}

// Ripe plants: y drawn once per run from U(-0.25, 0.25), x = 0.6, z = 0.3, sorted by
// distance from the origin; the i-th target is the plant at the i-th nearest place.
TEST(AuthorsWorld, LayoutDrawnOncePerRunAndSorted) {
  const SceneSpec s = load_scene(kFour);
  const EnvParams p = preset();
  PickingEnv a(s, p, 3), b(s, p, 3), c(s, p, 4);
  std::vector<double> norms;
  for (const FruitSpec& f : a.scene().fruits) {
    if (!f.ripe) continue;
    const Eigen::Vector3d t = f.target_point_m();
    EXPECT_NEAR(t.x(), 0.6, 1e-12);
    EXPECT_NEAR(t.z(), 0.3, 1e-12);
    EXPECT_GE(t.y(), -0.25);
    EXPECT_LE(t.y(), 0.25);
    norms.push_back(t.norm());
  }
  ASSERT_EQ(norms.size(), 4u);
  EXPECT_TRUE(std::is_sorted(norms.begin(), norms.end()));
  EXPECT_TRUE(scene_specs_equal(a.scene(), b.scene()));   // the same run seed, the same layout
  EXPECT_FALSE(scene_specs_equal(a.scene(), c.scene()));  // another run, another layout
  // The layout stands for the whole run: every reset moves the plants around it.
  for (std::uint64_t r = 0; r < 20; ++r) {
    a.reset(r);
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector3d moved =
          a.episode_scene().fruits[i].target_point_m() - a.scene().fruits[i].target_point_m();
      EXPECT_LE(moved.cwiseAbs().maxCoeff(), 0.05 + 1e-12);
    }
  }
  // The draws are not kept apart: over 40 runs some two plants come closer in y than a
  // fruit is wide (0.14 m); with 4 uniform draws in 0.5 m that is almost every run.
  int crowded = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const SceneSpec l = draw_layout(s, seed);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < i; ++j)
        crowded += std::abs(l.fruits[i].target_point_m().y() - l.fruits[j].target_point_m().y()) <
                   0.14;
  }
  EXPECT_GT(crowded, 20);
}

// At every reset each plant moves by an independent U(-0.05, 0.05) per axis, the two
// unripe plants by one shared draw, and every plant stands upright again.
TEST(AuthorsWorld, ResetOffsetsSharedUnripeAndUpright) {
  const SceneSpec s = load_scene(kFour);
  PickingEnv env(s, preset(), 11);
  const SceneSpec& base = env.scene();
  double largest = 0.0, sum = 0.0;
  int n = 0;
  for (std::uint64_t r = 0; r < 200; ++r) {
    env.reset(r);
    const SceneSpec& e = env.episode_scene();
    std::vector<Eigen::Vector3d> offsets;
    for (std::size_t i = 0; i < e.fruits.size(); ++i) {
      offsets.push_back(e.fruits[i].target_point_m() - base.fruits[i].target_point_m());
      EXPECT_TRUE(e.fruits[i].orientation.isApprox(Eigen::Quaterniond::Identity())) << i;
      EXPECT_LE(offsets.back().cwiseAbs().maxCoeff(), 0.05 + 1e-12);
      largest = std::max(largest, offsets.back().cwiseAbs().maxCoeff());
      sum += offsets.back().sum();
      n += 3;
    }
    EXPECT_LT((offsets[4] - offsets[5]).norm(), 1e-12);  // the unripe pair moves as one
    for (int i = 0; i < 4; ++i) EXPECT_GT((offsets[i] - offsets[4]).norm(), 0.0);
    EXPECT_GT((offsets[0] - offsets[1]).norm(), 0.0);  // independent per plant
  }
  EXPECT_GT(largest, 0.049);
  EXPECT_NEAR(sum / n, 0.0, 0.005);  // the mean of U(-0.05, 0.05), within 3 standard errors
  // The pitched plant turned upright about its branch point (the plant's origin), where its
  // body's origin was.
  const Eigen::Vector3d upright_centre =
      env.episode_scene().fruits[5].target_point_m() + kFruitFromBranch;
  EXPECT_LT((env.episode_scene().fruits[5].position_m - upright_centre).norm(), 1e-12);
}

// The target point is the plant's branch point: the last three observation values, with
// the home pose and open fingers at reset; the pick order is fixed, not the nearest fruit.
TEST(AuthorsWorld, ObservationHomeAndFixedPickOrder) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  // Plant 0 far off, plant 3 nearest the hand: the target is still plant 0.
  put_plant(s, 0, {0.6, -0.25, 0.3});
  put_plant(s, 3, home.mid() + Eigen::Vector3d(0.0, 0.0, -0.15));
  PickingEnv env(s, preset());
  const auto& obs = env.reset(0);
  const double q[7] = {0, 0, 0, -2.546, 0, 3.0, 0.75};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(obs[i], q[i], 1e-6);
  EXPECT_NEAR(env.world().finger_opening_m(), 0.04, 1e-9);
  EXPECT_EQ(env.last_step().target_index, 0);
  EXPECT_FLOAT_EQ(obs[7], 0.6f);
  EXPECT_FLOAT_EQ(obs[8], -0.25f);
  EXPECT_FLOAT_EQ(obs[9], 0.3f);
}

// The episode ends (truncated) on the first step whose counter exceeds 500: step 501.
TEST(AuthorsWorld, TruncatedOnStep501) {
  PickingEnv env(load_scene(kFour), preset(), 2);
  env.reset(5);
  for (int i = 1; i <= 500; ++i) {
    const StepResult& r = env.step(kZero);
    ASSERT_FALSE(r.truncated || r.terminated) << "step " << i;
  }
  const StepResult& r = env.step(kZero);
  EXPECT_EQ(r.step_index, 501);
  EXPECT_TRUE(r.truncated);
  EXPECT_TRUE(r.terminated);  // stored as a terminal, as stable-baselines3 did
  EXPECT_TRUE(env.episode_over());
}

// On the truncating step only the distance terms and -2 count: no level term, no contact,
// no pick (the hand here is 7.9 cm from the target and would otherwise pick it).
TEST(AuthorsWorld, TruncationStepReturnsEarly) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  put_plant(s, 0, home.mid() + 0.079 * home.axis());
  // An unripe plant's fruit at the hand: -100 on any other step.
  s.fruits[4].position_m = home.mid();
  EnvParams p = preset();
  p.max_steps = 1;
  PickingEnv env(s, p);
  env.reset(0);
  std::vector<float> tilt(7, 0.0f);
  tilt[4] = 0.3f;  // turn the wrist: the fingers are no longer level
  const StepResult& r = env.step(tilt);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(r.picks, 0);
  EXPECT_EQ(r.collision_count, 0);
  const double dz = env.world().finger_height_difference_m();
  EXPECT_GT(std::abs(dz), 0.005);
  const Eigen::Vector3d t = env.world().fruit_target_point(0);
  EXPECT_NEAR(r.reward, base_reward(env.world(), t, /*level=*/false), 1e-9);
  // The same step one step before the end pays the level term and the unripe plant.
  p.max_steps = 2;
  PickingEnv longer(s, p);
  longer.reset(0);
  const StepResult& q = longer.step(tilt);
  EXPECT_FALSE(q.truncated);
  EXPECT_EQ(q.collision_count, 1);
  EXPECT_LT(q.reward, r.reward - 99.0);
}

// ---- The grasp ----------------------------------------------------------------------

// d is the mean of the two finger points' distances; entering the 8 cm sphere picks the
// fruit in one step (the fingers snapped shut, d measured again); the plant leaves, the arm
// goes home, the next plant in order becomes the target; +500 and the home-distance term.
TEST(AuthorsWorld, HandAt79MillimetresPicksInOneStep) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  const Eigen::Vector3d target = home.mid() + 0.079 * home.axis();
  put_plant(s, 0, target);
  put_plant(s, 1, {0.6, 0.15, 0.3});
  put_plant(s, 2, {0.6, -0.2, 0.3});
  put_plant(s, 3, {0.6, 0.25, 0.3});
  ASSERT_NEAR(mean_distance(home, target), 0.079, 1e-9);
  PickingEnv env(s, preset());
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_NEAR(r.distance_m, 0.079, 2e-4);
  ASSERT_EQ(r.picks, 1);
  EXPECT_EQ(r.picked_fruits[0], 0);
  EXPECT_TRUE(r.grasp_attempted);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.target_index, 1);
  EXPECT_FALSE(env.world().fruit_present(0));
  EXPECT_NEAR(env.world().finger_opening_m(), 0.04, 1e-9);  // home again, fingers open
  for (int i = 0; i < 7; ++i)
    EXPECT_NEAR(env.world().arm_joint_positions()[i], s.robot.home_joints[i], 1e-6);
  // By hand: the step's terms, +500, -(10 |home - next target|)^2.
  const double home_to_next = (Eigen::Vector3d(0.6, 0.15, 0.3) - home.mid()).norm();
  const double expected = -std::pow(10.0 * (0.079 + 0.3), 2) - 0.0 - 2.0 + 500.0 -
                          std::pow(10.0 * home_to_next, 2);
  EXPECT_NEAR(r.reward, expected, 0.05);
  // 8.1 cm: no grasp at all.
  put_plant(s, 0, home.mid() + 0.081 * home.axis());
  PickingEnv out(s, preset());
  out.reset(0);
  EXPECT_EQ(out.step(kZero).picks, 0);
  EXPECT_FALSE(out.last_step().grasp_attempted);
}

// Only when the second test fails does the episode end, with -2 / (picked + 1)^3. With
// symmetric fingers it never fails at 8 cm; a 7.5 cm hold shows the rule.
TEST(AuthorsWorld, FailedGraspEndsTheEpisodeWithItsPenalty) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  put_plant(s, 0, home.mid() + 0.079 * home.axis());
  put_plant(s, 1, home.mid() - 0.079 * home.axis());
  put_plant(s, 2, {0.6, -0.2, 0.3});
  put_plant(s, 3, {0.6, 0.25, 0.3});
  EnvParams p = preset();
  PickingEnv env(s, p);
  env.reset(0);
  ASSERT_EQ(env.step(kZero).picks, 1);  // plant 0 at 7.9 cm: picked
  GraspParams g = p.grasp;
  g.hold_radius_m = 0.075;
  env.set_grasp_params(g);
  const StepResult& r = env.step(kZero);  // plant 1 at 7.9 cm: the closed fingers are not in 7.5
  EXPECT_TRUE(r.failed_grasp);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.picks, 0);
  EXPECT_EQ(env.world().finger_opening_m(), 0.0);  // snapped shut, no physics
  EXPECT_NEAR(r.terms.truncation, -2.0, 1e-12);
  EXPECT_NEAR(r.reward, r.terms.distance - 2.0 + r.terms.collision - 0.25, 1e-12);
  EXPECT_NEAR(r.terms.success, -0.25, 1e-12);
}

// ---- Touch picks and contacts -------------------------------------------------------

// Touching another remaining ripe plant picks it: +100/(i+1) for each picked so far, -25,
// -(10 x home-to-target)^2, the arm reset; the collision counter counts it.
TEST(AuthorsWorld, TouchingTheSecondPlantPicksIt) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  const Eigen::Vector3d target(0.6, -0.25, 0.3);
  put_plant(s, 0, target);
  s.fruits[1].position_m = home.mid();  // plant 1's fruit around the fingers
  s.fruits[2].position_m = home.mid() + Eigen::Vector3d(0.0, 0.0, 0.02);  // and plant 2's
  put_plant(s, 3, {0.6, 0.25, 0.3});
  PickingEnv env(s, preset());
  env.reset(0);
  const StepResult& r = env.step(kZero);
  ASSERT_EQ(r.picks, 1);  // the first one found only
  const int first = r.picked_fruits[0];
  EXPECT_TRUE(first == 1 || first == 2);
  EXPECT_FALSE(r.grasp_attempted);
  EXPECT_EQ(r.target_index, 0);  // the target stays
  EXPECT_EQ(r.collision_count, 1);
  const double home_term = std::pow(10.0 * (target - home.mid()).norm(), 2);
  // The terms of the state before the reset (the fruit pushed the hand a little: d as
  // measured), by hand; the level and angle terms are below 0.01 near home.
  const double step_terms = -std::pow(10.0 * (r.distance_m + 0.3), 2) - 2.0;
  EXPECT_NEAR(r.terms.success, 100.0 - home_term, 1e-9);
  EXPECT_NEAR(r.terms.collision, -25.0, 1e-12);
  EXPECT_NEAR(r.reward, step_terms + 100.0 - 25.0 - home_term, 0.01);
  // The arm is home again and still in the other plant: the next step picks it, with
  // 100/1 + 100/2 for the two picked so far.
  const StepResult& q = env.step(kZero);
  ASSERT_EQ(q.picks, 1);
  EXPECT_EQ(q.picked_fruits[0], 3 - first);
  EXPECT_NEAR(q.terms.success, 150.0 - home_term, 1e-9);
  EXPECT_NEAR(q.reward, -std::pow(10.0 * (q.distance_m + 0.3), 2) - 2.0 + 150.0 - 25.0 - home_term,
              0.01);
  EXPECT_EQ(q.picked_total, 2);
}

// Contacts: -100 for each unripe plant (each counted), the leaves -5 once.
TEST(AuthorsWorld, UnripePlantsAndLeavesCostPerKind) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  const Eigen::Vector3d target(0.6, -0.25, 0.3);
  put_plant(s, 0, target);
  s.fruits[4].position_m = home.mid();
  s.fruits[5].orientation = Eigen::Quaterniond::Identity();
  s.fruits[5].position_m = home.mid() + Eigen::Vector3d(0.0, 0.0, 0.03);
  s.leaves[0].position_m = home.left;
  s.leaves[1].position_m = home.right;
  PickingEnv env(s, preset());
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_EQ(r.collision_count, 3);  // two unripe plants, the leaves together
  EXPECT_NEAR(r.terms.collision, -205.0, 1e-9);
  EXPECT_NEAR(r.reward, base_reward(env.world(), target) - 205.0, 1e-9);
}

// The floor and the ridge: -100 each, one count each.
TEST(AuthorsWorld, FloorAndRidgeCostAHundred) {
  SceneSpec s = still(load_scene(kFour));
  const Fingers home = home_fingers(s);
  s.floor.height_m = home.mid().z();  // the floor through the fingers
  s.ridge.center_m = home.mid() + Eigen::Vector3d(0.0, 0.0, 0.5 * s.ridge.height_m - 0.01);
  put_plant(s, 0, {0.6, -0.25, 0.3});
  PickingEnv env(s, preset());
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_EQ(r.collision_count, 2);
  EXPECT_NEAR(r.terms.collision, -200.0, 1e-9);
}

// A plant's branch touched by an arm link other than the hand and fingers: -5, switched
// on alone in the paper's world.
TEST(AuthorsWorld, BranchTouchedByTheArmCostsFive) {
  SceneSpec s = still(load_scene(kFour));
  const World w(s);
  const Eigen::Vector3d elbow = w.link_pose(4).translation();  // panda_link4, the elbow
  EnvParams p;                                                  // the paper's world ...
  p.reward.risk_stalk = 0.0;
  p.reward.stalk_touch_by_arm_penalty = 5.0;  // ... with this term alone
  // Plant 5's branch (unripe) runs through the elbow.
  FruitSpec& f = s.fruits[5];
  f.orientation = Eigen::Quaterniond::Identity();
  f.position_m = {0.6, 0.4, 0.0};
  f.stalk_path_m = {elbow - f.position_m + Eigen::Vector3d(0, -0.1, 0),
                    elbow - f.position_m + Eigen::Vector3d(0, 0.1, 0)};
  put_plant(s, 0, {0.6, -0.25, 0.3});
  PickingEnv env(s, p);
  env.reset(0);
  const StepResult& r = env.step(kZero);
  EXPECT_NEAR(r.terms.collision, -5.0, 1e-12);
  // The hand on a branch costs nothing.
  SceneSpec h = still(load_scene(kFour));
  const Fingers home = home_fingers(h);
  FruitSpec& g = h.fruits[5];
  g.orientation = Eigen::Quaterniond::Identity();
  g.position_m = {0.6, 0.4, 0.0};
  g.stalk_path_m = {home.left - g.position_m - 0.05 * home.axis(),
                    home.right - g.position_m + 0.05 * home.axis()};
  put_plant(h, 0, {0.6, -0.25, 0.3});
  PickingEnv hand(h, p);
  hand.reset(0);
  EXPECT_EQ(hand.step(kZero).terms.collision, 0.0);
}

// A self collision would cost -5 but never fires: the arm's links do not collide.
TEST(AuthorsWorld, NoSelfCollision) {
  SceneSpec s = still(load_scene(kFour));
  s.fruits.resize(1);
  s.leaves.clear();
  s.ridge.enabled = false;
  put_plant(s, 0, {0.6, 0.4, 0.3});
  World w(s);
  w.teleport_arm(std::vector<double>{0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0}, 0.04);  // folded
  w.step(1);
  for (const Contact& c : w.contacts()) EXPECT_NE(c.kind, ContactKind::SelfCollision);
  s.robot.self_collision = true;  // the project's default: the folded arm touches itself
  World d(s);
  d.teleport_arm(std::vector<double>{0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0}, 0.04);
  d.step(1);
  EXPECT_TRUE(std::any_of(d.contacts().begin(), d.contacts().end(),
                          [](const Contact& c) { return c.kind == ContactKind::SelfCollision; }));
}

// The joints move as PyBullet's position motors moved them: 0.1 of the error per physics
// step, no velocity limit: a 0.5 rad increment goes 0.5 (1 - 0.9^4) = 0.172 rad in a step.
TEST(AuthorsWorld, ServoAsPyBulletsPositionMotors) {
  SceneSpec s = still(load_scene(kFour));
  PickingEnv env(s, preset());
  env.reset(0);
  std::vector<float> a(7, 0.0f);
  a[0] = 0.5f;
  env.step(a);
  EXPECT_NEAR(env.world().arm_joint_positions()[0], 0.5 * (1.0 - std::pow(0.9, 4)), 0.01);
}

}  // namespace
}  // namespace fragaria::sim
