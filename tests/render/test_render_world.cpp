// The renderer on the picking world of scenes/four.toml: every ripe fruit is
// red at its projected pixel in the side view, and `fragaria render --scene`
// writes a frame of the requested size.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>

#include "render/image.h"
#include "render/scene_renderer.h"
#include "sim/scene_file.h"
#include "sim/world.h"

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
