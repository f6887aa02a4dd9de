// Gradient updates per second of each learner with the paper's networks (observation 10,
// action 7, 4 x 256 hidden, batch 256), on 1 and 2 threads, with the achieved GFLOP/s against
// the update's FLOP count (2 x multiply-adds, from Agent::macs_per_update). Also the raw
// 256 x 256 x 256 float GEMM that bounds it. Results: docs/performance.md, "Learners".
#include "rl/agents/agent.h"
#include "rl/nn/layers.h"

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include <chrono>
#include <memory>
#include <random>
#include <string>

namespace {

using namespace fragaria::rl::agents;

// 20,000 random transitions (observation 10, action 7, a terminal every 500 steps).
ReplayBuffer random_buffer() {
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
  return buffer;
}

std::unique_ptr<Agent> paper_agent(const std::string& variant) {
  return make_agent(variant, 10, 7, Eigen::VectorXf::Constant(7, -0.5f),
                    Eigen::VectorXf::Constant(7, 0.5f), config_for_variant(variant), 1);
}

void BM_Update(benchmark::State& state, std::string variant) {
  set_num_threads(static_cast<int>(state.range(0)));
  auto agent = paper_agent(variant);
  const ReplayBuffer buffer = random_buffer();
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

// The extra cost of a variant over plain TQC, measured by alternating one update of each in
// the same process, so that both see the same clock speed and the same neighbours: a ratio
// that two separate runs, minutes apart on a shared machine, cannot give to within a few
// percent. extra_percent = 100 (t_variant / t_tqc - 1) over all iterations.
void BM_ExtraOverTqc(benchmark::State& state, std::string variant) {
  set_num_threads(static_cast<int>(state.range(0)));
  auto base = paper_agent("tqc");
  auto other = paper_agent(variant);
  const ReplayBuffer buffer = random_buffer();
  std::int64_t step = 1000;
  base->update(buffer, step);
  other->update(buffer, step);
  double base_seconds = 0, other_seconds = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    ++step;
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(base->update(buffer, step));
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(other->update(buffer, step));
    const auto t2 = Clock::now();
    base_seconds += std::chrono::duration<double>(t1 - t0).count();
    other_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["tqc_ms"] = 1e3 * base_seconds / n;
  state.counters["variant_ms"] = 1e3 * other_seconds / n;
  state.counters["extra_percent"] = 100.0 * (other_seconds / base_seconds - 1.0);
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

// One GFWN layer at batch 256 (256 features, K groups), forward only (phase 0) or forward
// and backward with parameter and input gradients (phase 1), against a Linear(256 -> 256)
// doing the same (phase 2 and 3): the layer's cost inside an actor update.
void BM_GfwnLayer(benchmark::State& state) {
  set_num_threads(1);
  const int groups = static_cast<int>(state.range(0));
  const int phase = static_cast<int>(state.range(1));
  std::mt19937_64 rng(5);
  fragaria::rl::nn::Gfwn gfwn(256, groups, groups, rng);
  fragaria::rl::nn::Linear linear(256, 256, rng);
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(256, 256), dy = Eigen::MatrixXf::Random(256, 256);
  Eigen::MatrixXf y, dx;
  for (auto _ : state) {
    if (phase < 2) {
      gfwn.forward(x, y);
      if (phase == 1) gfwn.backward(dy, &dx, true);
    } else {
      linear.forward(x, y);
      if (phase == 3) linear.backward(x, dy, &dx, true);
    }
    benchmark::DoNotOptimize(y.data());
  }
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
BENCHMARK_CAPTURE(BM_ExtraOverTqc, tqc, std::string("tqc"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ExtraOverTqc, tqc_dl2, std::string("tqc+dl2"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ExtraOverTqc, tqc_gfwn, std::string("tqc+gfwn"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Gemm)->Args({1, 256})->Args({2, 256})->Args({1, 512})->UseRealTime();
BENCHMARK(BM_LinearShapes)->Args({1, 0})->Args({1, 1})->Args({1, 2})->UseRealTime();

BENCHMARK(BM_GfwnLayer)
    ->ArgsProduct({{4}, {0, 1, 2, 3}})
    ->Args({8, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

BENCHMARK_MAIN();
