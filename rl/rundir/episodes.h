// episodes.csv, one row per ended episode (docs/run-directory.md): the record, its row
// writer and its reader.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sim/contacts.h"
#include "sim/reward.h"

namespace fragaria::rl {

inline constexpr std::string_view kEpisodesFile = "episodes.csv";

// One ended episode, as episodes.csv records it.
struct EpisodeRecord {
  std::int64_t episode = 0;
  std::uint64_t seed = 0;
  std::int64_t start_step = 0;
  int steps = 0;
  double episode_return = 0.0;
  int picks = 0;
  int targets = 0;
  bool success = false;
  bool terminated = false;
  bool truncated = false;
  double ee[3] = {0, 0, 0};
  double target[3] = {0, 0, 0};
  bool grasp_correct = false;
  double mean_angle_error = 0.0;  // NaN when the episode picked nothing
  // Not in episodes.csv (episode_terms.csv holds them): sums of each reward term over the
  // episode, what the weighted ones multiply, and the steps that touched each kind.
  double r_dis = 0, r_tru = 0, r_col = 0, r_suc = 0;
  sim::RewardFactors factors;
  std::array<int, sim::kContactKindCount> touch_steps{};
};

// Header of episodes.csv and one formatted row.
extern const char* const kEpisodesHeader;
std::string format_episode_row(const EpisodeRecord& e);

// Reads episodes.csv (a live run's row still being written is left out). Throws
// std::invalid_argument naming the file, line and column.
std::vector<EpisodeRecord> read_episodes(const std::filesystem::path& file);

// The newest `count` episodes of a run directory (episodes.csv), newest last, each with its
// reward-term sums, factors and touch counts from episode_terms.csv where that file holds
// the episode: what a dashboard shows of a resumed, forked or watched run.
struct RecentEpisodes {
  std::deque<EpisodeRecord> episodes;
  bool with_terms = false;  // every one of them found in episode_terms.csv
};
// A run without episodes.csv gives none. Throws std::invalid_argument as the readers do.
RecentEpisodes read_recent_episodes(const std::filesystem::path& run_dir, std::size_t count);

}  // namespace fragaria::rl
