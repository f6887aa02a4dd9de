// Gradient updates per second of each learner with the paper's networks (observation 10,
// action 7, 4 x 256 hidden, batch 256), on 1 and 2 threads, with the achieved GFLOP/s against
// the update's FLOP count (2 x multiply-adds, from Agent::macs_per_update). Also the raw
// 256 x 256 x 256 float GEMM that bounds it. Results: docs/performance.md, "Learners".
#include "rl/agents/agent.h"

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include <random>
#include <string>

namespace {

using namespace fragaria::rl::agents;

void BM_Update(benchmark::State& state, std::string variant) {
  set_num_threads(static_cast<int>(state.range(0)));
  const AgentConfig config = config_for_variant(variant);
  auto agent = make_agent(variant, 10, 7, Eigen::VectorXf::Constant(7, -0.5f),
                          Eigen::VectorXf::Constant(7, 0.5f), config, 1);
  ReplayBuffer buffer(20000, 10, 7, 2);
  std::mt19937_64 rng(3);
  std::normal_distribution<float> normal;
  float obs[10], action[7], next[10];
  for (int i = 0; i < 20000; ++i) {
    for (float& x : obs) x = normal(rng);
    for (float& x : action) x = 0.5f * std::tanh(normal(rng));
    for (float& x : next) x = normal(rng);
    buffer.add(obs, action, normal(rng), next, i % 500 == 0);
  }
  std::int64_t step = 1000;
  agent->update(buffer, step);  // sizes the workspaces
  for (auto _ : state) benchmark::DoNotOptimize(agent->update(buffer, ++step));
  const double flop = 2.0 * static_cast<double>(agent->macs_per_update());
  state.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["GFLOP_per_s"] = benchmark::Counter(
      flop * static_cast<double>(state.iterations()) / 1e9, benchmark::Counter::kIsRate);
  state.counters["GFLOP_per_update"] = flop / 1e9;
}

void BM_Gemm(benchmark::State& state) {
  set_num_threads(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(state.range(1));
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  for (auto _ : state) {
    c.noalias() = a * b;
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["GFLOP_per_s"] = benchmark::Counter(
      2.0 * n * n * n * static_cast<double>(state.iterations()) / 1e9, benchmark::Counter::kIsRate);
}

// The three product shapes of a Linear layer at batch 256: y = x W^T, dW = dy^T x, dx = dy W.
void BM_LinearShapes(benchmark::State& state) {
  set_num_threads(static_cast<int>(state.range(0)));
  const int which = static_cast<int>(state.range(1));
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(256, 256), w = Eigen::MatrixXf::Random(256, 256),
                  dy = Eigen::MatrixXf::Random(256, 256), out(256, 256);
  for (auto _ : state) {
    if (which == 0) out.noalias() = x * w.transpose();
    if (which == 1) out.noalias() = dy.transpose() * x;
    if (which == 2) out.noalias() = dy * w;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(2.0 * 256 * 256 * 256 * static_cast<double>(state.iterations()) / 1e9,
                         benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Update, tqc, std::string("tqc"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Update, tqc_dl2, std::string("tqc+dl2"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Update, tqc_gfwn, std::string("tqc+gfwn"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Update, drfw_tqc, std::string("drfw-tqc"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Update, sac, std::string("sac"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Update, ddpg, std::string("ddpg"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Gemm)->Args({1, 256})->Args({2, 256})->Args({1, 512})->UseRealTime();
BENCHMARK(BM_LinearShapes)->Args({1, 0})->Args({1, 1})->Args({1, 2})->UseRealTime();

BENCHMARK_MAIN();
