// The geometric checks of a scene: its bodies as placed, procedural or measured from their
// mesh files as loaded, against each other, the ridge, the floor and the arm's reach.
// Used by check_scene (procedural bodies only) and `scene check` (scene_file_problems,
// which measures the meshes). Overlaps are found through a grid and reported per fruit with
// a few partners and a capped count, so the work and the output stay linear in the number
// of fruit.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene_spec.h"
#include "sim/visual.h"

namespace fragaria::sim {

struct GeometryProblem {
  std::string key_path;  // e.g. "fruits[2].position_m"
  std::string value;     // as it would be written
  std::string message;
};

// The convex hull of a set of points: its vertices and, for the checks that need more than
// the vertices, points along its edges (at a quarter, half and three quarters of each).
struct ConvexHull {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> edge_points;
};

// The convex hull of `points`. A set that spans no volume (a flat leaf) keeps every point
// as a vertex and has no edge points.
ConvexHull convex_hull(const std::vector<Eigen::Vector3f>& points);

// A mesh as loaded (placed in its body's frame, sim/mesh_file.h) and its convex hull, which
// is what the checks measure.
struct MeasuredMesh {
  TriangleMesh mesh;
  ConvexHull hull;  // body frame
};

// Loads and measures each distinct mesh of a scene once.
class MeshCache {
 public:
  explicit MeshCache(std::filesystem::path scene_dir) : dir_(std::move(scene_dir)) {}
  // Throws MeshFileError (the file's problem).
  const MeasuredMesh& get(const MeshRef& ref);

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::shared_ptr<const MeasuredMesh>> meshes_;
};

// At most this many overlapping fruit are reported one by one; one line counts the rest.
inline constexpr int kOverlapProblemsShown = 20;

// Geometric problems of a spec: a fruit inside (or reaching into) the ridge, or moved there by
// the randomisation; a ripe fruit's target point out of the arm's reach; overlapping fruit;
// a fruit or leaf under the floor; a fruit, leaf or stalk of implausible size; a fruit mesh
// far from its target point. A body with a mesh is measured by its mesh's convex hull as
// placed (its lowest point, its reach towards a neighbour, its vertices in the ridge). Without `meshes` (null) the bodies with a mesh file are left out
// (their shape is not known without reading them); with it, only the problems that involve
// a measured body are returned (check_scene gives the rest).
std::vector<GeometryProblem> geometry_problems(const SceneSpec& spec, MeshCache* meshes);

}  // namespace fragaria::sim
