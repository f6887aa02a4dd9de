// Mesh files (STL, OBJ, FBX, glTF, anything assimp reads) as one sim::TriangleMesh.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <stdexcept>

#include "sim/scene_spec.h"
#include "sim/visual.h"

namespace fragaria::sim {

// A mesh file that cannot be read or holds no triangles; the message names the file.
class MeshFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Loads every mesh of the file's scene graph (node transforms applied), triangulated, into
// one mesh; each vertex becomes scale .* v + origin_m (scale per axis, then the offset of the
// mesh origin in the body frame). Normals are the file's (or computed smooth ones),
// renormalised and flipped consistently when a scale component is negative.
TriangleMesh load_mesh(const std::filesystem::path& file,
                       const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
                       const Eigen::Vector3d& origin_m = Eigen::Vector3d::Zero());

// The same for a scene's MeshRef, its path resolved relative to scene_dir.
TriangleMesh load_mesh(const MeshRef& ref, const std::filesystem::path& scene_dir);

}  // namespace fragaria::sim
