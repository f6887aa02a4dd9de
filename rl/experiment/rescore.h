// Re-scoring recorded episodes under new reward weights: the return each would have had
// with the weighted terms (r_dis, r_tru and the picks' r_suc, sim::reward_from_factors)
// computed from what they multiply, the collision term and the other success terms as they
// were recorded; and how the episodes' ranking by return changes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "sim/reward.h"

namespace fragaria::rl {

// The reward settings a re-score can change ("reward.delta1", ...): the weights and
// switches of the weighted terms. The rest (collision risks, touch and home terms) are
// kept as recorded, so a re-score cannot answer for them.
const std::vector<std::string>& rescorable_keys();
bool is_rescorable_key(const std::string& key);

struct RescoreInput {
  std::int64_t episode = 0;
  double recorded_return = 0;
  sim::RewardFactors factors;
  double r_col = 0;  // the collision term as recorded
};

struct Rescored {
  std::int64_t episode = 0;
  double recorded = 0, rescored = 0;
  int rank_before = 0, rank_after = 0;  // 1: the highest return among the episodes given
  // The recorded return is not what `base` gives (the episode ran under other weights: a
  // live change came after it, or during it).
  bool other_weights = false;
};

struct RescoreResult {
  std::vector<Rescored> episodes;  // in the order given
  double mean_recorded = 0, mean_rescored = 0;
  int moved = 0;                   // episodes whose rank changed
  double spearman_rho = 1;         // rank correlation of before and after (1 when n < 2)
};

// The episode's return under `p`.
double rescored_return(const RescoreInput& e, const sim::RewardParams& p);

// Every episode under `weights`; `base` are the weights the run has (for other_weights).
RescoreResult rescore(const std::vector<RescoreInput>& episodes, const sim::RewardParams& base,
                      const sim::RewardParams& weights);

// The last `last` (0: all) episodes of the run's episode_terms.csv as re-score inputs, and
// in `recorded` (when given) how many it holds. Throws std::invalid_argument for a missing
// or damaged file.
std::vector<RescoreInput> recorded_episodes(const std::filesystem::path& run_dir, int last,
                                            std::int64_t* recorded = nullptr);

// A run's recorded episodes (episode_terms.csv, the last `last` of them; 0: all) re-scored
// with `changes` ("reward.delta1", "80") over the weights the run has now (its checkpoint's
// settings, live changes included; config.toml's before its first checkpoint). Throws
// std::invalid_argument for a missing run or file, a key that cannot be re-scored (naming
// those that can) and an invalid value.
struct RunRescore {
  sim::RewardParams base, weights;
  std::int64_t recorded_episodes = 0;  // in the run
  RescoreResult result;
};
RunRescore rescore_run(const std::filesystem::path& run_dir,
                       const std::vector<std::pair<std::string, std::string>>& changes, int last);

}  // namespace fragaria::rl
