// The renderer on the picking world of scenes/four.toml: every ripe fruit is
// red at its projected pixel in the side view, and `fragaria render --scene`
// writes a frame of the requested size. Mesh files written by the test (an FBX
// plant in centimetres with y up, an OBJ stalk in millimetres) render with their
// own per-part colours, or the one a colour key gives.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>

#include "render/image.h"
#include "render/scene_renderer.h"
#include "sim/scene_file.h"
#include "sim/world.h"
#include "tests/sim/mesh_test_files.h"
#include "tests/sim/scene_test_util.h"

namespace fragaria {
namespace {

namespace fs = std::filesystem;

const std::string kFour = std::string(FRAGARIA_SOURCE_DIR) + "/scenes/four.toml";

TEST(RenderWorldTest, RipeFruitIsRedWhereItProjects) {
  const sim::SceneSpec spec = sim::load_scene(kFour);
  const sim::World world(spec);
  render::RenderOptions options;
  options.width_px = 640;
  options.height_px = 360;
  render::SceneRenderer renderer(options);
  // From the robot's side (-x), low, under the folded arm: the hanging fruit
  // are in front of the ridge and nothing is between them and the camera.
  render::Camera camera;
  camera.position = {0.25f, 0.0f, 0.22f};
  camera.target = {0.6f, 0.0f, 0.3f};
  camera.fov_y_deg = 70.0f;
  const render::Image image = renderer.render(world.visuals(), camera);
  int checked = 0;
  for (int i = 0; i < world.fruit_count(); ++i) {
    if (!spec.fruits[i].ripe) continue;
    const auto p =
        render::project_to_pixel(camera, 640, 360, world.fruit_position(i).cast<float>());
    ASSERT_TRUE(p);
    const render::Rgb c = image.at(static_cast<int>(p->x()), static_cast<int>(p->y()));
    // Red, possibly in shadow: red well above green and blue.
    EXPECT_TRUE(c[0] > 60 && c[0] > 2 * c[1] && c[0] > 2 * c[2])
        << "fruit " << i << " at " << p->transpose() << ": " << int(c[0]) << "," << int(c[1]) << ","
        << int(c[2]);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// Red, green or blue well above the other two (lit or in shadow).
bool dominant(const render::Rgb& c, int channel) {
  const int a = c[(channel + 1) % 3], b = c[(channel + 2) % 3];
  return c[channel] > 40 && c[channel] > 2 * a && c[channel] > 2 * b;
}

TEST(RenderWorldTest, MeshFilesKeepTheirOwnColours) {
  sim::testing::TempDir dir;
  // The file's x, y (up), z in centimetres: a red berry 3.5 cm high, a green calyx on it.
  const std::vector<sim::testing::BoxPart> plant{
      {{-1.5, -2.5, -1.5}, {1.5, 1.0, 1.5}, {0.85, 0.05, 0.05}, "berry"},
      {{-1.8, 1.0, -1.8}, {1.8, 2.0, 1.8}, {0.10, 0.70, 0.10}, "calyx"}};
  dir.write("meshes/plant.fbx", sim::testing::fbx(plant, 1.0, 1));
  // A stalk in millimetres, z up, with no colours: the stalks' colour.
  dir.write("meshes/stalk.stl", sim::testing::stl_binary({{{-2, -2, 20}, {2, 2, 80}}}));
  const auto file = dir.write("scene.toml", R"(
[[fruits]]
position_m = [0.6, 0.0, 0.3]
mesh = { path = "meshes/plant.fbx" }
stalk_mesh = { path = "meshes/stalk.stl", units = "mm" }
[[fruits]]
position_m = [0.6, 0.1, 0.3]
mesh = { path = "meshes/plant.fbx", colour = [0.1, 0.2, 0.9] }
)");
  ASSERT_TRUE(sim::scene_file_problems(file).empty());
  const sim::World world(sim::load_scene(file));
  render::RenderOptions options;
  options.width_px = 640;
  options.height_px = 360;
  render::SceneRenderer renderer(options);
  render::Camera camera;
  camera.position = {0.25f, 0.05f, 0.22f};  // under the folded arm
  camera.target = {0.6f, 0.05f, 0.31f};
  camera.fov_y_deg = 40.0f;
  const render::Image image = renderer.render(world.visuals(), camera);
  if (const char* keep = std::getenv("FRAGARIA_KEEP_FRAME")) render::write_png(image, keep);
  auto at = [&](const Eigen::Vector3f& world_point) {
    const auto p = render::project_to_pixel(camera, 640, 360, world_point);
    EXPECT_TRUE(p);
    return p ? image.at(static_cast<int>(p->x()), static_cast<int>(p->y())) : render::Rgb{};
  };
  auto text = [](const render::Rgb& c) {
    return std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]);
  };
  // The near faces (x = 0.585 and 0.582) of the berry (body z -2.5..1 cm, its file's y
  // made z) and of the calyx above it (z 1..2 cm): the plant stands up.
  const render::Rgb berry = at({0.585f, 0.0f, 0.2925f});
  const render::Rgb calyx = at({0.582f, 0.0f, 0.315f});
  EXPECT_TRUE(dominant(berry, 0)) << text(berry);
  EXPECT_TRUE(dominant(calyx, 1)) << text(calyx);
  // The stalk (2 to 8 cm above the fruit's centre) in the stalks' colour: more green than
  // red, more red than blue.
  const render::Rgb stalk = at({0.598f, 0.0f, 0.35f});
  EXPECT_TRUE(stalk[1] > stalk[0] && stalk[0] > stalk[2]) << text(stalk);
  // The colour key paints the second plant blue, berry and calyx.
  EXPECT_TRUE(dominant(at({0.585f, 0.1f, 0.2925f}), 2)) << text(at({0.585f, 0.1f, 0.2925f}));
  EXPECT_TRUE(dominant(at({0.582f, 0.1f, 0.315f}), 2)) << text(at({0.582f, 0.1f, 0.315f}));
}

TEST(RenderWorldTest, CommandWritesTheFrame) {
  if (std::string(FRAGARIA_BINARY).empty()) GTEST_SKIP() << "the fragaria executable is not built";
  const fs::path out =
      fs::temp_directory_path() / ("fragaria_render_world_" + std::to_string(::getpid()) + ".png");
  const std::string command = std::string("'") + FRAGARIA_BINARY + "' render --scene '" + kFour +
                              "' --seed 5 --camera side --size 320x200 --out '" + out.string() +
                              "' > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const render::Image image = render::read_image(out);
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 200);
  fs::remove(out);
  // A scene file that does not exist is bad input.
  const int missing =
      std::system((std::string("'") + FRAGARIA_BINARY +
                   "' render --scene /nonexistent.toml --out /tmp/x.png > /dev/null 2>&1")
                      .c_str());
  EXPECT_EQ(WEXITSTATUS(missing), 2);
}

}  // namespace
}  // namespace fragaria
