// Mesh files: small OBJ and STL files written by the test load with the right triangle and
// vertex counts, bounds and volume after scale and origin offset; bad files name themselves.
// Scene meshes as users have them: FBX in centimetres with y up, glTF (y up), binary STL,
// OBJ with materials; units, up axis, rotation within the body, per-part colours.
#include "sim/mesh_file.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "sim/geometry.h"
#include "tests/sim/mesh_test_files.h"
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

// A berry 10 x 20 x 30 units (x, y, z of the file) in red and a calyx on top of it (the
// file's +y) in green: the authors' kind of plant, y up.
const std::vector<testing::BoxPart> kBerry{{{0, 0, 0}, {10, 20, 30}, {1.0, 0.0, 0.0}, "berry"},
                                           {{2, 20, 2}, {8, 24, 28}, {0.0, 1.0, 0.0}, "calyx"}};

bool near(const Eigen::Vector3f& a, const Eigen::Vector3d& b, double tolerance = 1e-6) {
  return (a.cast<double>() - b).cwiseAbs().maxCoeff() <= tolerance;
}

// Counts the vertices of each colour (red berry, green calyx).
std::pair<int, int> red_green(const TriangleMesh& m) {
  int red = 0, green = 0;
  for (const auto& c : m.colours) {
    red += c.isApprox(Eigen::Vector3f(1, 0, 0));
    green += c.isApprox(Eigen::Vector3f(0, 1, 0));
  }
  return {red, green};
}

TEST(SceneMesh, FbxInCentimetresWithYUpStandsUp) {
  TempDir dir;
  dir.write("plant.fbx", testing::fbx(kBerry, 1.0, 1));  // UnitScaleFactor 1: centimetres
  MeshRef ref;
  ref.path = "plant.fbx";
  MeshFileFrame frame;
  const TriangleMesh m = load_mesh(ref, dir.path(), &frame);
  // Metres, and the file's y (the calyx's side) up: (x, y, z) -> 0.01 (x, -z, y).
  const Eigen::AlignedBox3f b = mesh_bounds(m);
  EXPECT_TRUE(near(b.min(), {0.0, -0.30, 0.0})) << b.min().transpose();
  EXPECT_TRUE(near(b.max(), {0.10, 0.0, 0.24})) << b.max().transpose();
  EXPECT_NEAR(frame.metres_per_unit, 0.01, 1e-12);
  EXPECT_EQ(frame.up, "y");
  EXPECT_EQ(frame.up_from, "the file's axis system");
  EXPECT_NEAR(mesh_volume(m), 1e-6 * (10 * 20 * 30 + 6 * 4 * 26), 1e-9);  // still outward
  // The calyx is green, the berry red: per part, from the file's materials.
  ASSERT_EQ(m.colours.size(), m.vertices.size());
  const auto [red, green] = red_green(m);
  EXPECT_GT(red, 0);
  EXPECT_GT(green, 0);
  EXPECT_EQ(red + green, static_cast<int>(m.vertices.size()));
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    if (m.colours[i].y() > 0.5f) {
      EXPECT_GE(m.vertices[i].z(), 0.20f - 1e-6f);  // calyx on top
    }
  }
  // The scene's keys over the file's: millimetres, z up as written.
  ref.units = MeshUnits::Millimetre;
  ref.up = MeshUp::PlusZ;
  const Eigen::AlignedBox3f raw = mesh_bounds(load_mesh(ref, dir.path(), &frame));
  EXPECT_TRUE(near(raw.max(), {0.010, 0.024, 0.030})) << raw.max().transpose();
  EXPECT_EQ(frame.units_from, "the scene");
  // A z-up file in metres (UnitScaleFactor 100) is taken as it is.
  dir.write("zup.fbx", testing::fbx(kBerry, 100.0, 2));
  ref = MeshRef{};
  ref.path = "zup.fbx";
  const Eigen::AlignedBox3f z = mesh_bounds(load_mesh(ref, dir.path()));
  EXPECT_TRUE(near(z.max(), {10.0, 24.0, 30.0}, 1e-5)) << z.max().transpose();
}

TEST(SceneMesh, GltfIsMetresYUp) {
  TempDir dir;
  std::vector<testing::BoxPart> berry = kBerry;
  for (auto& p : berry) {
    p.lo *= 0.001;  // millimetres of the drawing as metres
    p.hi *= 0.001;
  }
  dir.write("plant.gltf", testing::gltf(berry));
  MeshRef ref;
  ref.path = "plant.gltf";
  MeshFileFrame frame;
  const TriangleMesh m = load_mesh(ref, dir.path(), &frame);
  const Eigen::AlignedBox3f b = mesh_bounds(m);
  EXPECT_TRUE(near(b.min(), {0.0, -0.030, 0.0})) << b.min().transpose();
  EXPECT_TRUE(near(b.max(), {0.010, 0.0, 0.024})) << b.max().transpose();
  EXPECT_EQ(frame.up, "y");
  const auto [red, green] = red_green(m);
  EXPECT_GT(red, 0);
  EXPECT_GT(green, 0);
}

TEST(SceneMesh, StlAndObjWithScaleRotationAndOffset) {
  TempDir dir;
  const std::vector<testing::BoxPart> one{{{0, 0, 0}, {100, 200, 300}}};
  dir.write("leaf.stl", testing::stl_binary(one));
  MeshRef ref;
  ref.path = "leaf.stl";
  ref.units = MeshUnits::Millimetre;
  ref.scale = {1.0, 1.0, 2.0};
  // A quarter turn about z within the body, then 1 cm up.
  ref.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  ref.origin_m = {0.0, 0.0, 0.01};
  const TriangleMesh m = load_mesh(ref, dir.path());
  // (x, y, z) mm -> scale -> (0.1, 0.2, 0.6) m box -> turned: x in [-0.2, 0], y in [0, 0.1].
  const Eigen::AlignedBox3f b = mesh_bounds(m);
  EXPECT_TRUE(near(b.min(), {-0.2, 0.0, 0.01}, 1e-6)) << b.min().transpose();
  EXPECT_TRUE(near(b.max(), {0.0, 0.1, 0.61}, 1e-6)) << b.max().transpose();
  EXPECT_TRUE(m.colours.empty());  // no colours in the file: the body's kind colour
  // OBJ: its materials give the colours; a colour key paints the whole mesh.
  dir.write("berry.obj", testing::obj(kBerry, "berry.mtl"));
  dir.write("berry.mtl", testing::mtl(kBerry));
  ref = MeshRef{};
  ref.path = "berry.obj";
  MeshFileFrame frame;
  const TriangleMesh o = load_mesh(ref, dir.path(), &frame);
  EXPECT_EQ(frame.up, "z");  // OBJ says nothing: z up, metres
  EXPECT_TRUE(near(mesh_bounds(o).max(), {10, 24, 30}));
  const auto [red, green] = red_green(o);
  EXPECT_GT(green, 0);
  EXPECT_EQ(red + green, static_cast<int>(o.vertices.size()));
  ref.colour = Eigen::Vector3d(0.2, 0.4, 0.6);
  const TriangleMesh painted = load_mesh(ref, dir.path());
  for (const auto& c : painted.colours) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0.2f, 0.4f, 0.6f)));
}

}  // namespace
}  // namespace fragaria::sim
