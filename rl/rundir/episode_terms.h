// episode_terms.csv: per ended episode, the reward terms as they were summed and what the
// weighted ones multiply (sim::RewardFactors), and the steps in which the arm touched each
// kind of object, so that recorded episodes can be re-scored under new weights
// (`fragaria rescore`, the TUI's parameter panel) without running them again.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/contacts.h"
#include "sim/reward.h"

namespace fragaria::rl {

inline constexpr std::string_view kEpisodeTermsFile = "episode_terms.csv";

struct EpisodeTerms {
  std::int64_t episode = 0;
  double episode_return = 0;  // as episodes.csv records it
  sim::RewardTerms sums;      // r_dis, r_tru, r_col, r_suc summed over the episode
  sim::RewardFactors factors;
  // Steps in which the arm touched each kind (sim::ContactKind order).
  std::array<int, sim::kContactKindCount> touch_steps{};
  bool reward_changed = false;  // a reward setting changed during the episode
};

// The header line and one row.
std::string episode_terms_header();
std::string format_episode_terms_row(const EpisodeTerms& t);

// Reads episode_terms.csv (a live run's row still being written is left out). Throws
// std::invalid_argument naming the file, line and column.
std::vector<EpisodeTerms> read_episode_terms(const std::filesystem::path& file);

// Adds one to each kind touched in a step's contacts.
void add_touch_steps(std::span<const sim::Contact> contacts,
                     std::array<int, sim::kContactKindCount>& steps);

}  // namespace fragaria::rl
