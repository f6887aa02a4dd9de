// SceneSpec: the static description of a picking scene, as a scene file (TOML)
// states it. Plain values, no Bullet: this is what the layout editor edits, what
// is saved, and what each reset randomises from. The World is built from it.
// Lengths in metres, angles in radians, masses in kilograms, world frame z up.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "sim/task_params.h"

namespace fragaria::sim {

// A mesh file (STL, OBJ, FBX, glTF...) used instead of procedural geometry.
struct MeshRef {
  std::string path;                                 // relative to the scene file
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // per axis, applied first
  Eigen::Vector3d origin_m =
      Eigen::Vector3d::Zero();  // offset of the mesh origin in the body frame
};

struct PhysicsSpec {
  double timestep_s = 1.0 / 120.0;
  int substeps_per_action = 4;
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.8};
};

struct RobotSpec {
  std::string urdf = "robots/panda.urdf";  // relative to the scene file
  Eigen::Vector3d base_position_m{0.0, 0.0, 0.2};
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  std::vector<double> home_joints{0.0, 0.0, 0.0, -2.546, 0.0, 3.0, 0.75};
  double home_finger_opening_m = 0.04;  // each finger
};

struct FloorSpec {
  bool enabled = true;
  double height_m = 0.0;
};

// The soil ridge: a prism of trapezoid cross-section running along its local y, the
// wide face down. Defaults: the paper's ridge "near (0.7, 0.2, 0.3)", placed so that its
// near flank stands just behind the fruit hanging at x = 0.6 (top at z = 0.28).
struct RidgeSpec {
  bool enabled = true;
  Eigen::Vector3d center_m{0.78, 0.2, 0.14};  // centre of the prism's bounding box
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double length_m = 1.4;         // along local y
  double bottom_width_m = 0.30;  // along local x, at local z = -height/2
  double top_width_m = 0.16;     // at local z = +height/2
  double height_m = 0.28;        // along local z
  std::optional<MeshRef> mesh;
};

// How a fruit's stalk holds it.
enum class StalkAttachment {
  Fixed,     // the stalk's upper end is welded to the world: fruit and stalk do not move
  Pendulum,  // the stalk's upper end is a ball joint to the world: the fruit can swing
};

// A strawberry: a body of revolution about its local z axis, tip at local -z (it hangs tip
// down with the identity orientation), the stalk leaving its top (calyx) along local +z.
struct FruitSpec {
  bool ripe = true;                           // ripe fruit are the picking targets
  Eigen::Vector3d position_m{0.6, 0.0, 0.3};  // centre of the fruit body
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double diameter_m = 0.03;  // widest, across local z
  double length_m = 0.04;    // tip to top, along local z
  double mass_kg = 0.02;
  double stalk_length_m = 0.06;  // from the fruit's top to its attachment
  double stalk_radius_m = 0.002;
  StalkAttachment stalk_attachment = StalkAttachment::Fixed;
  std::optional<MeshRef> mesh;

  // Where the stalk meets the fruit's top, and its upper end (the attachment), world frame.
  Eigen::Vector3d stalk_base_m() const {
    return position_m + orientation * Eigen::Vector3d(0.0, 0.0, 0.5 * length_m);
  }
  Eigen::Vector3d stalk_top_m() const {
    return position_m + orientation * Eigen::Vector3d(0.0, 0.0, 0.5 * length_m + stalk_length_m);
  }
  // Radius of a sphere about position_m that holds the fruit body.
  double bounding_radius_m() const { return 0.5 * std::max(diameter_m, length_m); }
};

// A leaf blade: centred at position_m, length along local x, width along local y,
// thickness along local z (the blade's normal).
struct LeafSpec {
  Eigen::Vector3d position_m{0.65, 0.25, 0.28};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double length_m = 0.08;
  double width_m = 0.05;
  double thickness_m = 0.002;
  std::optional<MeshRef> mesh;
};

// What changes at each reset, drawn from the reset's seed.
struct RandomisationSpec {
  Eigen::Vector3d fruit_offset_m{0.05, 0.05, 0.05};  // each fruit moves by U[-o, o] per axis
  double fruit_tilt_rad = 0.0;                       // random tilt of each fruit, up to this
  Eigen::Vector3d leaf_offset_m{0.0, 0.0, 0.0};
  double layout_y_min_m = -0.25;  // layout draw range of the ripe fruit's y
  double layout_y_max_m = 0.25;
  bool redraw_layout_y = false;  // draw the ripe fruit's y anew at each reset
};

struct SceneSpec {
  std::string name;
  std::string source_path;  // the file it was read from, if any
  PhysicsSpec physics;
  RobotSpec robot;
  FloorSpec floor;
  RidgeSpec ridge;
  std::vector<FruitSpec> fruits;
  std::vector<LeafSpec> leaves;
  RandomisationSpec randomisation;
  RewardParams reward;  // [reward]: the task's constants for this scene
  GraspParams grasp;    // [grasp]

  int ripe_count() const {
    int n = 0;
    for (const auto& f : fruits) n += f.ripe ? 1 : 0;
    return n;
  }
};

}  // namespace fragaria::sim
