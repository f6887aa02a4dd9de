// Gradient updates per second of each learner with the paper's networks (observation 10,
// action 7, 4 x 256 hidden, batch 256), on 1 and 2 threads, with the achieved GFLOP/s against
// the update's FLOP count (2 x multiply-adds, from Agent::macs_per_update) and the fraction of
// this core's FMA peak (measured by BM_FmaPeak's loop at start-up). Also: the variants' extra
// cost over TQC and two threads against one, each measured by alternating updates in one
// process (with and without a busy process beside it), the products that bound an update,
// and one GFWN layer. Results: docs/performance.md, "Learners".
#include "rl/agents/agent.h"
#include "rl/agents/networks.h"
#include "rl/nn/gemm.h"
#include "rl/nn/layers.h"
#include "rl/nn/optim.h"
#include "rl/nn/workers.h"

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using namespace fragaria::rl::agents;
using Clock = std::chrono::steady_clock;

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

// With adaptive = false (the benchmarks of a fixed team), a 2-thread agent runs every update
// on both threads; with true, it runs each on one or two as TeamChoice measures faster, as
// `fragaria train` does.
std::unique_ptr<Agent> paper_agent(const std::string& variant, int threads,
                                   bool adaptive = false) {
  set_num_threads(threads);
  auto agent = make_agent(variant, 10, 7, Eigen::VectorXf::Constant(7, -0.5f),
                          Eigen::VectorXf::Constant(7, 0.5f), config_for_variant(variant), 1);
  agent->set_adaptive_threads(adaptive);
  return agent;
}

// Sixteen independent chains of 16-lane fused multiply-adds, in registers: the core's peak
// (2 FLOP per lane and FMA), in GFLOP/s. Timed in this thread's CPU time, so that a run
// preempted by other processes still measures the core.
typedef float Lanes __attribute__((vector_size(64)));
double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double fma_loop_seconds(long iterations, float* sink) {
#define FRAGARIA_CHAINS(X) \
  X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) X(12) X(13) X(14) X(15)
#define FRAGARIA_START(i) Lanes acc##i = Lanes{} + static_cast<float>(i);
#define FRAGARIA_STEP(i) acc##i = acc##i * a + b;
#define FRAGARIA_SUM(i) total += acc##i;
  FRAGARIA_CHAINS(FRAGARIA_START)
  const Lanes a = Lanes{} + 0.999999f, b = Lanes{} + 1e-7f;
  const double t0 = thread_seconds();
  for (long i = 0; i < iterations; ++i) {
    FRAGARIA_CHAINS(FRAGARIA_STEP)
  }
  const double seconds = thread_seconds() - t0;
  Lanes total = Lanes{};
  FRAGARIA_CHAINS(FRAGARIA_SUM)
#undef FRAGARIA_SUM
#undef FRAGARIA_STEP
#undef FRAGARIA_START
#undef FRAGARIA_CHAINS
  *sink = total[0];
  return seconds;
}

double fma_peak_gflops() {
  static const double peak = [] {
    float sink = 0;
    double best = 1e9;
    constexpr long kIterations = 100000;
    for (int r = 0; r < 50; ++r) best = std::min(best, fma_loop_seconds(kIterations, &sink));
    benchmark::DoNotOptimize(sink);
    return 16.0 * 16.0 * 2.0 * static_cast<double>(kIterations) / best / 1e9;
  }();
  return peak;
}

void BM_FmaPeak(benchmark::State& state) {
  float sink = 0;
  constexpr long kIterations = 200000;
  double seconds = 0;
  for (auto _ : state) seconds += fma_loop_seconds(kIterations, &sink);
  benchmark::DoNotOptimize(sink);
  state.counters["GFLOP_per_s"] =
      16.0 * 16.0 * 2.0 * kIterations * static_cast<double>(state.iterations()) / seconds / 1e9;
}

void rate_counters(benchmark::State& state, const Agent& agent, double updates, double seconds) {
  const double flop = 2.0 * static_cast<double>(agent.macs_per_update());
  const double gflops = flop * updates / seconds / 1e9;
  state.counters["updates_per_s"] = updates / seconds;
  state.counters["GFLOP_per_s"] = gflops;
  state.counters["GFLOP_per_update"] = flop / 1e9;
  state.counters["of_fma_peak"] = gflops / fma_peak_gflops();
}

void BM_Update(benchmark::State& state, std::string variant) {
  auto agent = paper_agent(variant, static_cast<int>(state.range(0)));
  const ReplayBuffer buffer = random_buffer();
  std::int64_t step = 1000;
  agent->update(buffer, step);  // sizes the workspaces
  fma_peak_gflops();
  const auto t0 = Clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(agent->update(buffer, ++step));
  rate_counters(state, *agent, static_cast<double>(state.iterations()),
                std::chrono::duration<double>(Clock::now() - t0).count());
}

// One update of a, then one of b, per benchmark iteration, from step + 1 on: the seconds
// each took in all.
std::pair<double, double> alternate(benchmark::State& state, Agent& a, Agent& b,
                                    const ReplayBuffer& buffer, std::int64_t step) {
  double a_seconds = 0, b_seconds = 0;
  for (auto _ : state) {
    ++step;
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(a.update(buffer, step));
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(b.update(buffer, step));
    const auto t2 = Clock::now();
    a_seconds += std::chrono::duration<double>(t1 - t0).count();
    b_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  return {a_seconds, b_seconds};
}

// The extra cost of a variant over plain TQC, measured by alternating one update of each in
// the same process, so that both see the same clock speed and the same neighbours: a ratio
// that two separate runs, minutes apart on a shared machine, cannot give to within a few
// percent. extra_percent = 100 (t_variant / t_tqc - 1) over all iterations.
void BM_ExtraOverTqc(benchmark::State& state, std::string variant) {
  const int threads = static_cast<int>(state.range(0));
  auto base = paper_agent("tqc", threads);
  auto other = paper_agent(variant, threads);
  const ReplayBuffer buffer = random_buffer();
  std::int64_t step = 1000;
  base->update(buffer, step);
  other->update(buffer, step);
  const auto [base_seconds, other_seconds] = alternate(state, *base, *other, buffer, step);
  const double n = static_cast<double>(state.iterations());
  state.counters["tqc_ms"] = 1e3 * base_seconds / n;
  state.counters["variant_ms"] = 1e3 * other_seconds / n;
  state.counters["extra_percent"] = 100.0 * (other_seconds / base_seconds - 1.0);
}

// A CPU-bound process beside the benchmark (a child spinning on one core), ended with the
// benchmark: the machine as a build, a second training or a sweep with --jobs 2 makes it.
class BusyNeighbour {
 public:
  BusyNeighbour() {
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // also if the benchmark dies
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;
    }
  }
  ~BusyNeighbour() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  BusyNeighbour(const BusyNeighbour&) = delete;
  BusyNeighbour& operator=(const BusyNeighbour&) = delete;

 private:
  pid_t pid_ = -1;
};

// Two threads against one on the same variant, alternating one update of each (agents made
// with 1 and 2 threads); with range(0) = 1, beside a busy process. two_over_one =
// (updates/s on 2 threads) / (updates/s on 1).
void BM_TwoThreadsOverOne(benchmark::State& state, std::string variant) {
  auto one = paper_agent(variant, 1);
  auto two = paper_agent(variant, 2);
  const ReplayBuffer buffer = random_buffer();
  std::int64_t step = 1000;
  one->update(buffer, step);
  two->update(buffer, step);
  std::unique_ptr<BusyNeighbour> neighbour;
  if (state.range(0) == 1) neighbour = std::make_unique<BusyNeighbour>();
  const auto [one_seconds, two_seconds] = alternate(state, *one, *two, buffer, step);
  const double n = static_cast<double>(state.iterations());
  state.counters["one_thread_per_s"] = n / one_seconds;
  state.counters["two_threads_per_s"] = n / two_seconds;
  state.counters["two_over_one"] = one_seconds / two_seconds;
}

// The learner as `fragaria train` runs it on two threads (helpers used or not as they measure
// faster, rl/nn/team_choice.h) against one thread, alternating one update of each, beside
// range(0) busy processes (0, 1 or 2). 512 updates of each before the clock starts, so that
// the choice has settled. adaptive_over_one = (updates/s adaptive) / (updates/s on 1 thread);
// solo_share: the timed updates the adaptive agent ran on one thread.
void BM_AdaptiveOverOne(benchmark::State& state, std::string variant) {
  auto one = paper_agent(variant, 1);
  auto adaptive = paper_agent(variant, 2, true);
  const ReplayBuffer buffer = random_buffer();
  std::vector<std::unique_ptr<BusyNeighbour>> neighbours;
  for (int i = 0; i < state.range(0); ++i) neighbours.push_back(std::make_unique<BusyNeighbour>());
  std::int64_t step = 1000;
  for (int i = 0; i < 512; ++i, ++step) {
    one->update(buffer, step);
    adaptive->update(buffer, step);
  }
  const std::int64_t solo_before = adaptive->solo_updates();
  const auto [one_seconds, adaptive_seconds] = alternate(state, *one, *adaptive, buffer, step);
  const double n = static_cast<double>(state.iterations());
  state.counters["one_thread_per_s"] = n / one_seconds;
  state.counters["adaptive_per_s"] = n / adaptive_seconds;
  state.counters["adaptive_over_one"] = one_seconds / adaptive_seconds;
  state.counters["solo_share"] = static_cast<double>(adaptive->solo_updates() - solo_before) / n;
}

// The machine's own ceiling for two threads: one agent's update alone against two agents'
// updates at the same time, one on each core (independent work, one start and one end per
// pair, no split of an update). No division of one update over two cores can beat running two
// whole updates side by side, so two_cores_over_one bounds what BM_Update on 2 threads can
// reach over 1 thread here (shared caches, memory bandwidth and the clock the two busy cores
// run at all count). Iterations alternate: one update alone, then one pair.
void BM_TwoCoresAtOnce(benchmark::State& state, std::string variant) {
  auto a = paper_agent(variant, 1);
  auto b = paper_agent(variant, 1);
  const ReplayBuffer buffer = random_buffer();
  std::int64_t step = 1000;
  a->update(buffer, step);
  b->update(buffer, step);
  // The partner thread runs b's update each time `round` moves on, then reports `done`.
  std::atomic<int> round{0}, done{0};
  std::atomic<bool> stop{false};
  std::thread partner([&] {
    int seen = 0;
    while (true) {
      while (round.load(std::memory_order_acquire) == seen && !stop.load()) round.wait(seen);
      if (stop.load()) return;
      seen = round.load(std::memory_order_acquire);
      benchmark::DoNotOptimize(b->update(buffer, 1000 + seen));
      done.fetch_add(1, std::memory_order_release);
      done.notify_one();
    }
  });
  double alone_seconds = 0, pair_seconds = 0;
  int rounds = 0;
  for (auto _ : state) {
    ++step;
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(a->update(buffer, step));
    const auto t1 = Clock::now();
    round.store(++rounds, std::memory_order_release);
    round.notify_one();
    benchmark::DoNotOptimize(a->update(buffer, step));
    int d;
    while ((d = done.load(std::memory_order_acquire)) != rounds) done.wait(d);
    const auto t2 = Clock::now();
    alone_seconds += std::chrono::duration<double>(t1 - t0).count();
    pair_seconds += std::chrono::duration<double>(t2 - t1).count();
  }
  stop.store(true);
  round.fetch_add(1);
  round.notify_one();
  partner.join();
  const double n = static_cast<double>(state.iterations());
  state.counters["alone_per_s"] = n / alone_seconds;
  state.counters["pair_per_s"] = 2.0 * n / pair_seconds;
  state.counters["two_cores_over_one"] = 2.0 * alone_seconds / pair_seconds;
}

// The same for the FMA loop alone (registers only, no memory): whether the two cores' vector
// units run at full speed together. Both cases run the loop in threads started for it and
// joined (the same start cost, and the join keeps the work inside the timed span):
// fma_two_cores_over_one = 2 t_alone / t_pair (wall).
void BM_FmaTwoCoresAtOnce(benchmark::State& state) {
  constexpr long kIterations = 4000000;  // about 20 ms, so a thread's start does not count
  float sink_a = 0, sink_b = 0;
  auto timed = [&](bool pair) {
    const auto t0 = Clock::now();
    std::thread a([&] { fma_loop_seconds(kIterations, &sink_a); });
    if (pair) {
      std::thread b([&] { fma_loop_seconds(kIterations, &sink_b); });
      b.join();
    }
    a.join();
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  double alone = 0, pair = 0;
  for (auto _ : state) {
    alone += timed(false);
    pair += timed(true);
  }
  benchmark::DoNotOptimize(sink_a + sink_b);
  state.counters["fma_two_cores_over_one"] = 2.0 * alone / pair;
  state.counters["GFLOP_per_s_alone"] = 16.0 * 16.0 * 2.0 * kIterations *
                                        static_cast<double>(state.iterations()) / alone / 1e9;
}

// Products at 256^3: Eigen's, and rl/nn/gemm.h's in the three shapes of a Linear layer at
// batch 256 (y = x W^T + b with ReLU, dx = dy W with the ReLU mask, dW = dy^T x from dy^T).
void BM_Gemm(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const int n = 256;
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  Eigen::VectorXf bias = Eigen::VectorXf::Random(n);
  using namespace fragaria::rl::nn;
  for (auto _ : state) {
    if (which == 0) c.noalias() = a * b.transpose();
    if (which == 1) gemm(n, n, n, a.data(), n, {b.data(), n, 1}, c.data(), n, add_bias_relu(bias.data()));
    if (which == 2) gemm(n, n, n, a.data(), n, {b.data(), 1, n}, c.data(), n, relu_mask(a.data(), n));
    if (which == 3) gemm(n, n, n, a.data(), n, {b.data(), 1, n}, c.data(), n, store());
    if (which == 4) transpose_with_column_sums(n, n, a.data(), n, c.data(), n, bias.data());
    benchmark::DoNotOptimize(c.data());
  }
  if (which < 4) {
    state.counters["GFLOP_per_s"] = benchmark::Counter(
        2.0 * n * n * n * static_cast<double>(state.iterations()) / 1e9,
        benchmark::Counter::kIsRate);
    state.counters["of_fma_peak"] = benchmark::Counter(
        2.0 * n * n * n * static_cast<double>(state.iterations()) / 1e9 / fma_peak_gflops(),
        benchmark::Counter::kIsRate);
  }
}

// One GFWN layer at batch 256 (256 features, K groups), forward only (phase 0) or forward
// and backward with parameter and input gradients (phase 1), against a Linear(256 -> 256)
// doing the same (phase 2 and 3): the layer's cost inside an actor update.
// The layer as an update uses it: forward over s' and s (2 x 256 rows) in four parts with only
// s kept for backward, then backward over s in two parts (gradient slots 0 and 1, added).
void BM_GfwnLayerAsInAnUpdate(benchmark::State& state) {
  std::mt19937_64 rng(5);
  fragaria::rl::nn::Gfwn gfwn(256, 4, 4, rng);
  gfwn.set_gradient_slots(2);
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(512, 256), dy = Eigen::MatrixXf::Random(512, 256);
  Eigen::MatrixXf y, dx = Eigen::MatrixXf::Zero(512, 256);
  for (auto _ : state) {
    gfwn.resize(x, y);
    gfwn.keep_for_backward({256, 512});
    for (int part = 0; part < 4; ++part) gfwn.forward_rows(x, y, {128 * part, 128 * part + 128});
    for (int part = 0; part < 2; ++part)
      gfwn.backward_rows(dy, &dx, true, {256 + 128 * part, 384 + 128 * part}, part);
    gfwn.add_gradient_slots();
    benchmark::DoNotOptimize(dx.data());
  }
}

void BM_GfwnLayer(benchmark::State& state) {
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

// The actor's optimiser step as an update ends (the paper's drfw-tqc actor, 204,591
// parameters, two gradient slots from a backward pass in two halves of the batch): 0, slot 1
// added into slot 0 (add_gradient_slots) then Adam's step, on one thread; 1, the step in two
// parts of the parameters (Adam::step_part, each adding slot 1 chunk by chunk), one after the
// other on one thread; 2, the same two parts on two threads (a team of two, as the agent
// runs it). Between steps, 8 MB are written, as the critics' work does between one update's
// step and the next's, so that the step reads its moments from beyond the core's caches.
// us_per_step times the step alone.
void BM_ActorStep(benchmark::State& state) {
  const int how = static_cast<int>(state.range(0));
  OffPolicyParams common;
  GfwnParams gfwn;
  gfwn.enabled = true;
  std::mt19937_64 rng(7);
  GaussianActor actor(10, 7, common, gfwn, rng);
  actor.set_gradient_slots(2);
  const Eigen::MatrixXf obs = Eigen::MatrixXf::Random(256, 10);
  const Eigen::MatrixXf grad = Eigen::MatrixXf::Random(256, 7) * 1e-3f;
  actor.forward(obs);
  actor.prepare_backward();
  actor.backward_rows(grad, grad, {0, 128}, 0);
  actor.backward_rows(grad, grad, {128, 256}, 1);
  std::vector<ParamView> params = actor.params();
  const std::vector<std::vector<Eigen::MatrixXf*>> added{actor.gradient_slot(1)};
  fragaria::rl::nn::Adam adam(1e-4);
  adam.bind(params);
  fragaria::rl::nn::Workers workers(how == 2 ? 2 : 1);
  std::vector<float> other(2 << 20);
  double seconds = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < other.size(); i += 16) other[i] += 1.0f;
    benchmark::ClobberMemory();
    const auto t0 = Clock::now();
    if (how == 0) {
      actor.add_gradient_slots();
      adam.step();
    } else {
      adam.begin_step();
      workers.run(2, [&](int part) { adam.step_part(part, 2, added); });
    }
    seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  }
  benchmark::DoNotOptimize(other.data());
  state.counters["us_per_step"] = 1e6 * seconds / static_cast<double>(state.iterations());
}

}  // namespace

#define FRAGARIA_VARIANTS(BM, ...)                                                      \
  BENCHMARK_CAPTURE(BM, tqc, std::string("tqc")) __VA_ARGS__;                           \
  BENCHMARK_CAPTURE(BM, tqc_dl2, std::string("tqc+dl2")) __VA_ARGS__;                   \
  BENCHMARK_CAPTURE(BM, tqc_gfwn, std::string("tqc+gfwn")) __VA_ARGS__;                 \
  BENCHMARK_CAPTURE(BM, drfw_tqc, std::string("drfw-tqc")) __VA_ARGS__;                 \
  BENCHMARK_CAPTURE(BM, sac, std::string("sac")) __VA_ARGS__;                           \
  BENCHMARK_CAPTURE(BM, ddpg, std::string("ddpg")) __VA_ARGS__

FRAGARIA_VARIANTS(BM_Update, ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime());
FRAGARIA_VARIANTS(BM_ExtraOverTqc, ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime());
// range(0): 0 on its own, 1 beside a busy process.
FRAGARIA_VARIANTS(BM_TwoThreadsOverOne,
                  ->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime());
// range(0): the busy processes beside it.
BENCHMARK_CAPTURE(BM_AdaptiveOverOne, drfw_tqc, std::string("drfw-tqc"))
    ->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_AdaptiveOverOne, sac, std::string("sac"))
    ->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TwoCoresAtOnce, tqc, std::string("tqc"))
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TwoCoresAtOnce, drfw_tqc, std::string("drfw-tqc"))
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FmaPeak)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_FmaTwoCoresAtOnce)->Unit(benchmark::kMicrosecond)->UseRealTime();
// 0: Eigen x W^T; 1: y = x W^T + b, ReLU; 2: dx = dy W, mask; 3: dW = dy^T x; 4: dy^T, db.
BENCHMARK(BM_Gemm)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_ActorStep)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_GfwnLayerAsInAnUpdate)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_GfwnLayer)
    ->ArgsProduct({{4}, {0, 1, 2, 3}})
    ->Args({8, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

BENCHMARK_MAIN();
