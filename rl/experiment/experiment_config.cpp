#include "rl/experiment/experiment_config.h"

namespace fragaria::rl {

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
