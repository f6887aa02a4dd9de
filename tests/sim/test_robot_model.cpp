// RobotModel: the URDF loader and forward kinematics, checked against the numbers of
// shared/facts/franka-panda.md (computed there from the modified-DH table).
#include "sim/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fragaria::sim {
namespace {

constexpr double kPi = std::numbers::pi;

const RobotModel& panda() {
  static const RobotModel model =
      load_urdf(std::string(FRAGARIA_SOURCE_DIR) + "/scenes/robots/panda.urdf");
  return model;
}

// Modified DH (Craig) product, written independently of the URDF, for random checks.
Eigen::Isometry3d dh_flange(const std::vector<double>& q) {
  const double table[8][3] = {{0, 0.333, 0},          {0, 0, -kPi / 2},   {0, 0.316, kPi / 2},
                              {0.0825, 0, kPi / 2},   {-0.0825, 0.384, -kPi / 2},
                              {0, 0, kPi / 2},        {0.088, 0, kPi / 2}, {0, 0.107, 0}};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    const double theta = i < 7 ? q[i] : 0.0;
    t = t * Eigen::AngleAxisd(table[i][2], Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(table[i][0], 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, table[i][1]);
  }
  return t;
}

std::vector<double> with_fingers(std::vector<double> q, double opening = 0.04) {
  q.push_back(opening);
  q.push_back(opening);
  return q;
}

TEST(RobotModel, PandaStructure) {
  const auto& m = panda();
  EXPECT_EQ(m.dof_count(), 9);  // 7 arm joints + 2 fingers
  for (int j = 0; j < 7; ++j) {
    const auto& joint = m.joints[m.dof_joints[j]];
    EXPECT_EQ(joint.name, "panda_joint" + std::to_string(j + 1));
    EXPECT_EQ(joint.type, JointType::Revolute);
    EXPECT_NEAR(joint.axis.z(), 1.0, 1e-12);
  }
  const auto& j4 = m.joints[m.dof_joints[3]];
  EXPECT_DOUBLE_EQ(j4.lower, -3.1416);
  EXPECT_DOUBLE_EQ(j4.upper, 0.0);
  EXPECT_DOUBLE_EQ(j4.effort_limit, 87.0);
  EXPECT_DOUBLE_EQ(m.joints[m.dof_joints[6]].effort_limit, 12.0);
  EXPECT_DOUBLE_EQ(m.joints[m.dof_joints[5]].velocity_limit, 2.61);
  const auto& finger = m.joints[m.dof_joints[7]];
  EXPECT_EQ(finger.type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(finger.lower, 0.0);
  EXPECT_DOUBLE_EQ(finger.upper, 0.04);
  EXPECT_NEAR(m.links[m.require_link("panda_link4")].mass_kg, 3.588, 1e-12);
  EXPECT_NEAR(m.links[m.require_link("panda_hand")].mass_kg, 0.73, 1e-12);
  // Capsules survive the trip through urdfdom (which only knows cylinders).
  const auto& link1 = m.links[m.require_link("panda_link1")];
  ASSERT_EQ(link1.collisions.size(), 1u);
  EXPECT_EQ(link1.collisions[0].type, ShapeType::Capsule);
  EXPECT_NEAR(link1.collisions[0].radius_m, 0.06, 1e-12);
  EXPECT_EQ(m.links[m.require_link("panda_hand")].collisions[0].type, ShapeType::Capsule);
  EXPECT_EQ(m.links[m.require_link("panda_leftfinger")].collisions.size(), 2u);  // pad capsules
}

TEST(RobotModel, FlangeAndTcpAtZero) {
  const auto& m = panda();
  const auto poses = forward_kinematics(m, with_fingers({0, 0, 0, 0, 0, 0, 0}));
  const Eigen::Vector3d flange = poses[m.require_link("panda_hand")].translation();
  EXPECT_NEAR((flange - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 0, 1e-3);
  const Eigen::Vector3d tcp = poses[m.require_link("panda_tcp")].translation();
  EXPECT_NEAR((tcp - Eigen::Vector3d(0.088, 0, 0.8226)).norm(), 0, 1e-3);
}

TEST(RobotModel, ReadyPoseFingersStraightDown) {
  const auto& m = panda();
  const auto poses =
      forward_kinematics(m, with_fingers({0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4}));
  const Eigen::Isometry3d& tcp = poses[m.require_link("panda_tcp")];
  EXPECT_NEAR((tcp.translation() - Eigen::Vector3d(0.3069, 0, 0.4869)).norm(), 0, 1e-3);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::AngleAxisd diff(expected.transpose() * poses[m.require_link("panda_hand")].linear());
  EXPECT_LT(std::abs(diff.angle()), 1e-3);
}

TEST(RobotModel, HomePoseTcp) {
  const auto& m = panda();
  const auto poses = forward_kinematics(m, with_fingers({0, 0, 0, -2.546, 0, 3.0, 0.75}));
  const Eigen::Vector3d tcp = poses[m.require_link("panda_tcp")].translation();
  EXPECT_NEAR((tcp - Eigen::Vector3d(0.5376, 0, 0.2269)).norm(), 0, 1e-3);
  // The fingers are mirrored about the jaw plane; their mean is the TCP.
  const Eigen::Vector3d left = poses[m.require_link("panda_leftfinger")].translation();
  const Eigen::Vector3d right = poses[m.require_link("panda_rightfinger")].translation();
  EXPECT_NEAR(((left + right) / 2 - tcp).norm(), 0, 1e-9);
  EXPECT_NEAR((left - right).norm(), 0.08, 1e-9);
}

TEST(RobotModel, MatchesDenavitHartenbergEverywhere) {
  const auto& m = panda();
  std::uint64_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(7);
    for (auto& v : q) v = uniform(-2.5, 2.5);
    const auto poses = forward_kinematics(m, with_fingers(q));
    const Eigen::Isometry3d dh = dh_flange(q);
    // The hand is the flange turned -pi/4 about z.
    const Eigen::Isometry3d hand = dh * Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ());
    const Eigen::Isometry3d& ours = poses[m.require_link("panda_hand")];
    EXPECT_LT((ours.translation() - hand.translation()).norm(), 1e-9);
    EXPECT_LT(Eigen::AngleAxisd(hand.linear().transpose() * ours.linear()).angle(), 1e-9);
  }
}

TEST(RobotModel, JacobianMatchesFiniteDifferences) {
  const auto& m = panda();
  std::vector<double> q = with_fingers({0.3, -0.4, 0.2, -2.0, 0.1, 2.2, 0.5}, 0.02);
  const int tcp = m.require_link("panda_tcp");
  const auto poses = forward_kinematics(m, q);
  const auto jac = point_jacobian(m, poses, tcp, Eigen::Vector3d::Zero());
  for (int i = 0; i < m.dof_count(); ++i) {
    auto qp = q;
    qp[i] += 1e-6;
    const auto pp = forward_kinematics(m, qp);
    const Eigen::Vector3d dp = (pp[tcp].translation() - poses[tcp].translation()) / 1e-6;
    EXPECT_LT((dp - jac.col(i).head<3>()).norm(), 1e-4) << "column " << i;
  }
  // Fingers do not move the TCP link.
  EXPECT_EQ(jac.col(7).norm(), 0.0);
}

TEST(RobotModel, ErrorsNameFileAndElement) {
  const std::string bad_joint = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>)";
  try {
    parse_urdf(bad_joint, "bad.urdf");
    FAIL() << "floating joint accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.urdf"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("joint 'j'"), std::string::npos);
  }
  const std::string bad_box = R"(<robot name="r"><link name="a"><collision><geometry>
    <box size="0.1 -0.2 0.1"/></geometry></collision></link></robot>)";
  try {
    parse_urdf(bad_box, "box.urdf");
    FAIL() << "negative box accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("box.urdf: link 'a'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_urdf("<robot", "broken.urdf"), std::invalid_argument);
  EXPECT_THROW(load_urdf("/nonexistent/robot.urdf"), std::invalid_argument);
  const std::string missing_mesh = R"(<robot name="r"><link name="a"><collision><geometry>
    <mesh filename="nothing_here.stl"/></geometry></collision></link></robot>)";
  EXPECT_THROW(parse_urdf(missing_mesh, "/tmp/m.urdf"), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::sim
