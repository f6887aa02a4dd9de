// pendulum_learning --algo NAME --seed S [--steps N] [--threads T]
// Trains a variant on Gymnasium's Pendulum-v1 (tests/rl/control_tasks.h) with the Python
// libraries' defaults for this task (two hidden layers of 256, batch 256, lr 3e-4, 100
// learning-start steps, one update per step) and prints one JSON line: the mean return of 10
// deterministic evaluation episodes after every 2,000 steps, so that the curve compares with
// stable-baselines3's on the same task.
#include "rl/agents/agent.h"
#include "tests/rl/control_tasks.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

[[noreturn]] void usage(const char* why, int code = 2) {
  std::fprintf(code == 0 ? stdout : stderr,
               "%s\nusage: pendulum_learning --algo NAME --seed S [--steps N] [--threads T]\n"
               "  NAME: tqc, tqc+dl2, tqc+gfwn, drfw-tqc, sac, ddpg\n",
               why);
  std::exit(code);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fragaria::rl;
  std::string algo;
  long long seed = -1, steps = 12000;
  int threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") usage("Pendulum-v1 learning curve of one learner.", 0);
    if (i + 1 >= argc) usage(("missing value after " + arg).c_str());
    const std::string value = argv[++i];
    try {
      if (arg == "--algo")
        algo = value;
      else if (arg == "--seed")
        seed = std::stoll(value);
      else if (arg == "--steps")
        steps = std::stoll(value);
      else if (arg == "--threads")
        threads = std::stoi(value);
      else
        usage(("unknown option " + arg).c_str());
    } catch (const std::logic_error&) {
      usage(("bad number for " + arg + ": " + value).c_str());
    }
  }
  if (algo.empty() || seed < 0) usage("--algo and --seed are required");
  try {
    agents::set_num_threads(threads);
    agents::AgentConfig config = agents::config_for_variant(algo);
    config.common.hidden_layers = 2;  // the libraries' default net_arch [256, 256]
    config.common.hidden_units = 256;
    using test::Pendulum;
    auto agent = agents::make_agent(algo, Pendulum::kObsDim, Pendulum::kActDim, Pendulum::low(),
                                    Pendulum::high(), config, static_cast<std::uint64_t>(seed));
    agents::ReplayBuffer buffer(static_cast<std::size_t>(config.common.buffer_size),
                                Pendulum::kObsDim, Pendulum::kActDim,
                                static_cast<std::uint64_t>(seed) + 1);
    std::vector<std::pair<long long, double>> curve;
    std::mt19937_64 eval_rng(static_cast<std::uint64_t>(seed) + 1000);
    const auto start = std::chrono::steady_clock::now();
    test::train<Pendulum>(*agent, buffer, steps, static_cast<std::uint64_t>(seed) + 2, 2000,
                          [&](std::int64_t t) {
                            curve.emplace_back(t, test::evaluate<Pendulum>(*agent, 10, eval_rng));
                          });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("{\"algo\": \"%s\", \"seed\": %lld, \"steps\": [", algo.c_str(), seed);
    for (std::size_t i = 0; i < curve.size(); ++i)
      std::printf("%s%lld", i ? ", " : "", curve[i].first);
    std::printf("], \"mean_return\": [");
    for (std::size_t i = 0; i < curve.size(); ++i)
      std::printf("%s%.2f", i ? ", " : "", curve[i].second);
    std::printf("], \"seconds\": %.1f}\n", seconds);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pendulum_learning: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pendulum_learning: %s\n", e.what());
    return 1;
  }
}
