// World: the Bullet picking world built from a SceneSpec. Kinematics against the facts
// file, the servo's limits, contact classification on bodies placed by hand, fingers
// closing on a fruit in the physics.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace fragaria::sim {
namespace {

// A scene with nothing but the arm (no ridge, floor at the default height).
SceneSpec bare_scene() {
  SceneSpec spec;
  spec.source_path = std::string(FRAGARIA_SOURCE_DIR) + "/scenes/unit-test.toml";
  spec.ridge.enabled = false;
  return spec;
}

bool has_contact(const World& w, ContactKind kind, int arm_link, int object = -2) {
  return std::any_of(w.contacts().begin(), w.contacts().end(), [&](const Contact& c) {
    return c.kind == kind && (arm_link < 0 || c.arm_link == arm_link) &&
           (object == -2 || c.object_index == object);
  });
}

TEST(World, HomePoseEndEffectorOnThePedestal) {
  World w(bare_scene());
  ASSERT_EQ(w.arm_joint_count(), 7);
  // Facts: TCP at (0.5376, 0, 0.2269) from the base; the base stands at z = 0.2.
  EXPECT_LT((w.end_effector_position() - Eigen::Vector3d(0.5376, 0, 0.4269)).norm(), 1e-3);
  EXPECT_NEAR(w.finger_opening_m(), 0.04, 1e-9);
  // q7 = 0.75 at home, not quite pi/4: the jaw is 1.2 mm off level.
  EXPECT_NEAR(w.finger_height_difference_m(), 0.0, 2e-3);
  EXPECT_TRUE(w.contacts().empty());
}

TEST(World, ServoHoldsHomeAgainstGravity) {
  World w(bare_scene());
  const std::vector<double> home(w.arm_joint_positions().begin(), w.arm_joint_positions().end());
  w.step(240);  // two seconds
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(w.arm_joint_positions()[i], home[i], 5e-3) << i;
  EXPECT_TRUE(w.contacts().empty()) << "self-contact or floor at the home pose";
}

TEST(World, ServoRespectsVelocityLimitAndReachesTarget) {
  World w(bare_scene());
  std::vector<double> target(w.arm_joint_positions().begin(), w.arm_joint_positions().end());
  const double start = target[0];
  target[0] += 0.5;
  w.set_arm_targets(target);
  w.step(4);  // one environment step, 1/30 s
  const double moved = w.arm_joint_positions()[0] - start;
  EXPECT_GT(moved, 0.02);
  EXPECT_LE(moved, 2.175 * 4.0 / 120.0 + 1e-3);  // joint 1's velocity limit
  w.step(60);
  EXPECT_NEAR(w.arm_joint_positions()[0], start + 0.5, 5e-3);
  // Targets are clipped to the joint limits.
  target[3] = 1.0;  // joint 4's upper limit is 0
  w.set_arm_targets(target);
  EXPECT_DOUBLE_EQ(w.arm_targets()[3], 0.0);
}

TEST(World, FloorAndLeafContactsNameTheFingerLink) {
  SceneSpec spec = bare_scene();
  // The fingertips point down at z ~ 0.40 at home; raise the floor into them.
  spec.floor.height_m = 0.41;
  LeafSpec leaf;
  leaf.position_m = Eigen::Vector3d(0.0, 0.5, 0.5);  // far from the arm
  spec.leaves.push_back(leaf);
  World w(spec);
  w.step(1);
  EXPECT_TRUE(has_contact(w, ContactKind::Floor, w.left_finger_link()));
  EXPECT_TRUE(has_contact(w, ContactKind::Floor, w.right_finger_link()));
  EXPECT_FALSE(has_contact(w, ContactKind::Leaf, -1));
}

TEST(World, FruitKindsAndStalk) {
  SceneSpec spec = bare_scene();
  const Eigen::Vector3d tcp = World(spec).end_effector_position();  // (0.5376, 0, 0.4269)
  // A ripe fruit centred between the open jaws, on a short stalk that stays below the
  // hand, and a second one far away.
  FruitSpec left;
  left.position_m = tcp;
  left.stalk_length_m = 0.02;
  FruitSpec far_fruit;
  far_fruit.position_m = Eigen::Vector3d(0.3, 0.4, 0.3);
  spec.fruits = {left, far_fruit};
  {
    World w(spec);
    // The fruit hangs between the open fingers: nothing touches yet.
    w.set_target_fruit(0);
    w.step(1);
    EXPECT_FALSE(has_contact(w, ContactKind::TargetFruit, -1));
    // Close: both pads end on the target fruit, the opening at about its radius.
    w.set_finger_command(0.0, 0.1, 20.0);
    w.step(60);
    EXPECT_TRUE(has_contact(w, ContactKind::TargetFruit, w.left_finger_link(), 0));
    EXPECT_TRUE(has_contact(w, ContactKind::TargetFruit, w.right_finger_link(), 0));
    // The pads' inner faces sit 1 mm inside the finger frames; the fruit is ~13 mm in
    // radius at its centre's height.
    EXPECT_NEAR(w.finger_opening_m(), 0.012, 0.003);
    // The same fruit when it is not the target.
    w.set_target_fruit(1);
    w.step(1);
    EXPECT_TRUE(has_contact(w, ContactKind::OtherRipeFruit, w.left_finger_link(), 0));
    // Taken away: the fingers close fully and nothing is touched.
    w.remove_fruit(0);
    w.step(30);
    EXPECT_FALSE(has_contact(w, ContactKind::OtherRipeFruit, -1));
    EXPECT_LT(w.finger_opening_m(), 0.002);
    EXPECT_FALSE(w.fruit_present(0));
  }
  {
    spec.fruits[0].ripe = false;
    World w(spec);
    w.set_finger_command(0.0, 0.1, 20.0);
    w.step(60);
    EXPECT_TRUE(has_contact(w, ContactKind::UnripeFruit, w.left_finger_link(), 0));
  }
  {
    // Lower the fruit so that the pads close on its stalk instead.
    spec.fruits[0].ripe = true;
    spec.fruits[0].position_m = tcp - Eigen::Vector3d(0, 0, 0.065);
    spec.fruits[0].stalk_length_m = 0.06;
    World w(spec);
    w.set_target_fruit(0);
    w.set_finger_command(0.0, 0.1, 20.0);
    w.step(60);
    EXPECT_TRUE(has_contact(w, ContactKind::Stalk, -1, 0));
    EXPECT_FALSE(has_contact(w, ContactKind::TargetFruit, -1));
    EXPECT_NEAR(w.finger_opening_m(), 0.001, 0.001);  // stalk radius 2 mm, faces 1 mm in
  }
}

TEST(World, SwingingFruitMovesWhenPushed) {
  SceneSpec spec = bare_scene();
  FruitSpec f;
  f.stalk_attachment = StalkAttachment::Pendulum;
  // Beside the hand on the +y side (the hand is 0.20 wide across the jaws).
  f.position_m = Eigen::Vector3d(0.5376, 0.13, 0.4269);
  spec.fruits = {f};
  World w(spec);
  w.step(30);
  // Hanging still from its stalk's top: gravity keeps it where the spec put it.
  EXPECT_LT((w.fruit_position(0) - f.position_m).norm(), 2e-3);
  // Sweep the hand across (joint 1 turns the arm about z towards +y).
  std::vector<double> target(w.arm_joint_positions().begin(), w.arm_joint_positions().end());
  target[0] += 0.3;
  w.set_arm_targets(target);
  bool touched = false;
  for (int i = 0; i < 30; ++i) {
    w.step(4);
    touched = touched || has_contact(w, ContactKind::OtherRipeFruit, -1, 0) ||
              has_contact(w, ContactKind::Stalk, -1, 0);
  }
  EXPECT_TRUE(touched);
  EXPECT_GT((w.fruit_position(0) - f.position_m).norm(), 0.003);
}

// RobotSpec::finger_point_m: each finger measured at a point of its frame, mirrored in y
// for the right finger; the end-effector is their mean, and IK's point follows it.
TEST(World, FingerPointsMoveTheMeasuredEndEffector) {
  SceneSpec spec = bare_scene();
  const World pads(spec);
  spec.robot.finger_point_m = {0.0, 0.01, -0.025};
  const World w(spec);
  const Eigen::Isometry3d l = w.link_pose(w.left_finger_link());
  const Eigen::Isometry3d r = w.link_pose(w.right_finger_link());
  EXPECT_LT((w.left_finger_point() - l * Eigen::Vector3d(0, 0.01, -0.025)).norm(), 1e-12);
  EXPECT_LT((w.right_finger_point() - r * Eigen::Vector3d(0, -0.01, -0.025)).norm(), 1e-12);
  // The points are 2 x (0.04 + 0.01) apart, and their mean 2.5 cm back along the hand's z.
  EXPECT_NEAR((w.left_finger_point() - w.right_finger_point()).norm(), 0.1, 1e-6);
  const Eigen::Vector3d hand_z = w.link_pose(w.end_effector_link()).linear().col(2);
  EXPECT_LT((w.end_effector_position() - (pads.end_effector_position() - 0.025 * hand_z)).norm(),
            1e-6);
  EXPECT_LT((w.link_pose(w.end_effector_link()) * w.end_effector_point_in_link() -
             w.end_effector_position())
                .norm(),
            1e-9);
}

// RobotSpec's servo: without the velocity limit and with the gain of PyBullet's position
// motors (12/s at 120 Hz), a 0.5 rad step goes 0.5 (1 - 0.9^4) in four physics steps.
TEST(World, ServoGainAndVelocityLimitFromTheScene) {
  SceneSpec spec = bare_scene();
  spec.robot.servo_gain_per_s = 12.0;
  spec.robot.servo_velocity_limited = false;
  spec.robot.servo_torque_nm = 1000.0;
  World w(spec);
  std::vector<double> target(w.arm_joint_positions().begin(), w.arm_joint_positions().end());
  const double start = target[0];
  target[0] += 0.5;
  w.set_arm_targets(target);
  w.step(4);
  EXPECT_NEAR(w.arm_joint_positions()[0] - start, 0.5 * (1.0 - std::pow(0.9, 4)), 0.01);
  EXPECT_GT(w.arm_joint_positions()[0] - start, 2.175 * 4.0 / 120.0 + 0.05);  // above the limit
}

// A box stops the arm and is not reported as a contact (it costs nothing); a rigid leaf
// stops it too and is reported.
TEST(World, BoxesAndRigidLeavesStopTheFingers) {
  SceneSpec spec = bare_scene();
  const Eigen::Vector3d tcp = World(spec).end_effector_position();
  // A box whose top face is 1 cm below the fingertips' pads, and the fingers pushed down.
  spec.boxes.push_back(BoxSpec{tcp - Eigen::Vector3d(0, 0, 0.06), Eigen::Quaterniond::Identity(),
                               Eigen::Vector3d(0.2, 0.2, 0.1)});
  std::vector<double> down;
  {
    World w(spec);
    down.assign(w.arm_joint_positions().begin(), w.arm_joint_positions().end());
    down[1] += 0.3;  // shoulder forward: the hand goes down
    w.set_arm_targets(down);
    w.step(120);
    EXPECT_TRUE(w.contacts().empty());
    EXPECT_GT(w.end_effector_position().z(), tcp.z() - 0.02);  // held up by the box
  }
  spec.boxes.clear();
  LeafSpec leaf;
  leaf.position_m = tcp - Eigen::Vector3d(0, 0, 0.02);
  leaf.length_m = 0.3;
  leaf.width_m = 0.3;
  leaf.thickness_m = 0.004;
  spec.leaves = {leaf};
  {
    World soft(spec);  // the default leaf bends away
    soft.set_arm_targets(down);
    soft.step(120);
    EXPECT_LT(soft.end_effector_position().z(), tcp.z() - 0.05);
  }
  spec.leaves[0].rigid = true;
  World w(spec);
  w.set_arm_targets(down);
  w.step(120);
  EXPECT_TRUE(has_contact(w, ContactKind::Leaf, -1, 0));
  EXPECT_GT(w.end_effector_position().z(), tcp.z() - 0.05);
}

// FruitSpec::stalk_path_m: capsules through the points in the fruit frame; a finger on the
// path touches the fruit's stalk.
TEST(World, BentStalkPath) {
  SceneSpec spec = bare_scene();
  const World home(spec);
  FruitSpec f;
  f.position_m = {0.5, 0.3, 0.2};
  f.stalk_radius_m = 0.004;
  // From the fruit's top up to the left finger, then across the jaw to the right one.
  f.stalk_path_m = {{0.0, 0.0, 0.02}, home.left_finger_point() - f.position_m,
                    home.right_finger_point() - f.position_m};
  spec.fruits = {f};
  World w(spec);
  w.step(1);
  EXPECT_TRUE(has_contact(w, ContactKind::Stalk, w.left_finger_link(), 0));
  int stalk_visuals = 0;
  for (const auto& v : w.visuals()) stalk_visuals += v.material == Material::Stalk;
  EXPECT_EQ(stalk_visuals, 2);  // one capsule per segment
}

TEST(World, SelfCollisionWhenFolded) {
  World w(bare_scene());
  // Arm stretched up with the hand folded down along the forearm (q6 = 0): the
  // forearm's root meets the upper arm and the hand meets the forearm.
  const std::vector<double> folded{0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0};
  w.teleport_arm(folded, 0.04);
  w.step(1);
  const bool self = std::any_of(w.contacts().begin(), w.contacts().end(), [](const Contact& c) {
    return c.kind == ContactKind::SelfCollision && c.object_index != c.arm_link;
  });
  EXPECT_TRUE(self);
}

TEST(World, VisualsCoverEveryBody) {
  SceneSpec spec = bare_scene();
  spec.ridge.enabled = true;
  spec.fruits = {FruitSpec{}};
  spec.fruits[0].position_m = Eigen::Vector3d(0.6, -0.2, 0.3);
  spec.leaves = {LeafSpec{}};
  World w(spec);
  const auto visuals = w.visuals();
  auto count = [&](Material m) {
    return std::count_if(visuals.begin(), visuals.end(),
                         [&](const VisualInstance& v) { return v.material == m; });
  };
  EXPECT_EQ(count(Material::RipeFruit), 1);
  EXPECT_EQ(count(Material::Stalk), 1);
  EXPECT_EQ(count(Material::Leaf), 1);
  EXPECT_EQ(count(Material::Soil), 1);
  EXPECT_EQ(count(Material::Floor), 1);
  EXPECT_EQ(count(Material::Finger), 4);  // two capsules per pad
  EXPECT_GE(count(Material::ArmLink), 8);
  for (const auto& v : visuals) {
    ASSERT_TRUE(v.mesh);
    EXPECT_FALSE(v.mesh->indices.empty());
    ASSERT_GE(v.object_id, 0);
  }
  // The fruit's visual sits where the fruit is.
  for (const auto& v : visuals)
    if (v.material == Material::RipeFruit) {
      EXPECT_LT((v.pose.translation().cast<double>() - spec.fruits[0].position_m).norm(), 1e-5);
    }
  w.remove_fruit(0);
  EXPECT_EQ(w.visuals().size(), visuals.size() - 2);
}

}  // namespace
}  // namespace fragaria::sim

namespace fragaria::sim {
namespace {

TEST(World, MultibodyAgreesWithModelKinematics) {
  World w(bare_scene());
  std::uint64_t state = 99;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(7);
    for (int i = 0; i < 7; ++i) q[i] = uniform(w.arm_lower_limits()[i], w.arm_upper_limits()[i]);
    w.teleport_arm(q, uniform(0.0, 0.04));
    for (int l = 0; l < static_cast<int>(w.link_poses().size()); ++l) {
      const Eigen::Isometry3d a = w.link_pose(l), b = w.physics_link_pose(l);
      EXPECT_LT((a.translation() - b.translation()).norm(), 1e-5) << "link " << l;
      EXPECT_LT(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(), 1e-4)
          << "link " << l;
    }
    // The end-effector is the midpoint of the fingers at any opening.
    EXPECT_LT((w.link_pose(w.end_effector_link()) * w.end_effector_point_in_link() -
               w.end_effector_position())
                  .norm(),
              1e-9);
  }
}

}  // namespace
}  // namespace fragaria::sim
