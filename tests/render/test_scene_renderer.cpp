// The scene renderer, headless: objects show their material colour where the
// camera projects them, the background elsewhere; shadows darken what lies
// under an object; the presets see the ridge; meshes are cached per object.
#include "render/scene_renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "render/demo_scene.h"
#include "render/gl_context.h"
#include "render/primitives.h"

namespace fragaria::render {
namespace {

sim::VisualInstance sphere_at(const MeshPtr& mesh, const Eigen::Vector3f& centre, float radius_m,
                              sim::Material material) {
  sim::VisualInstance v;
  v.mesh = mesh;
  v.pose = Eigen::Translation3f(centre);
  v.scale = Eigen::Vector3f::Constant(radius_m);
  v.material = material;
  return v;
}

Eigen::Vector2i pixel_of(const Camera& camera, int w, int h, const Eigen::Vector3f& p) {
  const auto px = project_to_pixel(camera, w, h, p);
  EXPECT_TRUE(px);
  return px->cast<int>();
}

bool is_red(Rgb c) {
  return c[0] > 120 && c[1] < 70 && c[2] < 70;
}
int brightness(Rgb c) {
  return c[0] + c[1] + c[2];
}

TEST(SceneRendererTest, ContextIsCoreProfileLlvmpipe) {
  GlContext& context = GlContext::for_this_thread();
  EXPECT_NE(context.version().find("Core Profile"), std::string::npos) << context.version();
  EXPECT_FALSE(context.renderer().empty());
}

TEST(SceneRendererTest, RedFruitAtItsProjectedPixelBackgroundElsewhere) {
  RenderOptions options;
  options.width_px = 320;
  options.height_px = 240;
  SceneRenderer renderer(options);
  const Camera camera = camera_preset(CameraPreset::Side);
  const Eigen::Vector3f fruit(0.6f, 0.1f, 0.3f);
  const auto scene = std::vector{sphere_at(make_sphere(), fruit, 0.03f, sim::Material::RipeFruit)};
  const Image image = renderer.render(scene, camera);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  const Eigen::Vector2i centre = pixel_of(camera, 320, 240, fruit);
  EXPECT_TRUE(is_red(image.at(centre.x(), centre.y())))
      << int(image.at(centre.x(), centre.y())[0]) << ","
      << int(image.at(centre.x(), centre.y())[1]);
  // The sphere's radius in pixels (about 0.03 m at ~1.9 m with a 40 degree field).
  const Eigen::Vector2i edge = pixel_of(camera, 320, 240, fruit + Eigen::Vector3f(0, 0, 0.03f));
  const int radius_px = centre.y() - edge.y();
  ASSERT_GT(radius_px, 2);
  int red = 0, background = 0, other = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int d2 = (x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y());
      const Rgb c = image.at(x, y);
      if (d2 < (radius_px - 1) * (radius_px - 1)) {
        red += is_red(c);
      } else if (d2 > (radius_px + 2) * (radius_px + 2)) {
        if (c == options.background)
          ++background;
        else
          ++other;
      }
    }
  EXPECT_GT(red, 0);
  EXPECT_EQ(other, 0) << "pixels away from the fruit that are not background";
  EXPECT_GT(background, 320 * 240 * 9 / 10);
}

TEST(SceneRendererTest, MovingTheFruitMovesItsPixels) {
  RenderOptions options;
  options.width_px = 200;
  options.height_px = 150;
  options.samples = 1;
  SceneRenderer renderer(options);
  const Camera camera = camera_preset(CameraPreset::Front);
  const MeshPtr mesh = make_sphere();
  const Eigen::Vector3f left(0.6f, -0.2f, 0.3f), right(0.6f, 0.4f, 0.3f);
  const Image a =
      renderer.render({sphere_at(mesh, left, 0.03f, sim::Material::UnripeFruit)}, camera);
  const Image b =
      renderer.render({sphere_at(mesh, right, 0.03f, sim::Material::UnripeFruit)}, camera);
  const Eigen::Vector2i pl = pixel_of(camera, 200, 150, left),
                        pr = pixel_of(camera, 200, 150, right);
  const auto green = [](Rgb c) { return c[1] > c[0] + 30 && c[1] > c[2] + 30; };
  EXPECT_TRUE(green(a.at(pl.x(), pl.y())));
  EXPECT_EQ(a.at(pr.x(), pr.y()), options.background);
  EXPECT_TRUE(green(b.at(pr.x(), pr.y())));
  EXPECT_EQ(b.at(pl.x(), pl.y()), options.background);
  // +y is to the camera's right in the front view (looking along -x, up +z).
  EXPECT_GT(pr.x(), pl.x());
}

TEST(SceneRendererTest, ShadowDarkensTheFloorUnderABox) {
  RenderOptions options;
  options.width_px = 240;
  options.height_px = 180;
  options.sun_direction = {1.0f, 0.0f, 1.0f};  // 45 degrees: the shadow falls 0.3 m towards -x
  Camera camera;
  camera.position = {0.0f, -2.0f, 1.6f};
  camera.target = {0.0f, 0.0f, 0.0f};
  sim::VisualInstance floor;
  floor.mesh = make_box();
  floor.pose = Eigen::Translation3f(0, 0, -0.005f);
  floor.scale = {3, 3, 0.01f};
  floor.material = sim::Material::Floor;
  sim::VisualInstance block = floor;
  block.pose = Eigen::Translation3f(0, 0, 0.3f);
  block.scale = {0.2f, 0.2f, 0.05f};
  block.material = sim::Material::ArmLink;
  const Eigen::Vector2i shadowed = pixel_of(camera, 240, 180, {-0.3f, 0.0f, 0.0f});
  const Eigen::Vector2i lit = pixel_of(camera, 240, 180, {0.5f, 0.0f, 0.0f});
  {
    SceneRenderer renderer(options);
    const Image image = renderer.render({floor, block}, camera);
    EXPECT_LT(brightness(image.at(shadowed.x(), shadowed.y())),
              0.75 * brightness(image.at(lit.x(), lit.y())));
  }
  options.shadows = false;
  SceneRenderer renderer(options);
  const Image image = renderer.render({floor, block}, camera);
  EXPECT_NEAR(brightness(image.at(shadowed.x(), shadowed.y())),
              brightness(image.at(lit.x(), lit.y())), 12);
}

TEST(SceneRendererTest, EveryPresetSeesTheRidge) {
  RenderOptions options;
  options.width_px = 320;
  options.height_px = 180;
  SceneRenderer renderer(options);
  const auto scene = demo_picking_scene();
  // Points on the demo ridge's faces (box x = 0.66..0.82, z = 0..0.2, rounded
  // top to 0.28): brown (red > green > blue).
  for (const auto preset :
       {CameraPreset::Front, CameraPreset::Side, CameraPreset::Top, CameraPreset::ThreeQuarter}) {
    const Camera camera = camera_preset(preset);
    const Image image = renderer.render(scene, camera);
    // The front view looks from +x: it sees the ridge's far face (x = 0.82).
    const Eigen::Vector3f probe =
        preset == CameraPreset::Top     ? Eigen::Vector3f(0.74f, 0.45f, 0.28f)
        : preset == CameraPreset::Side  ? Eigen::Vector3f(0.74f, -0.35f, 0.1f)
        : preset == CameraPreset::Front ? Eigen::Vector3f(0.82f, 0.3f, 0.12f)
                                        : Eigen::Vector3f(0.66f, 0.4f, 0.1f);
    const Eigen::Vector2i p = pixel_of(camera, 320, 180, probe);
    ASSERT_GE(p.x(), 0);
    ASSERT_LT(p.x(), 320);
    ASSERT_GE(p.y(), 0);
    ASSERT_LT(p.y(), 180);
    const Rgb c = image.at(p.x(), p.y());
    EXPECT_TRUE(c[0] > c[1] && c[1] > c[2] && c[0] - c[2] > 25)
        << to_string(preset) << ": " << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
  }
}

TEST(SceneRendererTest, MeshesAreUploadedOncePerObject) {
  RenderOptions options;
  options.width_px = 64;
  options.height_px = 64;
  SceneRenderer renderer(options);
  const Camera camera = camera_preset(CameraPreset::Side);
  {
    const MeshPtr shared = make_sphere();
    std::vector<sim::VisualInstance> scene;
    for (int i = 0; i < 5; ++i)
      scene.push_back(
          sphere_at(shared, {0.6f, -0.2f + 0.1f * i, 0.3f}, 0.02f, sim::Material::RipeFruit));
    renderer.render(scene, camera);
    EXPECT_EQ(renderer.cached_mesh_count(), 1u);
    scene.push_back(sphere_at(make_box(), {0.6f, 0, 0.3f}, 0.02f, sim::Material::Leaf));
    renderer.render(scene, camera);
    EXPECT_EQ(renderer.cached_mesh_count(), 2u);
  }
  renderer.render({}, camera);  // the meshes died: their GL buffers go
  EXPECT_EQ(renderer.cached_mesh_count(), 0u);
}

TEST(SceneRendererTest, RejectsMeshesWithMissingNormals) {
  RenderOptions options;
  options.width_px = 32;
  options.height_px = 32;
  SceneRenderer renderer(options);
  auto mesh = std::make_shared<sim::TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh->indices = {0, 1, 2};
  sim::VisualInstance v;
  v.mesh = mesh;
  EXPECT_THROW(renderer.render({v}, Camera{}), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::render
