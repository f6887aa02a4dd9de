// Renderer speed on one core: llvmpipe is told to use a single thread
// (LP_NUM_THREADS=1, unless already set) before the first GL context exists.
// CPU time is the whole process's (rasteriser thread included): under load
// from other jobs it is the fairer one-core figure than wall time.
//   SceneFrame: a 1280 x 720 frame of a scene-sized VisualInstance list
//               (the stand-in bed: 4 ripe + 2 unripe fruit, leaves, stalks,
//               ridge, arm), 4x multisampling, shadow map. Budget 100 ms.
//   GraspScatter: Figure 7 of 100,000 points, one 640 x 600 panel. Budget 2 s.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>

#include "render/demo_scene.h"
#include "render/figures.h"
#include "render/scene_renderer.h"

namespace {

using namespace fragaria::render;

void SceneFrame(benchmark::State& state) {
  RenderOptions options;
  options.width_px = 1280;
  options.height_px = 720;
  options.samples = static_cast<int>(state.range(0));
  options.shadows = state.range(1) != 0;
  SceneRenderer renderer(options);
  const auto scene = demo_picking_scene();
  std::size_t triangles = 0;
  for (const auto& v : scene) triangles += v.mesh->indices.size() / 3;
  const Camera camera = camera_preset(CameraPreset::ThreeQuarter);
  renderer.render(scene, camera);  // uploads the meshes, compiles nothing more later
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, camera));
  state.counters["instances"] = static_cast<double>(scene.size());
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(SceneFrame)
    ->Args({4, 1})
    ->Args({1, 1})
    ->Args({4, 0})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void GraspScatter(benchmark::State& state) {
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  GraspPanel panel;
  panel.title = "100,000 points";
  for (int i = 0; i < state.range(0); ++i) {
    const bool correct = i % 3 != 0;
    const double spread = correct ? 0.02 : 0.08;
    panel.points.push_back({Eigen::Vector3d(0.6 + spread * noise(random), 0.12 * noise(random),
                                            0.3 + spread * noise(random)),
                            correct});
  }
  panel.target_region =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.55, -0.25, 0.25), Eigen::Vector3d(0.65, 0.25, 0.35));
  for (auto _ : state) benchmark::DoNotOptimize(plot_grasp_scatter({panel}));
}
BENCHMARK(GraspScatter)->Arg(100000)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  setenv("LP_NUM_THREADS", "1", 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
