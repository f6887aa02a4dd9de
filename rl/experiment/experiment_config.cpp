#include "rl/experiment/experiment_config.h"

namespace fragaria::rl {

void bind_settings(ExperimentConfig& config, Settings& settings) {
  settings.add_section("train", config.train);
  settings.add_section("env", config.env);
  settings.add_section(sim::kRewardSection, config.env.reward);
  settings.add_section(sim::kGraspSection, config.env.grasp);
  config.agent.for_each_section(
      [&](const char* section, auto& params) { settings.add_section(section, params); });
}

}  // namespace fragaria::rl
