// Scene files: the shipped scenes load and pass the check, a saved spec loads back equal,
// and bad files are reported with the right key path, value and message.
#include "sim/scene_file.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "sim/geometry.h"
#include "sim/scene_geometry_check.h"
#include "sim/scene_random.h"
#include "tests/sim/mesh_test_files.h"
#include "tests/sim/scene_test_util.h"

namespace fragaria::sim {
namespace {

using testing::TempDir;

// The problems a text gives, from parsing or (if it parses) from the check.
std::vector<SceneProblem> problems_of(const TempDir& dir, const std::string& text) {
  const auto file = dir.write("scene.toml", text);
  try {
    load_scene(file);
  } catch (const SceneFileError& e) {
    return e.problems();
  }
  return {};
}

// The one problem with this key path (fails the test if there is not exactly one).
SceneProblem only_problem_at(const std::vector<SceneProblem>& problems, const std::string& key) {
  std::vector<SceneProblem> at;
  std::string all;
  for (const auto& p : problems) {
    all += "\n  " + p.to_string();
    if (p.key_path == key) at.push_back(p);
  }
  EXPECT_EQ(at.size(), 1u) << "problems with key " << key << ":" << all;
  return at.empty() ? SceneProblem{} : at.front();
}

const char* kMinimal = R"(
name = "minimal"
[[fruits]]
position_m = [0.6, 0.0, 0.3]
)";

TEST(SceneFile, ShippedScenesLoadAndPassTheCheck) {
  TempDir dir;
  for (const char* name : {"four.toml", "eight.toml"}) {
    const auto file = dir.copy(testing::source_dir() / "scenes" / name, name);
    SCOPED_TRACE(name);
    SceneSpec spec;
    ASSERT_NO_THROW(spec = load_scene(file));
    EXPECT_TRUE(check_scene(spec).empty());
    const int ripe = std::string(name) == "four.toml" ? 4 : 8;
    EXPECT_EQ(spec.ripe_count(), ripe);
    EXPECT_EQ(spec.fruits.size(), static_cast<std::size_t>(ripe + 2));
    EXPECT_EQ(spec.leaves.size(), 4u);
    EXPECT_TRUE(spec.ridge.enabled);
    EXPECT_EQ(spec.source_path, file.string());
    EXPECT_DOUBLE_EQ(spec.physics.timestep_s, 1.0 / 120.0);
    EXPECT_EQ(spec.physics.substeps_per_action, 4);
    EXPECT_EQ(spec.robot.base_position_m, Eigen::Vector3d(0, 0, 0.2));
    EXPECT_EQ(spec.robot.home_joints, (std::vector<double>{0.0, 0.0, 0.0, -2.546, 0.0, 3.0, 0.75}));
    // The paper's layout: ripe fruit at x = 0.6, z = 0.3, y in [-0.25, 0.25]; unripe ones at
    // (0.6, 0.4, 0.3) and (0.6, 0.0, 0.3).
    for (const auto& f : spec.fruits) {
      EXPECT_DOUBLE_EQ(f.position_m.x(), 0.6);
      EXPECT_DOUBLE_EQ(f.position_m.z(), 0.3);
      if (f.ripe) {
        EXPECT_GE(f.position_m.y(), -0.25);
        EXPECT_LE(f.position_m.y(), 0.25);
      }
    }
    EXPECT_FALSE(spec.fruits[ripe].ripe);
    EXPECT_DOUBLE_EQ(spec.fruits[ripe].position_m.y(), 0.4);
    EXPECT_DOUBLE_EQ(spec.fruits[ripe + 1].position_m.y(), 0.0);
    // Every ripe fruit, moved anywhere a reset can move it, stays within the Panda's reach of
    // the shoulder at (0, 0, 0.2 + 0.333) (worst corner of the +-0.05 box, by hand).
    const Eigen::Vector3d shoulder(0.0, 0.0, 0.533);
    for (const auto& f : spec.fruits) {
      if (!f.ripe) continue;
      const Eigen::Vector3d far(0.65, std::abs(f.position_m.y()) + 0.05, 0.25);
      EXPECT_LT((far - shoulder).norm(), 0.855);
    }
    // Leaves around (0.6..0.7, 0.2..0.3, 0.25..0.3).
    for (const auto& l : spec.leaves) {
      EXPECT_GE(l.position_m.x(), 0.6);
      EXPECT_LE(l.position_m.x(), 0.7);
      EXPECT_GE(l.position_m.y(), 0.2);
      EXPECT_LE(l.position_m.y(), 0.3);
      EXPECT_GE(l.position_m.z(), 0.25);
      EXPECT_LE(l.position_m.z(), 0.3);
    }
    // And every reset of it passes the check as well.
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      SceneSpec r = randomise(spec, seed);
      r.randomisation.fruit_offset_m.setZero();  // the check of a drawn scene, offsets spent
      for (const auto& p : check_scene(r)) {
        // Random offsets may bring two fruit close; nothing else may go wrong.
        EXPECT_NE(p.message.find("overlaps"), std::string::npos) << p.to_string();
      }
    }
  }
}

TEST(SceneFile, MissingKeysTakeTheDefaults) {
  TempDir dir;
  const SceneSpec spec = load_scene(dir.write("scene.toml", kMinimal));
  EXPECT_EQ(spec.name, "minimal");
  ASSERT_EQ(spec.fruits.size(), 1u);
  EXPECT_TRUE(spec.fruits[0].ripe);
  EXPECT_DOUBLE_EQ(spec.fruits[0].diameter_m, 0.03);
  EXPECT_EQ(spec.fruits[0].stalk_attachment, StalkAttachment::Fixed);
  EXPECT_EQ(spec.robot.urdf, "robots/panda.urdf");
  EXPECT_DOUBLE_EQ(spec.reward.delta2, 150.0);
  EXPECT_DOUBLE_EQ(spec.grasp.grasp_radius_m, 0.08);
}

TEST(SceneFile, SavedSpecLoadsBackEqual) {
  TempDir dir;
  dir.write("meshes/berry.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  SceneSpec spec = load_scene(dir.copy(testing::source_dir() / "scenes/four.toml", "four.toml"));
  // Values that do not print exactly in few digits, and every optional part.
  spec.name = "round \"trip\"\t\\ test";
  spec.physics.timestep_s = 1.0 / 3.0;
  spec.physics.gravity_mps2 = {1e-300, -0.0, -9.80665};
  spec.robot.base_orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()));
  spec.ridge.mesh = MeshRef{"meshes/berry.obj", {0.001, 0.002, 0.003}, {0.1, 0.2, 0.3}};
  spec.fruits[1].mesh = MeshRef{"meshes/berry.obj", {1, 1, 1}, {0, 0, 0}};
  spec.fruits[2].stalk_attachment = StalkAttachment::Pendulum;
  spec.fruits[3].orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  spec.leaves[0].mesh = MeshRef{"meshes/berry.obj", {2, 2, 2}, {0, 0, 0.01}};
  spec.randomisation.fruit_tilt_rad = 0.2;
  spec.randomisation.redraw_layout_y = true;
  spec.reward = RewardParams::authors_code();
  spec.reward.delta1 = 123.456789012345;
  spec.grasp.hold_requires_both_pads = false;
  spec.grasp.angle_error_limit_rad = std::numbers::pi;
  // The authors' world's keys.
  spec.robot.finger_point_m = {0.0, 0.01, -0.025};
  spec.robot.self_collision = false;
  spec.robot.servo_gain_per_s = 12.0;
  spec.robot.servo_velocity_limited = false;
  spec.robot.servo_torque_nm = 1000.0;
  spec.fruits[0].target_offset_m = {0.126, -0.011, 0.196};
  spec.fruits[0].stalk_path_m = {{0.0, 0.0, 0.02}, {0.1, -0.01, 0.2}, {0.3, 0.0, 0.1}};
  spec.leaves[1].rigid = true;
  spec.boxes.push_back(
      BoxSpec{{-0.05, 0.0, -0.1}, Eigen::Quaterniond::Identity(), {0.4, 0.3, 0.6}});
  spec.randomisation.layout_keep_apart = false;
  spec.randomisation.layout_sorted = true;
  spec.randomisation.offset_keep_apart = false;
  spec.randomisation.unripe_shared_offset = true;
  spec.randomisation.reset_orientation = true;

  const auto file = dir.path() / "saved.toml";
  save_scene(spec, file);
  const SceneSpec back = load_scene(file);
  EXPECT_TRUE(scene_specs_equal(spec, back)) << scene_to_toml(back);
  EXPECT_EQ(back.name, spec.name);
  EXPECT_EQ(back.physics.timestep_s, 1.0 / 3.0);
  EXPECT_EQ(back.fruits[2].stalk_attachment, StalkAttachment::Pendulum);
  // Nothing else was left behind in the folder (the temporary file was renamed).
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 4);  // robots/, meshes/, four.toml, saved.toml
  // The equality does see differences.
  SceneSpec changed = back;
  changed.fruits[3].stalk_radius_m += 1e-12;
  EXPECT_FALSE(scene_specs_equal(spec, changed));
  changed = back;
  changed.reward.touch_picks_ripe = false;
  EXPECT_FALSE(scene_specs_equal(spec, changed));
  // Saving twice gives the same text.
  EXPECT_EQ(scene_to_toml(back), scene_to_toml(spec));
}

TEST(SceneFile, SaveIntoAMissingFolderFails) {
  SceneSpec spec;
  EXPECT_THROW(save_scene(spec, "/nonexistent-folder-fragaria/x.toml"), std::runtime_error);
}

TEST(SceneFile, UnknownKeysAreReportedWithTheirPath) {
  TempDir dir;
  const auto problems = problems_of(dir, "colour = \"red\"\n" + std::string(kMinimal) + R"(
[[fruits]]
positon_m = [0.6, 0.1, 0.3]
[ridge]
hieght_m = 0.2
[grasp]
radius = 0.1
)");
  EXPECT_EQ(problems.size(), 4u);
  const auto p = only_problem_at(problems, "fruits[1].positon_m");
  EXPECT_EQ(p.value, "[0.6, 0.1, 0.3]");
  EXPECT_NE(p.message.find("unknown key"), std::string::npos);
  EXPECT_NE(p.message.find("position_m"), std::string::npos);  // says what is known there
  EXPECT_EQ(p.file, (dir.path() / "scene.toml").string());
  EXPECT_EQ(p.line, 8);
  EXPECT_EQ(only_problem_at(problems, "colour").line, 1);
  only_problem_at(problems, "ridge.hieght_m");
  only_problem_at(problems, "grasp.radius");
}

TEST(SceneFile, WrongTypesAreReportedWithValueAndExpectation) {
  TempDir dir;
  const auto problems = problems_of(dir, R"(
[physics]
substeps_per_action = 4.5
[robot]
home_joints = [0, 0, "x"]
[[fruits]]
position_m = [0.6, 0.0]
orientation = [1, 0, 0]
ripe = "yes"
[[fruits]]
diameter_m = "big"
stalk_attachment = "glued"
[reward]
delta1 = "a hundred"
[randomisation]
fruit_offset_m = 0.05
)");
  auto p = only_problem_at(problems, "fruits[1].diameter_m");
  EXPECT_EQ(p.value, "\"big\"");
  EXPECT_EQ(p.message, "expected a number, got a string");
  p = only_problem_at(problems, "fruits[0].position_m");
  EXPECT_NE(p.message.find("3 numbers"), std::string::npos);
  p = only_problem_at(problems, "fruits[0].orientation");
  EXPECT_NE(p.message.find("[w, x, y, z]"), std::string::npos);
  p = only_problem_at(problems, "fruits[0].ripe");
  EXPECT_NE(p.message.find("true or false"), std::string::npos);
  p = only_problem_at(problems, "fruits[1].stalk_attachment");
  EXPECT_EQ(p.value, "\"glued\"");
  p = only_problem_at(problems, "physics.substeps_per_action");
  EXPECT_EQ(p.value, "4.5");
  EXPECT_EQ(p.message, "expected an integer, got a float");
  only_problem_at(problems, "robot.home_joints");
  only_problem_at(problems, "reward.delta1");
  only_problem_at(problems, "randomisation.fruit_offset_m");
  EXPECT_EQ(problems.size(), 9u);
}

TEST(SceneFile, MissingFilesAreResolvedFromTheSceneFolder) {
  TempDir dir;
  dir.write("sub/meshes/here.stl", "solid x\nendsolid x\n");
  dir.write("sub/robots/panda.urdf", "<robot/>");
  const auto file = dir.write("sub/scene.toml", R"(
[robot]
urdf = "robots/panda.urdf"
[[fruits]]
position_m = [0.6, 0.0, 0.3]
mesh = { path = "meshes/here.stl" }
[[fruits]]
position_m = [0.6, 0.1, 0.3]
mesh = { path = "meshes/missing.obj", scale = [1, 1, 1] }
[[leaves]]
mesh = { scale = [1, 1, 1] }
)");
  std::vector<SceneProblem> problems;
  try {
    load_scene(file);
  } catch (const SceneFileError& e) {
    problems = e.problems();
  }
  ASSERT_EQ(problems.size(), 2u);
  auto p = only_problem_at(problems, "fruits[1].mesh.path");
  EXPECT_EQ(p.value, "\"meshes/missing.obj\"");
  EXPECT_NE(p.message.find((dir.path() / "sub/meshes/missing.obj").string()), std::string::npos);
  p = only_problem_at(problems, "leaves[0].mesh.path");
  EXPECT_NE(p.message.find("missing"), std::string::npos);

  // The robot file too.
  const auto no_robot = dir.write("elsewhere/scene.toml", kMinimal);
  try {
    load_scene(no_robot);
    ADD_FAILURE() << "a missing URDF must be a problem";
  } catch (const SceneFileError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].key_path, "robot.urdf");
    EXPECT_EQ(e.problems()[0].value, "\"robots/panda.urdf\"");
  }
}

TEST(SceneFile, AllProblemsOfAFileInLineOrder) {
  TempDir dir;
  // A missing mesh does not stop the check; a problem of the check gets its key's line.
  const auto file = dir.write("scene.toml", R"([[fruits]]
position_m = [0.6, 0.0, 0.3]
orientation = [2.0, 0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.2, 0.3]
mesh = { path = "nowhere.obj" }
[[leaves]]
width_m = 0.0
)");
  const auto problems = scene_file_problems(file);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].key_path, "fruits[0].orientation");
  EXPECT_EQ(problems[0].line, 3);
  EXPECT_EQ(problems[1].key_path, "fruits[1].mesh.path");
  EXPECT_EQ(problems[1].line, 6);
  EXPECT_EQ(problems[2].key_path, "leaves[0].width_m");
  EXPECT_EQ(problems[2].line, 8);
  EXPECT_EQ(problems[0].to_string(), file.string() +
                                         ":3: fruits[0].orientation = [2.0, 0.0, 0.0, 0.0]: "
                                         "expected a unit quaternion [w, x, y, z] (its norm is 2)");
  EXPECT_TRUE(
      scene_file_problems(dir.copy(testing::source_dir() / "scenes/eight.toml", "e.toml")).empty());
}

TEST(SceneFile, SyntaxErrorsNameFileLineAndColumn) {
  TempDir dir;
  const auto problems = problems_of(dir, "name = \"x\"\n[[fruits]]\nposition_m = [0.6, 0.0,\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].file.rfind((dir.path() / "scene.toml").string() + ":", 0), 0u)
      << problems[0].file;
  EXPECT_NE(problems[0].file.find(":3:"), std::string::npos) << problems[0].file;
  EXPECT_NE(problems[0].message.find("TOML syntax"), std::string::npos);
}

TEST(SceneFile, UnreadableFileIsBadInput) {
  try {
    load_scene("/nonexistent-folder-fragaria/scene.toml");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder-fragaria/scene.toml"),
              std::string::npos);
  }
}

TEST(SceneFile, TheCheckReadsTheFilesTheSceneNames) {
  // Files that exist but cannot be used: the command's check reads them as the world will.
  TempDir dir;
  dir.write("robots/broken.urdf", "garbage");
  dir.write("meshes/bad.obj", "garbage binary ###\n");
  const auto file =
      dir.write("scene.toml", std::string(kMinimal) + R"(mesh = { path = "meshes/bad.obj" }
[robot]
urdf = "robots/broken.urdf"
)");
  const auto problems = scene_file_problems(file);
  ASSERT_EQ(problems.size(), 2u) << (problems.empty() ? "" : problems[0].to_string());
  EXPECT_EQ(problems[0].key_path, "fruits[0].mesh.path");
  EXPECT_EQ(problems[0].value, "\"meshes/bad.obj\"");
  EXPECT_EQ(problems[1].key_path, "robot.urdf");
  EXPECT_EQ(problems[1].line, 7);
  EXPECT_NE(problems[1].message.find("not a valid URDF"), std::string::npos) << problems[1].message;
  // A folder given as the scene is named as such.
  const auto folder = scene_file_problems(dir.path());
  ASSERT_EQ(folder.size(), 1u);
  EXPECT_NE(folder[0].message.find("is a folder, not a scene file"), std::string::npos);
}

TEST(SceneCheck, ValuesThePhysicsWouldTurnIntoNaN) {
  TempDir dir;
  const auto problems = problems_of(dir, std::string(kMinimal) + R"(mass_kg = 1e308
[physics]
timestep_s = 1e308
gravity_mps2 = [0.0, 0.0, -1e308]
)");
  EXPECT_EQ(only_problem_at(problems, "physics.timestep_s").message, "expected at most 1");
  EXPECT_NE(only_problem_at(problems, "physics.gravity_mps2").message.find("at most 100 m/s^2"),
            std::string::npos);
  EXPECT_EQ(only_problem_at(problems, "fruits[0].mass_kg").message, "expected at most 100");
  EXPECT_EQ(problems.size(), 3u);
}

TEST(SceneCheck, SizesQuaternionsAndRanges) {
  TempDir dir;
  const auto problems = problems_of(dir, R"(
[physics]
timestep_s = 0.0
[robot]
home_joints = [0, 0, 0, -2.5, 0, 3]
[ridge]
height_m = -0.1
[[fruits]]
position_m = [0.6, 0.0, 0.3]
orientation = [1.0, 0.0, 0.0, 0.1]
[[fruits]]
position_m = [0.6, 0.2, 0.3]
diameter_m = -0.03
[[leaves]]
width_m = -0.01
[randomisation]
layout_y_min_m = 0.3
layout_y_max_m = -0.3
fruit_offset_m = [0.05, -0.01, 0.05]
[grasp]
angle_error_limit_rad = 4.0
)");
  auto p = only_problem_at(problems, "fruits[0].orientation");
  EXPECT_EQ(p.value, "[1.0, 0.0, 0.0, 0.1]");
  EXPECT_NE(p.message.find("unit quaternion"), std::string::npos);
  p = only_problem_at(problems, "fruits[1].diameter_m");
  EXPECT_EQ(p.value, "-0.03");
  only_problem_at(problems, "leaves[0].width_m");
  only_problem_at(problems, "ridge.height_m");
  only_problem_at(problems, "physics.timestep_s");
  only_problem_at(problems, "robot.home_joints");
  only_problem_at(problems, "randomisation.layout_y_max_m");
  only_problem_at(problems, "randomisation.fruit_offset_m");
  only_problem_at(problems, "grasp.angle_error_limit_rad");
  EXPECT_EQ(problems.size(), 9u);
}

TEST(SceneCheck, HomePoseOutsideTheJointLimits) {
  TempDir dir;
  const auto problems = problems_of(dir, std::string(kMinimal) + R"(
[robot]
home_joints = [0, 0, 0, 0.5, 0, 3, 0.75]
)");
  const auto p = only_problem_at(problems, "robot.home_joints[3]");
  EXPECT_EQ(p.value, "0.5");
}

TEST(SceneCheck, FruitInsideTheRidge) {
  TempDir dir;
  // The default ridge: centre (0.78, 0.2, 0.14), bottom 0.30 wide, top 0.16, 0.28 high.
  // Its near flank passes x = 0.63 + 0.25 z; at z = 0.1 it is at x = 0.655.
  const auto problems = problems_of(dir, R"(
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
ripe = false
position_m = [0.78, 0.2, 0.14]
[[fruits]]
position_m = [0.66, 0.0, 0.1]
[[fruits]]
position_m = [0.62, 0.0, 0.1]
[[fruits]]
position_m = [0.6, 0.3, 0.1]
)");
  // fruits[2]: 0.035 m before the flank horizontally, 0.034 m normal to it: clear of 0.02.
  // fruits[3]: 0.055 m before it.
  ASSERT_EQ(problems.size(), 2u) << problems[0].to_string();
  auto p = only_problem_at(problems, "fruits[0].position_m");
  EXPECT_EQ(p.value, "[0.78, 0.2, 0.14]");
  EXPECT_NE(p.message.find("inside the ridge"), std::string::npos);
  only_problem_at(problems, "fruits[1].position_m");
}

TEST(SceneCheck, RidgeFlankIsWhereTheRidgeMeshPutsIt) {
  // A 6 mm fruit (the smallest plausible berry is 5 mm) just outside / just inside the
  // middle of the near flank of the default ridge as make_ridge builds it, placed at the
  // ridge's centre.
  const RidgeSpec ridge;
  const TriangleMesh mesh =
      make_ridge(ridge.bottom_width_m, ridge.top_width_m, ridge.height_m, ridge.length_m);
  Eigen::Vector3d bottom_near(1e9, 0, 0), top_near(1e9, 0, 0);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d w = ridge.center_m + v.cast<double>();
    if (v.z() < 0 && w.x() < bottom_near.x()) bottom_near = w;
    if (v.z() > 0 && w.x() < top_near.x()) top_near = w;
  }
  Eigen::Vector3d middle = 0.5 * (bottom_near + top_near);
  middle.y() = ridge.center_m.y();  // halfway along the ridge
  const Eigen::Vector3d along = (top_near - bottom_near).normalized();
  const Eigen::Vector3d outward = Eigen::Vector3d(-along.z(), 0, along.x()).normalized();
  ASSERT_LT(outward.x(), 0.0);  // the near flank faces the robot
  for (const double distance : {0.0035, 0.0025}) {
    SceneSpec spec;
    spec.source_path = "flank";
    spec.robot.urdf = "";
    spec.randomisation.fruit_offset_m.setZero();
    FruitSpec f;
    f.diameter_m = f.length_m = 0.006;
    f.position_m = middle + distance * outward;
    spec.fruits.push_back(f);
    const auto problems = check_scene(spec);
    if (distance > 0.003) {
      EXPECT_TRUE(problems.empty()) << problems.front().to_string();
    } else {
      ASSERT_EQ(problems.size(), 1u);
      EXPECT_NE(problems[0].message.find("inside the ridge"), std::string::npos);
    }
  }
}

TEST(SceneCheck, RandomisationCanPushAFruitIntoTheRidge) {
  TempDir dir;
  const auto problems = problems_of(dir, R"(
[randomisation]
fruit_offset_m = [0.05, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.0, 0.1]
)");
  // At x = 0.65 it is 0.005 m before the flank (x = 0.655 at z = 0.1).
  const auto p = only_problem_at(problems, "fruits[0].position_m");
  EXPECT_NE(p.message.find("randomisation can move the fruit into the ridge"), std::string::npos);
}

TEST(SceneCheck, RipeFruitOutOfReach) {
  TempDir dir;
  // Shoulder at (0, 0, 0.533). (0.9, 0, 0.3) is 0.9297 m away; (0.8, 0, 0.4) is 0.8110 m,
  // but with +-0.05 offsets its corner (0.85, 0.05, 0.35) is 0.8703 m away.
  // The unripe one is far but not a target.
  const auto problems = problems_of(dir, R"(
[ridge]
enabled = false
[[fruits]]
position_m = [0.9, 0.0, 0.3]
[[fruits]]
position_m = [0.8, 0.0, 0.4]
[[fruits]]
ripe = false
position_m = [1.5, 0.0, 0.3]
[[fruits]]
position_m = [0.7, 0.0, 0.4]
)");
  ASSERT_EQ(problems.size(), 2u);
  auto p = only_problem_at(problems, "fruits[0].position_m");
  EXPECT_NE(p.message.find("out of the arm's reach: 0.9297 m"), std::string::npos) << p.message;
  p = only_problem_at(problems, "fruits[1].position_m");
  EXPECT_NE(p.message.find("randomisation can move the fruit out of the arm's reach"),
            std::string::npos);
  // Layout redraws widen the y range that must be reachable.
  const auto redrawn = problems_of(dir, R"(
[ridge]
enabled = false
[randomisation]
redraw_layout_y = true
layout_y_min_m = -0.6
layout_y_max_m = 0.6
[[fruits]]
position_m = [0.6, 0.0, 0.3]
)");
  only_problem_at(redrawn, "fruits[0].position_m");
}

TEST(SceneCheck, OverlappingFruit) {
  TempDir dir;
  // Upright fruit 0.03 wide and 0.04 long: side by side they need 0.03 between centres,
  // one above the other 0.04.
  const auto problems = problems_of(dir, R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
[[fruits]]
position_m = [0.6, 0.031, 0.3]
[[fruits]]
position_m = [0.6, 0.055, 0.3]
[[fruits]]
position_m = [0.6, 0.1, 0.3]
[[fruits]]
position_m = [0.6, 0.1, 0.339]
)");
  ASSERT_EQ(problems.size(), 2u);
  auto p = only_problem_at(problems, "fruits[2].position_m");
  EXPECT_NE(p.message.find("overlaps fruits[1]"), std::string::npos);
  p = only_problem_at(problems, "fruits[4].position_m");
  EXPECT_NE(p.message.find("overlaps fruits[3]"), std::string::npos);
}

TEST(SceneCheck, TheAuthorsWorldsKeys) {
  TempDir dir;
  const auto problems = problems_of(dir, R"(
[robot]
finger_point_m = [0.0, 0.5, 0.0]
servo_gain_per_s = 0.0
servo_torque_nm = -1.0
[[fruits]]
position_m = [0.6, 0.0, 0.3]
target_offset_m = [3.0, 0.0, 0.0]
stalk_attachment = "pendulum"
stalk_path_m = [[0.0, 0.0, 0.02]]
[[boxes]]
size_m = [0.1, 0.0, 0.1]
[randomisation]
layout_per_run = true
redraw_layout_y = true
)");
  EXPECT_NE(only_problem_at(problems, "robot.finger_point_m").message.find("within 0.2 m"),
            std::string::npos);
  EXPECT_EQ(only_problem_at(problems, "robot.servo_gain_per_s").message, "expected a size > 0");
  EXPECT_NE(only_problem_at(problems, "robot.servo_torque_nm").message.find("[0, 10000]"),
            std::string::npos);
  EXPECT_NE(only_problem_at(problems, "fruits[0].target_offset_m").message.find("within 2 m"),
            std::string::npos);
  bool two_points = false, fixed = false;
  for (const auto& p : problems) {
    if (p.key_path != "fruits[0].stalk_path_m") continue;
    two_points = two_points || p.message == "expected at least 2 points";
    fixed = fixed || p.message.find("stalk_attachment = \"fixed\"") != std::string::npos;
  }
  EXPECT_TRUE(two_points);
  EXPECT_TRUE(fixed);
  EXPECT_EQ(only_problem_at(problems, "boxes[0].size_m").message, "expected a size > 0");
  EXPECT_NE(only_problem_at(problems, "randomisation.layout_per_run").message.find("at most one"),
            std::string::npos);
  // A stalk path that is not a list of points is a type problem.
  const auto typed = problems_of(dir, std::string(kMinimal) + "stalk_path_m = [1.0, 2.0]\n");
  EXPECT_NE(only_problem_at(typed, "fruits[0].stalk_path_m").message.find("an array of points"),
            std::string::npos);
}

// With a layout drawn per run and not kept apart, the ripe fruit may overlap (the authors'
// plants do) and their places in the file are not used: no overlap problem for them.
TEST(SceneCheck, DrawnLayoutsMayOverlap) {
  TempDir dir;
  const std::string two = R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
[[fruits]]
position_m = [0.6, 0.01, 0.3]
)";
  EXPECT_FALSE(problems_of(dir, two).empty());
  EXPECT_TRUE(problems_of(dir, two + "[randomisation]\nlayout_per_run = true\n"
                                     "layout_keep_apart = false\n")
                  .empty());
  EXPECT_FALSE(problems_of(dir, two + "[randomisation]\nlayout_per_run = true\n").empty());
}

// ---- The check of meshes as loaded ---------------------------------------------------

// A box mesh [lo, hi] (metres, z up) written as OBJ.
std::string box_obj(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::string out;
  for (const auto& c : testing::box_corners({lo, hi}))
    out += "v " + testing::number(c.x()) + " " + testing::number(c.y()) + " " +
           testing::number(c.z()) + "\n";
  for (const auto& t : testing::box_triangles())
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  return out;
}

std::vector<SceneProblem> file_problems(const TempDir& dir, const std::string& text) {
  return scene_file_problems(dir.write("scene.toml", text));
}

std::string all_of(const std::vector<SceneProblem>& problems) {
  std::string s;
  for (const auto& p : problems) s += p.to_string() + "\n";
  return s;
}

// A ridge mesh is measured as loaded: a flat block behind the fruit is fine where the
// default prism's numbers would hold the fruit, and a block around the fruit is not.
TEST(SceneCheckMeshes, RidgeMeshInsideAndOutside) {
  TempDir dir;
  // A ridge block from x = 0.7 to 1.0, z from 0 to 0.28, centred at the ridge's centre.
  dir.write("meshes/ridge.obj", box_obj({-0.15, -0.7, -0.14}, {0.15, 0.7, 0.14}));
  const std::string scene = R"(
[ridge]
center_m = [0.85, 0.2, 0.14]
bottom_width_m = 1.0
top_width_m = 1.0
mesh = { path = "meshes/ridge.obj" }
[[fruits]]
position_m = [0.6, 0.0, 0.2]
)";
  EXPECT_TRUE(file_problems(dir, scene).empty()) << all_of(file_problems(dir, scene));
  // The same block around the fruit swallows every one: each centre is in the ridge's mesh
  // (the prism's keys, 0.3 m wide at x = 0.6, would not hold the one at x = 0.72).
  const auto problems = file_problems(dir, R"(
[ridge]
center_m = [0.6, 0.0, 0.2]
mesh = { path = "meshes/ridge.obj" }
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.0, 0.2]
[[fruits]]
position_m = [0.72, 0.3, 0.25]
[[fruits]]
ripe = false
position_m = [0.55, -0.4, 0.15]
)");
  ASSERT_EQ(problems.size(), 3u) << all_of(problems);
  for (int i = 0; i < 3; ++i) {
    const auto p = only_problem_at(problems, "fruits[" + std::to_string(i) + "].position_m");
    EXPECT_NE(p.message.find("inside the ridge: its centre is in the ridge's mesh"),
              std::string::npos)
        << p.message;
  }
  // Just touching: the fruit's body reaches 1.5 cm into the block (its centre outside).
  const auto touching = file_problems(dir, R"(
[ridge]
center_m = [0.85, 0.2, 0.14]
mesh = { path = "meshes/ridge.obj" }
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.695, 0.0, 0.2]
)");
  ASSERT_EQ(touching.size(), 1u) << all_of(touching);
  EXPECT_NE(touching[0].message.find("reaches into"), std::string::npos);
  // And the randomisation can move a fruit 4 cm in front of the block into it.
  const auto moves = file_problems(dir, R"(
[ridge]
center_m = [0.85, 0.2, 0.14]
mesh = { path = "meshes/ridge.obj" }
[[fruits]]
position_m = [0.66, 0.0, 0.2]
)");
  ASSERT_EQ(moves.size(), 1u) << all_of(moves);
  EXPECT_NE(moves[0].message.find("randomisation can move the fruit into the ridge"),
            std::string::npos);
}

// A fruit mesh 5 m under the floor, a 20 cm berry, a mesh far from its target point.
TEST(SceneCheckMeshes, UndergroundOversizedAndMisplacedFruit) {
  TempDir dir;
  dir.write("meshes/berry.obj", box_obj({-0.015, -0.015, -0.02}, {0.015, 0.015, 0.02}));
  dir.write("meshes/big.obj", box_obj({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}));
  const auto deep = file_problems(dir, R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
[[fruits]]
ripe = false
position_m = [0.6, 0.3, 0.3]
mesh = { path = "meshes/berry.obj", origin_m = [0.0, 0.0, -5.3] }
)");
  bool underground = false;
  for (const auto& p : deep)
    underground = underground || p.message.find("underground") != std::string::npos;
  EXPECT_TRUE(underground) << all_of(deep);
  const auto big = file_problems(dir, R"(
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.0, 0.3]
mesh = { path = "meshes/big.obj" }
)");
  // (Its hull's lower corners also reach into the default ridge, which at z = 0.2 begins at
  // x = 0.68.)
  EXPECT_NE(only_problem_at(big, "fruits[0].mesh.scale").message.find("a fruit 0.2 m across"),
            std::string::npos)
      << all_of(big);
  // A procedural berry of 20 cm is refused as well, by its keys.
  const auto wide = problems_of(dir, R"(
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.0, 0.3]
diameter_m = 0.2
)");
  EXPECT_NE(only_problem_at(wide, "fruits[0].diameter_m").message.find("a fruit 0.2 m across"),
            std::string::npos);
  // The same mesh read in millimetres is a 0.2 mm speck: also refused.
  const auto speck = file_problems(dir, R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
mesh = { path = "meshes/big.obj", units = "mm" }
)");
  ASSERT_EQ(speck.size(), 1u) << all_of(speck);
  EXPECT_NE(speck[0].message.find("0.0002 m across"), std::string::npos) << speck[0].message;
  const auto far = file_problems(dir, R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
mesh = { path = "meshes/berry.obj", origin_m = [0.0, 0.8, 0.0] }
)");
  bool misplaced = false;
  for (const auto& p : far)
    misplaced = misplaced || p.message.find("from the fruit's target point") != std::string::npos;
  EXPECT_TRUE(misplaced) << all_of(far);
  // A well placed berry mesh passes.
  EXPECT_TRUE(file_problems(dir, R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
mesh = { path = "meshes/berry.obj" }
)")
                  .empty());
}

// A mesh written as OBJ from its vertices and triangles (1-based in the file).
std::string obj(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& f) {
  std::string out;
  for (const auto& p : v)
    out += "v " + testing::number(p.x()) + " " + testing::number(p.y()) + " " +
           testing::number(p.z()) + "\n";
  for (const auto& t : f)
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
           std::to_string(t[2] + 1) + "\n";
  return out;
}

TEST(ConvexHull, VerticesAndEdgePointsOfACube) {
  std::vector<Eigen::Vector3f> points;
  for (const auto& c : testing::box_corners({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3)}))
    points.push_back(c.cast<float>());
  points.push_back({0.5f, 1.0f, 1.5f});  // inside
  points.push_back({0.5f, 1.0f, 0.0f});  // on a face
  const ConvexHull hull = convex_hull(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.edge_points.size(), 12u * 3u);  // three points on each of its 12 edges
  for (const auto& p : hull.edge_points) {
    // On an edge: two of the three coordinates at the box's limits.
    int on = 0;
    for (int k = 0; k < 3; ++k) {
      const float hi = static_cast<float>(k + 1);
      on += std::abs(p[k]) < 1e-6f || std::abs(p[k] - hi) < 1e-6f;
    }
    EXPECT_EQ(on, 2) << p.transpose();
  }
  // A flat square keeps its points and has no edge points.
  const std::vector<Eigen::Vector3f> flat{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 0}};
  const ConvexHull square = convex_hull(flat);
  EXPECT_EQ(square.vertices.size(), 5u);
  EXPECT_TRUE(square.edge_points.empty());
}

// A body with a mesh is measured by its mesh's convex hull, not by its bounds: a cone (a
// berry's shape, tip down) beside the ridge and a turned octahedron above the floor.
TEST(SceneCheckMeshes, MeasuredByTheConvexHullNotTheBounds) {
  TempDir dir;
  // Tip at z = -0.02, a 3 cm square top at z = +0.02: at height z its half width is
  // 0.015 (z + 0.02) / 0.04.
  dir.write("meshes/cone.obj",
            obj({{0, 0, -0.02}, {-0.015, -0.015, 0.02}, {0.015, -0.015, 0.02},
                 {0.015, 0.015, 0.02}, {-0.015, 0.015, 0.02}},
                {{0, 2, 1}, {0, 3, 2}, {0, 4, 3}, {0, 1, 4}, {1, 2, 3}, {1, 3, 4}}));
  // The ridge block from x = 0.7 to 1.0 with its top at z = 0.28.
  dir.write("meshes/ridge.obj", box_obj({-0.15, -0.7, -0.14}, {0.15, 0.7, 0.14}));
  auto beside = [&](const std::string& x) {
    return file_problems(dir, R"(
[ridge]
center_m = [0.85, 0.2, 0.14]
mesh = { path = "meshes/ridge.obj" }
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [)" + x + R"(, 0.0, 0.27]
mesh = { path = "meshes/cone.obj" }
)");
  };
  // Centre at x = 0.686: its bounds reach x = 0.701, into the block, but at the block's top
  // (z = 0.28, where the cone is 2.25 cm wide) the cone reaches x = 0.69725 only.
  EXPECT_TRUE(beside("0.686").empty()) << all_of(beside("0.686"));
  // At x = 0.694 the cone's side crosses the block's face (at z = 0.27 it reaches 0.7015),
  // while every vertex of the cone is outside: found by the points along the hull's edges.
  const auto into = beside("0.694");
  ASSERT_EQ(into.size(), 1u) << all_of(into);
  EXPECT_NE(into[0].message.find("its body (its mesh as loaded) reaches into"), std::string::npos)
      << into[0].message;

  // An octahedron of radius 2 cm turned 45 degrees about x: its lowest vertex is
  // 0.02 sin 45 = 1.414 cm below its centre (its turned bounds would reach 2.83 cm).
  dir.write("meshes/octahedron.obj",
            obj({{0.02, 0, 0}, {-0.02, 0, 0}, {0, 0.02, 0}, {0, -0.02, 0}, {0, 0, 0.02}, {0, 0, -0.02}},
                {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}));
  auto above_floor = [&](const std::string& z) {
    return file_problems(dir, R"(
[ridge]
enabled = false
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.0, )" + z + R"(]
orientation = [0.9238795325112867, 0.3826834323650898, 0.0, 0.0]
mesh = { path = "meshes/octahedron.obj" }
)");
  };
  EXPECT_TRUE(above_floor("0.02").empty()) << all_of(above_floor("0.02"));
  const auto under = above_floor("0.01");
  ASSERT_EQ(under.size(), 1u) << all_of(under);
  EXPECT_NE(under[0].message.find("reaches under the floor: its lowest point (its mesh as "
                                  "loaded) is 0.004142 m below"),
            std::string::npos)
      << under[0].message;
  // Two such octahedra 3.2 cm apart along y are apart: each reaches 1.414 cm along y,
  // though their turned bounds (2.83 cm each) would overlap.
  const auto pair = file_problems(dir, R"(
[ridge]
enabled = false
[randomisation]
fruit_offset_m = [0.0, 0.0, 0.0]
[[fruits]]
position_m = [0.6, 0.0, 0.3]
orientation = [0.9238795325112867, 0.3826834323650898, 0.0, 0.0]
mesh = { path = "meshes/octahedron.obj" }
[[fruits]]
position_m = [0.6, 0.032, 0.3]
orientation = [0.9238795325112867, 0.3826834323650898, 0.0, 0.0]
mesh = { path = "meshes/octahedron.obj" }
)");
  EXPECT_TRUE(pair.empty()) << all_of(pair);
}

// Overlaps stay linear in the number of fruit: grouped per fruit (three named, "and more"),
// the first 20 fruit listed and the rest counted in one line.
TEST(SceneCheckMeshes, ThousandsOfOverlappingFruitAreReportedInAFewLines) {
  TempDir dir;
  dir.write("meshes/berry.obj", box_obj({-0.015, -0.015, -0.02}, {0.015, 0.015, 0.02}));
  std::string text = "[randomisation]\nfruit_offset_m = [0.0, 0.0, 0.0]\n";
  for (int i = 0; i < 2000; ++i)
    text += "[[fruits]]\nposition_m = [0.6, " + testing::number(0.0001 * (i % 7)) +
            ", 0.3]\nmesh = { path = \"meshes/berry.obj\" }\n";
  const auto problems = file_problems(dir, text);
  ASSERT_EQ(problems.size(), 21u) << all_of(problems);
  EXPECT_NE(problems[1].message.find("overlaps fruits[0]"), std::string::npos);
  EXPECT_NE(problems[5].message.find(" and more"), std::string::npos) << problems[5].message;
  EXPECT_EQ(problems.back().key_path, "fruits[21].mesh");
  EXPECT_NE(problems.back().message.find("and 1979 more fruit from this one on overlap"),
            std::string::npos)
      << problems.back().message;
  // 20,000 procedural fruit, all in one place, through the check without mesh files.
  SceneSpec spec;
  spec.source_path = "many";
  spec.randomisation.fruit_offset_m.setZero();
  spec.fruits.assign(20000, FruitSpec{});
  const auto many = check_scene(spec);
  EXPECT_EQ(many.size(), 21u);
  EXPECT_NE(many.back().message.find("and 19979 more"), std::string::npos);
}

TEST(SceneCheckMeshes, MeshKeysParseAndWriteBack) {
  TempDir dir;
  dir.write("meshes/berry.obj", box_obj({-0.015, -0.015, -0.02}, {0.015, 0.015, 0.02}));
  const auto problems = problems_of(dir, R"(
[floor]
mesh = { path = "meshes/berry.obj", units = "inch", up_axis = "w" }
[[fruits]]
position_m = [0.6, 0.0, 0.3]
stalk_mesh = { path = "meshes/berry.obj", colour = [1.5, 0.0, 0.0] }
)");
  EXPECT_NE(only_problem_at(problems, "floor.mesh.units").message.find("\"cm\""),
            std::string::npos);
  EXPECT_NE(only_problem_at(problems, "floor.mesh.up_axis").message.find("\"-z\""),
            std::string::npos);
  EXPECT_NE(only_problem_at(problems, "fruits[0].stalk_mesh.colour").message.find("[0, 1]"),
            std::string::npos);
  // A rotation within the body must be a unit quaternion (checked once the file parses).
  const auto turned = problems_of(dir, R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
stalk_mesh = { path = "meshes/berry.obj", orientation = [2.0, 0.0, 0.0, 0.0] }
)");
  EXPECT_NE(only_problem_at(turned, "fruits[0].stalk_mesh.orientation").message.find("unit"),
            std::string::npos);
  // Every key round trips.
  SceneSpec spec = load_scene(dir.write("ok.toml", R"(
[floor]
mesh = { path = "meshes/berry.obj", units = "cm", up_axis = "y", orientation = [0.0, 0.0, 0.0, 1.0] }
[[fruits]]
position_m = [0.6, 0.0, 0.3]
stalk_mesh = { path = "meshes/berry.obj", colour = [0.2, 0.6, 0.1], up_axis = "-x" }
mesh = { path = "meshes/berry.obj", units = "mm", scale = [10.0, 10.0, 10.0] }
)"));
  EXPECT_EQ(spec.floor.mesh->units, MeshUnits::Centimetre);
  EXPECT_EQ(spec.floor.mesh->up, MeshUp::PlusY);
  EXPECT_EQ(spec.fruits[0].stalk_mesh->up, MeshUp::MinusX);
  ASSERT_TRUE(spec.fruits[0].stalk_mesh->colour.has_value());
  const auto saved = dir.path() / "saved.toml";
  save_scene(spec, saved);
  EXPECT_TRUE(scene_specs_equal(spec, load_scene(saved))) << scene_to_toml(spec);
}

TEST(SceneCheck, NoRipeFruit) {
  TempDir dir;
  const auto problems = problems_of(dir, "[[fruits]]\nripe = false\n");
  only_problem_at(problems, "fruits");
}

TEST(SceneCheck, ProblemsFormatAsFileKeyValueMessage) {
  const SceneProblem p{"a.toml", "fruits[2].position_m", "[1, 2, 3]", "out of reach"};
  EXPECT_EQ(p.to_string(), "a.toml: fruits[2].position_m = [1, 2, 3]: out of reach");
  const SceneFileError e({p, {"a.toml:3:4", "", "", "TOML syntax: x"}});
  EXPECT_STREQ(
      e.what(),
      "a.toml: fruits[2].position_m = [1, 2, 3]: out of reach\na.toml:3:4: TOML syntax: x");
}

// `fragaria scene check` on fixture files of tests/data/scenes (if the executable is built).
TEST(SceneCheckCommand, ExitCodesAndOutput) {
  const std::string binary = FRAGARIA_BINARY;
  if (binary.empty() || !std::filesystem::exists(binary)) GTEST_SKIP() << "fragaria not built";
  TempDir dir;
  const auto run = [&](const std::filesystem::path& file, std::string& out) {
    const auto out_file = dir.path() / "out.txt";
    const std::string command =
        binary + " scene check '" + file.string() + "' > '" + out_file.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream in(out_file);
    std::stringstream text;
    text << in.rdbuf();
    out = text.str();
    return WEXITSTATUS(status);
  };
  std::string out;
  const auto four = dir.copy(testing::source_dir() / "scenes/four.toml", "four.toml");
  EXPECT_EQ(run(four, out), 0) << out;
  EXPECT_NE(out.find("ok: scene \"four\", 4 ripe and 2 unripe fruit, 4 leaves"), std::string::npos)
      << out;
  const auto bad =
      dir.copy(testing::source_dir() / "tests/data" / "scenes/bad_values.toml", "bad_values.toml");
  EXPECT_EQ(run(bad, out), 2) << out;
  EXPECT_NE(out.find(bad.string() + ":18: fruits[1].position_m = [0.78, 0.2, 0.14]: the fruit is "
                                    "inside the ridge"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(bad.string() + ":22: leaves[0].length_m = -0.08: expected a size > 0"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("3 problems"), std::string::npos) << out;
  const auto unknown = dir.copy(testing::source_dir() / "tests/data" / "scenes/unknown_key.toml",
                                "unknown_key.toml");
  EXPECT_EQ(run(unknown, out), 2) << out;
  EXPECT_NE(out.find("fruits[0].colour = \"red\": unknown key"), std::string::npos) << out;
  EXPECT_EQ(run(dir.path() / "nothing-here.toml", out), 2) << out;
}

}  // namespace
}  // namespace fragaria::sim
