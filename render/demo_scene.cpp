#include "render/demo_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "render/primitives.h"

namespace fragaria::render {
namespace {

sim::VisualInstance instance(const MeshPtr& mesh, const Eigen::Vector3f& position,
                             const Eigen::Vector3f& scale, sim::Material material,
                             const Eigen::Quaternionf& rotation = Eigen::Quaternionf::Identity()) {
  sim::VisualInstance v;
  v.mesh = mesh;
  v.pose = Eigen::Translation3f(position) * rotation;
  v.scale = scale;
  v.material = material;
  return v;
}

// A capsule of radius radius_m from a to b (its own mesh: scaling a unit
// capsule would stretch the round ends).
sim::VisualInstance segment(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius_m,
                            sim::Material material) {
  const Eigen::Vector3f axis = b - a;
  const Eigen::Quaternionf rotation =
      Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), axis);
  const float half_length = std::max(0.5f * axis.norm() - radius_m, 0.0f);
  return instance(make_capsule(radius_m, half_length, 6, 16), 0.5f * (a + b),
                  Eigen::Vector3f::Ones(), material, rotation);
}

}  // namespace

std::vector<sim::VisualInstance> demo_picking_scene(const DemoSceneOptions& options) {
  std::mt19937_64 random(options.seed);
  std::uniform_real_distribution<float> plant_y(-0.25f, 0.25f), offset(-0.05f, 0.05f);
  const MeshPtr sphere = make_sphere(16, 24);
  const MeshPtr box = make_box();
  const MeshPtr cylinder = make_cylinder(16);

  std::vector<sim::VisualInstance> scene;
  scene.push_back(instance(box, {0.4f, 0.1f, -0.005f}, {3.0f, 3.0f, 0.01f}, sim::Material::Floor));
  // The ridge: a long soil bank along y, top at z ~ 0.35 behind the hanging fruit.
  scene.push_back(instance(box, {0.74f, 0.1f, 0.1f}, {0.16f, 0.9f, 0.2f}, sim::Material::Soil));
  scene.push_back(
      instance(cylinder, {0.74f, 0.1f, 0.2f}, {0.08f, 0.08f, 0.9f}, sim::Material::Soil,
               Eigen::Quaternionf(Eigen::AngleAxisf(1.5708f, Eigen::Vector3f::UnitX()))));
  // Pedestal and arm (folded, end-effector over the front of the bed).
  scene.push_back(
      instance(cylinder, {0.0f, 0.0f, 0.1f}, {0.12f, 0.12f, 0.2f}, sim::Material::Other));
  const Eigen::Vector3f joints[] = {
      {0.0f, 0.0f, 0.2f},   {0.0f, 0.0f, 0.53f},  {0.0f, 0.0f, 0.85f}, {0.09f, 0.0f, 0.86f},
      {0.33f, 0.0f, 0.70f}, {0.42f, 0.0f, 0.68f}, {0.44f, 0.0f, 0.55f}};
  for (std::size_t i = 0; i + 1 < std::size(joints); ++i)
    scene.push_back(
        segment(joints[i], joints[i + 1], i < 3 ? 0.06f : 0.05f, sim::Material::ArmLink));
  scene.push_back(instance(box, {0.44f, 0.0f, 0.5f}, {0.05f, 0.2f, 0.06f}, sim::Material::Hand));
  for (const float side : {-1.0f, 1.0f})
    scene.push_back(instance(box, {0.44f, 0.03f * side, 0.445f}, {0.02f, 0.012f, 0.05f},
                             sim::Material::Finger));

  const auto add_fruit = [&](const Eigen::Vector3f& plant, sim::Material material, float radius_m) {
    const Eigen::Vector3f fruit =
        plant + Eigen::Vector3f(offset(random), offset(random), offset(random));
    const Eigen::Vector3f stalk_top(0.7f, fruit.y(), 0.42f);
    scene.push_back(segment(stalk_top, fruit + Eigen::Vector3f(0, 0, radius_m * 0.8f), 0.004f,
                            sim::Material::Stalk));
    // Strawberries are a little longer than wide and point down.
    scene.push_back(instance(sphere, fruit, {radius_m, radius_m, radius_m * 1.25f}, material));
    scene.push_back(instance(sphere, fruit + Eigen::Vector3f(0, 0, radius_m * 1.05f),
                             {radius_m * 0.8f, radius_m * 0.8f, radius_m * 0.25f},
                             sim::Material::Leaf));
  };
  for (int i = 0; i < options.ripe_fruit; ++i)
    add_fruit({0.6f, plant_y(random), 0.3f}, sim::Material::RipeFruit, 0.02f);
  const Eigen::Vector3f unripe_plants[] = {{0.6f, 0.4f, 0.3f}, {0.6f, 0.0f, 0.3f}};
  for (int i = 0; i < options.unripe_fruit; ++i)
    add_fruit(unripe_plants[i % 2], sim::Material::UnripeFruit, 0.017f);
  std::uniform_real_distribution<float> leaf_x(0.6f, 0.7f), leaf_y(0.2f, 0.3f), leaf_z(0.25f, 0.3f),
      angle(-0.6f, 0.6f);
  for (int i = 0; i < options.leaves; ++i) {
    const Eigen::Quaternionf tilt(Eigen::AngleAxisf(angle(random), Eigen::Vector3f::UnitX()) *
                                  Eigen::AngleAxisf(angle(random), Eigen::Vector3f::UnitY()));
    scene.push_back(instance(sphere, {leaf_x(random), leaf_y(random), leaf_z(random) + 0.05f},
                             {0.06f, 0.035f, 0.004f}, sim::Material::Leaf, tilt));
  }
  return scene;
}

}  // namespace fragaria::render
