// SceneSpec: the static description of a picking scene, as a scene file (TOML)
// states it. Plain values, no Bullet: this is what the layout editor edits, what
// is saved, and what each reset randomises from. The World is built from it.
// Lengths in metres, angles in radians, masses in kilograms, world frame z up.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/task_params.h"

namespace fragaria::sim {

// The length unit of a mesh file's coordinates. File: what the file says (FBX's unit scale,
// COLLADA's unit; glTF is in metres), metres for formats that do not say (STL, OBJ, PLY).
enum class MeshUnits : std::uint8_t { File, Metre, Centimetre, Millimetre };

// Which of a mesh file's axes points up (becomes the body's +z). File: what the file says
// (FBX's axis system; glTF and COLLADA are y up), z for formats that do not say.
enum class MeshUp : std::uint8_t { File, PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };

// A mesh file (STL, OBJ, FBX, glTF...) used instead of procedural geometry. A vertex v of the
// file is placed in the body's frame as origin_m + orientation * (scale .* (U A v)), with U
// the unit's metres and A the rotation taking the file's up axis to +z.
struct MeshRef {
  std::string path;                                 // relative to the scene file
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // per axis, after units and up axis
  Eigen::Vector3d origin_m =
      Eigen::Vector3d::Zero();  // offset of the mesh origin in the body frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // within the body
  MeshUnits units = MeshUnits::File;
  MeshUp up = MeshUp::File;
  // One colour (sRGB, 0..1) for the whole mesh, over the file's own materials and vertex
  // colours; none: the file's colours, or the body's kind colour where the file has none.
  std::optional<Eigen::Vector3d> colour = std::nullopt;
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
  // The point of each finger the task measures (distances, heights), in the left finger's
  // link frame; the right finger's is mirrored in its y. Zero: the finger frames (the pad
  // centres of the project's Panda). The authors' PyBullet Panda reported each finger's
  // centre of mass, 2.5 cm back towards the wrist and 1 cm outwards: [0, 0.01, -0.025].
  Eigen::Vector3d finger_point_m = Eigen::Vector3d::Zero();
  // The arm's links collide with one another (PyBullet's default: they do not).
  bool self_collision = true;
  // The joint servo: each joint is driven at servo_gain_per_s times its position error,
  // at most at the joint's velocity limit (servo_velocity_limited) and with at most its
  // URDF effort limit (servo_torque_nm = 0) or servo_torque_nm. The authors' PyBullet
  // position motors: gain 0.1 per physics step (12/s), no velocity limit, 1000 N m.
  double servo_gain_per_s = 60.0;
  bool servo_velocity_limited = true;
  double servo_torque_nm = 0.0;
};

struct FloorSpec {
  bool enabled = true;
  double height_m = 0.0;
  // A ground mesh instead of the infinite plane (placed with its origin at z = height_m);
  // it collides as its triangles.
  std::optional<MeshRef> mesh;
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
  // A bent stalk or branch instead of the straight one: a polyline of capsules of
  // stalk_radius_m through these points (fruit frame, at least two); the first usually
  // where it leaves the fruit. Empty: the straight stalk of stalk_length_m.
  std::vector<Eigen::Vector3d> stalk_path_m;
  // A mesh for the stalk or branch instead of the procedural one, in the fruit frame; it
  // collides as its triangles (fixed) or its convex hull (pendulum).
  std::optional<MeshRef> stalk_mesh;
  // The point the task aims at (the target point: observation, distances, grasp), in the
  // fruit frame relative to position_m. Zero: the fruit's centre. The authors' plants aim
  // at their branch point, 0.2 m above the fruit.
  Eigen::Vector3d target_offset_m = Eigen::Vector3d::Zero();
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
  // The target point, world frame.
  Eigen::Vector3d target_point_m() const { return position_m + orientation * target_offset_m; }
};

// A leaf blade: centred at position_m, length along local x, width along local y,
// thickness along local z (the blade's normal).
struct LeafSpec {
  Eigen::Vector3d position_m{0.65, 0.25, 0.28};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double length_m = 0.08;
  double width_m = 0.05;
  double thickness_m = 0.002;
  // Whether the blade stops the arm. false: it bends out of the way (touching it is still
  // reported and priced); true: a rigid plate, as the authors' leaf meshes were.
  bool rigid = false;
  std::optional<MeshRef> mesh;
};

// A static box (a pedestal, a table): it collides, and touching it costs nothing.
struct BoxSpec {
  Eigen::Vector3d position_m{0.0, 0.0, 0.0};  // centre
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d size_m{0.1, 0.1, 0.1};  // full sizes along local x, y, z
};

// What changes at each reset, drawn from the reset's seed.
struct RandomisationSpec {
  Eigen::Vector3d fruit_offset_m{0.05, 0.05, 0.05};  // each fruit moves by U[-o, o] per axis
  double fruit_tilt_rad = 0.0;                       // random tilt of each fruit, up to this
  Eigen::Vector3d leaf_offset_m{0.0, 0.0, 0.0};
  double layout_y_min_m = -0.25;  // layout draw range of the ripe fruit's y
  double layout_y_max_m = 0.25;
  bool redraw_layout_y = false;  // draw the ripe fruit's y anew at each reset
  // Draw the layout once per run, from the run's seed (the authors' plants: y drawn when the
  // environment is made). Excludes redraw_layout_y.
  bool layout_per_run = false;
  // A layout draw keeps the ripe fruit apart (redrawing a y that would overlap). false: the
  // draws stand as they fall (the authors' plants may overlap).
  bool layout_keep_apart = true;
  // A layout draw hands the drawn places to the ripe fruit nearest-first: the ripe fruit
  // that comes first in the file gets the place whose target point is nearest the world
  // origin (with a fixed pick order, the i-th target is the i-th nearest place).
  bool layout_sorted = false;
  // A reset's offset is redrawn while the fruit would overlap one placed before it.
  // false: every draw stands (the authors' resets).
  bool offset_keep_apart = true;
  // The unripe fruit share one offset, drawn anew after each ripe fruit's and kept from the
  // last draw (the authors' reset loop), instead of one offset each.
  bool unripe_shared_offset = false;
  // Every fruit turns back to the identity orientation at each reset, about its target
  // point, before any tilt (the authors' resets: a plant loaded tilted stands upright from
  // the first reset on).
  bool reset_orientation = false;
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
  std::vector<BoxSpec> boxes;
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
