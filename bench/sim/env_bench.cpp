// Environment steps per second on scenes/four.toml with random actions, one core
// (issue 2's goal: at least 5,000). Episodes reset as they end; the reset (a rebuilt
// Bullet world) is inside the timing, as in training.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "sim/picking_env.h"
#include "sim/scene_file.h"

namespace {

void run(benchmark::State& state, double action_scale) {
  using namespace fragaria::sim;
  const SceneSpec spec = load_scene(std::string(FRAGARIA_SOURCE_DIR) + "/scenes/four.toml");
  PickingEnv env(spec, EnvParams{});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-static_cast<float>(action_scale),
                                          static_cast<float>(action_scale));
  std::vector<float> action(env.action_size());
  std::uint64_t episode = 0;
  env.reset(episode);
  std::int64_t resets = 0;
  for (auto _ : state) {
    for (auto& a : action) a = u(rng);
    const StepResult& r = env.step(action);
    if (r.terminated || r.truncated) {
      env.reset(++episode);
      ++resets;
    }
    benchmark::DoNotOptimize(r.reward);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["resets"] = static_cast<double>(resets);
}

// Uniform actions over the whole +-0.5 rad range (what an untrained agent sends).
void BM_EnvStepRandomFull(benchmark::State& state) {
  run(state, 0.5);
}
// Small actions: the arm stays near the plants, with more contacts.
void BM_EnvStepRandomSmall(benchmark::State& state) {
  run(state, 0.05);
}

}  // namespace

BENCHMARK(BM_EnvStepRandomFull)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_EnvStepRandomSmall)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK_MAIN();
