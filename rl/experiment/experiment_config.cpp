#include "rl/experiment/experiment_config.h"

#include <sched.h>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace fragaria::rl {

int automatic_threads() {
  if (const char* given = std::getenv("FRAGARIA_THREADS_PER_RUN")) {
    const std::string text = given;
    std::size_t used = 0;
    int threads = 0;
    try {
      threads = std::stoi(text, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used != text.size() || threads < 1 || threads > 64)
      throw std::invalid_argument("FRAGARIA_THREADS_PER_RUN = '" + text +
                                  "': expected a whole number from 1 to 64");
    return threads;
  }
  constexpr int kUseful = 2;
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  const int allowed = sched_getaffinity(0, sizeof(cpus), &cpus) == 0 ? CPU_COUNT(&cpus) : 1;
  return std::clamp(allowed, 1, kUseful);
}

void bind_settings(ExperimentConfig& config, Settings& settings) {
  settings.add_section("train", config.train);
  settings.add_section(sim::kEnvSection, config.env,
                       [](const sim::EnvParams& p) { sim::validate(p); });
  settings.add_section(sim::kRewardSection, config.env.reward,
                       [](const sim::RewardParams& p) { sim::validate(p); });
  settings.add_section(sim::kGraspSection, config.env.grasp,
                       [](const sim::GraspParams& p) { sim::validate(p); });
  config.agent.for_each_section(
      [&](const char* section, auto& params) { settings.add_section(section, params); });
}

}  // namespace fragaria::rl
