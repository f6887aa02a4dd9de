// A 1280 x 720 frame of scenes/four.toml after a reset (sim::World::visuals()),
// 4x multisampling and shadows, llvmpipe on one thread. Budget 100 ms.
// CPU time is the whole process's (the rasteriser thread included).
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "render/scene_renderer.h"
#include "sim/scene_file.h"
#include "sim/scene_random.h"
#include "sim/world.h"

namespace {

using namespace fragaria;

void FourTomlFrame(benchmark::State& state) {
  const sim::SceneSpec spec =
      sim::randomise(sim::load_scene(FRAGARIA_SOURCE_DIR "/scenes/four.toml"), 3);
  const sim::World world(spec);
  const auto scene = world.visuals();
  std::size_t triangles = 0;
  for (const auto& v : scene) triangles += v.mesh->indices.size() / 3;
  render::RenderOptions options;
  options.samples = static_cast<int>(state.range(0));
  options.shadows = state.range(1) != 0;
  render::SceneRenderer renderer(options);
  const render::Camera camera = render::camera_preset(render::CameraPreset::ThreeQuarter);
  renderer.render(scene, camera);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, camera));
  state.counters["instances"] = static_cast<double>(scene.size());
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(FourTomlFrame)
    ->Args({4, 1})
    ->Args({4, 0})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  setenv("LP_NUM_THREADS", "1", 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
