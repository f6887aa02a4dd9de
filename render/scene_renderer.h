// Draws a list of sim::VisualInstance (what the picking world hands over) into
// an RGB image off-screen: per-material colours, a directional sun light with
// a shadow map (one depth compare per pixel, or four averaged for softer edges), sky/ground ambient
// light and multisampled anti-aliasing.
//
// Meshes are uploaded once per TriangleMesh object (kept while its shared_ptr
// lives), so drawing the same world again only updates poses. A renderer uses
// the calling thread's GL context (GlContext::for_this_thread()) and must stay
// on that thread.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "render/camera.h"
#include "render/image.h"
#include "sim/visual.h"

namespace fragaria::render {

struct RenderOptions {
  int width_px = 1280;
  int height_px = 720;
  int samples = 4;  // multisamples per pixel (anti-aliasing); 1 = none
  bool shadows = true;
  bool soft_shadows = false;      // four shadow-map taps averaged instead of one (slower)
  int shadow_map_px = 2048;       // side of the square shadow map
  Rgb background{200, 214, 230};  // clear colour (light sky)
  Eigen::Vector3f sun_direction{-0.35f, -0.55f, 1.0f};  // towards the light, world frame
};

// The base colour (sRGB, 0..255) of each material: ripe fruit red, unripe
// green, leaves dark green, stalks olive, soil brown, arm light grey, fingers dark.
Rgb material_colour(sim::Material material);

class SceneRenderer {
 public:
  explicit SceneRenderer(const RenderOptions& options = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws the instances seen from `camera`. Instances without a mesh are skipped.
  Image render(const std::vector<sim::VisualInstance>& instances, const Camera& camera);

  // Changes the output size (reallocates the framebuffer).
  void resize(int width_px, int height_px);
  const RenderOptions& options() const;
  // Meshes currently uploaded (for tests of the cache).
  std::size_t cached_mesh_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fragaria::render
