// Mesh files (STL, OBJ, FBX, glTF, anything assimp reads) as one sim::TriangleMesh.
#pragma once

#include "sim/input/input_error.h"

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "sim/scene_spec.h"
#include "sim/visual.h"

namespace fragaria::sim {

// A mesh file that cannot be read or holds no triangles; the message names the file.
class MeshFileError : public InputError {
 public:
  using InputError::InputError;
};

// A scene mesh's `units` and `up_axis` as scene files spell them: "file", "m", "cm", "mm";
// "file", "x", "-x", "y", "-y", "z", "-z" ("+x" and the like read too). Nothing for others.
std::optional<MeshUnits> mesh_units_from(const std::string& s);
const char* mesh_units_name(MeshUnits units);
std::optional<MeshUp> mesh_up_from(const std::string& s);
const char* mesh_up_name(MeshUp up);

// How a scene mesh's file was read: its unit and up axis, and where each came from.
struct MeshFileFrame {
  std::string format;            // assimp's importer name ("Autodesk FBX Importer", ...)
  double metres_per_unit = 1.0;  // the unit applied
  std::string units_from;        // "the file" (its metadata or its format's rule), "the scene"
  std::string up = "z";          // the file's axis that became the body's +z (as up_axis)
  std::string up_from;
};

// Loads every mesh of the file's scene graph (node transforms applied), triangulated, into
// one mesh, as assimp gives it (no unit or axis conversion: the robot's URDF meshes); each
// vertex becomes scale .* v + origin_m (scale per axis, then the offset of the mesh origin in
// the body frame). Normals are the file's (or computed smooth ones), renormalised and flipped
// consistently when a scale component is negative. Colours as for the MeshRef form.
TriangleMesh load_mesh(const std::filesystem::path& file,
                       const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
                       const Eigen::Vector3d& origin_m = Eigen::Vector3d::Zero());

// A scene's MeshRef, its path resolved relative to scene_dir, placed in the body's frame:
// origin_m + orientation * (scale .* (U A v)) with U the unit (ref.units, or the file's:
// FBX's UnitScaleFactor, COLLADA's unit, metres otherwise) and A the rotation taking the
// up axis (ref.up, or the file's: FBX's axis system, y for glTF and COLLADA, z otherwise) to
// +z. Colours: ref.colour on every vertex, else each part's material colour (a named
// material of the file) or its vertex colours, else none (the body's kind colour). `frame`,
// if given, receives what was read.
TriangleMesh load_mesh(const MeshRef& ref, const std::filesystem::path& scene_dir,
                       MeshFileFrame* frame = nullptr);

}  // namespace fragaria::sim
