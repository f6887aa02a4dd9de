// Mesh files: small OBJ and STL files written by the test load with the right triangle and
// vertex counts, bounds and volume after scale and origin offset; bad files name themselves.
#include "sim/mesh_file.h"

#include <gtest/gtest.h>

#include "sim/geometry.h"
#include "tests/sim/scene_test_util.h"

namespace fragaria::sim {
namespace {

using testing::TempDir;

// A unit cube [0, 1]^3 with outward faces: 8 vertices, 12 triangles.
const char* kCubeObj = R"(# unit cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3
f 1 3 2
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
)";

// A tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) as ASCII STL: volume 1/6.
const char* kTetraStl = R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 0.57735 0.57735 0.57735
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tetra
)";

TEST(MeshFile, ObjCubeWithScaleAndOrigin) {
  TempDir dir;
  const auto file = dir.write("cube.obj", kCubeObj);
  const TriangleMesh mesh = load_mesh(file, {0.1, 0.2, 0.3}, {1.0, -1.0, 0.5});
  EXPECT_EQ(mesh.indices.size(), 36u);
  // assimp keeps a vertex per face corner unless asked to join them (we do not).
  EXPECT_EQ(mesh.vertices.size(), 36u);
  const Eigen::AlignedBox3f box = mesh_bounds(mesh);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f(1.0f, -1.0f, 0.5f), 1e-6f));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f(1.1f, -0.8f, 0.8f), 1e-6f));
  EXPECT_NEAR(mesh_volume(mesh), 0.1 * 0.2 * 0.3, 1e-7);
  for (const auto& n : mesh.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
}

TEST(MeshFile, StlTetrahedronAndMirroringScale) {
  TempDir dir;
  const auto file = dir.write("tetra.stl", kTetraStl);
  const TriangleMesh mesh = load_mesh(file);
  EXPECT_EQ(mesh.indices.size(), 12u);
  EXPECT_EQ(mesh.vertices.size(), 12u);
  EXPECT_NEAR(mesh_volume(mesh), 1.0 / 6.0, 1e-6);
  // Mirrored along x and doubled: the winding is kept outward, the volume 8 x larger.
  const TriangleMesh mirrored = load_mesh(file, {-2.0, 2.0, 2.0});
  EXPECT_NEAR(mesh_volume(mirrored), 8.0 / 6.0, 1e-5);
  const Eigen::AlignedBox3f box = mesh_bounds(mirrored);
  EXPECT_FLOAT_EQ(box.min().x(), -2.0f);
  EXPECT_FLOAT_EQ(box.max().x(), 0.0f);
  // The slanted face's normal points away from the origin, mirrored in x.
  bool found = false;
  for (std::size_t i = 0; i < mirrored.normals.size(); ++i) {
    if (mirrored.normals[i].y() > 0.5f && mirrored.normals[i].z() > 0.5f) {
      EXPECT_NEAR(mirrored.normals[i].x(), -0.57735f, 1e-4f);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(MeshFile, MeshRefResolvesFromTheSceneFolder) {
  TempDir dir;
  dir.write("meshes/cube.obj", kCubeObj);
  const MeshRef ref{"meshes/cube.obj", {2.0, 2.0, 2.0}, {0.0, 0.0, 0.0}};
  EXPECT_NEAR(mesh_volume(load_mesh(ref, dir.path())), 8.0, 1e-5);
}

TEST(MeshFile, ErrorsNameTheFile) {
  TempDir dir;
  const auto missing = dir.path() / "missing.obj";
  try {
    load_mesh(missing);
    ADD_FAILURE();
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos);
  }
  const auto garbage = dir.write("garbage.fbx", "this is not a mesh\n");
  try {
    load_mesh(garbage);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(garbage.string()), std::string::npos);
  }
  EXPECT_THROW(load_mesh(dir.write("ok.obj", kCubeObj), {1.0, 0.0, 1.0}), MeshFileError);
}

}  // namespace
}  // namespace fragaria::sim
