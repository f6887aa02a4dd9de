// The variants and the flags each implies (rl/agents/config.h). Apart from the agents
// themselves: the settings read them (train.algo's choices) wherever a configuration is
// read, with or without a learner.
#include "rl/agents/config.h"

#include <stdexcept>

namespace fragaria::rl::agents {
namespace {

std::string joined_variants() {
  std::string out;
  for (const auto& name : variant_names()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names{"tqc",      "tqc+dl2", "tqc+gfwn",
                                              "drfw-tqc", "sac",     "ddpg"};
  return names;
}

void apply_variant_flags(std::string_view variant, AgentConfig& config) {
  bool known = false;
  for (const auto& name : variant_names()) known = known || name == variant;
  if (!known)
    throw std::invalid_argument("unknown agent variant '" + std::string(variant) +
                                "': expected one of " + joined_variants());
  config.gfwn.enabled = variant == "tqc+gfwn" || variant == "drfw-tqc";
  config.dl2.enabled = variant == "tqc+dl2" || variant == "drfw-tqc";
}

AgentConfig config_for_variant(std::string_view variant) {
  AgentConfig config;
  apply_variant_flags(variant, config);
  return config;
}

}  // namespace fragaria::rl::agents
