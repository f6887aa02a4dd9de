#include "rl/experiment/rescore.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/experiment_config.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/layout.h"

namespace fragaria::rl {

const std::vector<std::string>& rescorable_keys() {
  static const std::vector<std::string> keys = {
      "reward.delta1",          "reward.delta2",
      "reward.delta3",          "reward.d_phi_m",
      "reward.theta_error_weight", "reward.theta_error_squared",
      "reward.delta3_on_finger_level", "reward.height_from_highest_finger",
      "reward.truncation_penalty", "reward.truncation_penalty_on_last_step",
      "reward.success_reward",  "reward.success_reward_grows"};
  return keys;
}

bool is_rescorable_key(const std::string& key) {
  const auto& keys = rescorable_keys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

double rescored_return(const RescoreInput& e, const sim::RewardParams& p) {
  return sim::reward_from_factors(e.factors, p) + e.r_col;
}

namespace {
// 1 for the highest value; equal values in the order given.
std::vector<int> ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  std::vector<int> rank(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i) + 1;
  return rank;
}
}  // namespace

RescoreResult rescore(const std::vector<RescoreInput>& episodes, const sim::RewardParams& base,
                      const sim::RewardParams& weights) {
  RescoreResult out;
  std::vector<double> before, after;
  for (const auto& e : episodes) {
    Rescored r;
    r.episode = e.episode;
    r.recorded = e.recorded_return;
    r.rescored = rescored_return(e, weights);
    const double again = rescored_return(e, base);
    // The sums regroup the steps' additions: equal to rounding, not bit for bit.
    r.other_weights = std::abs(again - r.recorded) > 1e-9 * std::max(1.0, std::abs(r.recorded));
    before.push_back(r.recorded);
    after.push_back(r.rescored);
    out.episodes.push_back(r);
  }
  const auto rank_before = ranks(before), rank_after = ranks(after);
  double d2 = 0;
  for (std::size_t i = 0; i < out.episodes.size(); ++i) {
    out.episodes[i].rank_before = rank_before[i];
    out.episodes[i].rank_after = rank_after[i];
    out.moved += rank_before[i] != rank_after[i] ? 1 : 0;
    const double d = rank_before[i] - rank_after[i];
    d2 += d * d;
  }
  const double n = static_cast<double>(out.episodes.size());
  if (n > 0) {
    out.mean_recorded = std::accumulate(before.begin(), before.end(), 0.0) / n;
    out.mean_rescored = std::accumulate(after.begin(), after.end(), 0.0) / n;
  }
  if (n >= 2) out.spearman_rho = 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
  return out;
}

std::vector<RescoreInput> recorded_episodes(const std::filesystem::path& run_dir, int last,
                                            std::int64_t* recorded) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path terms_file = run_dir / kEpisodeTermsFile;
  if (!fs::exists(terms_file, ec))
    throw std::invalid_argument(run_dir.string() + ": no " + std::string(kEpisodeTermsFile) +
                                " (the run was made before episodes' reward terms were recorded)");
  const auto terms = read_episode_terms(terms_file);
  if (recorded) *recorded = static_cast<std::int64_t>(terms.size());
  const std::size_t first =
      last > 0 && terms.size() > static_cast<std::size_t>(last) ? terms.size() - last : 0;
  std::vector<RescoreInput> inputs;
  for (std::size_t i = first; i < terms.size(); ++i)
    inputs.push_back({terms[i].episode, terms[i].episode_return, terms[i].factors,
                      terms[i].sums.collision});
  return inputs;
}

RunRescore rescore_run(const std::filesystem::path& run_dir,
                       const std::vector<std::pair<std::string, std::string>>& changes, int last) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    throw std::invalid_argument(run_dir.string() + ": no such run directory");
  BoundConfig bound;
  const fs::path ckpt = run_dir / kCheckpointDir / kCheckpointFile;
  if (fs::exists(ckpt, ec)) {
    bound.settings.load_toml(BlobFile::load(ckpt).at("config", ckpt), ckpt.string());
  } else if (fs::exists(run_dir / kConfigFile, ec)) {
    bound.settings.load_toml_file(run_dir / kConfigFile);
  } else {
    throw std::invalid_argument(run_dir.string() + ": not a run directory (no config.toml)");
  }
  RunRescore out;
  out.base = bound.config.env.reward;
  for (const auto& [key, value] : changes) {
    if (!is_rescorable_key(key)) {
      std::string keys;
      for (const auto& k : rescorable_keys()) keys += (keys.empty() ? "" : ", ") + k;
      throw std::invalid_argument(
          "--set " + key + "=" + value + ": " + key +
          (bound.settings.has(key) ? " is kept as recorded by a re-score (it is not a weight of "
                                     "the recorded terms)"
                                   : " is not a setting") +
          "; a re-score can change " + keys);
    }
    bound.settings.set(key, value, "--set");
  }
  out.weights = bound.config.env.reward;
  const std::vector<RescoreInput> inputs = recorded_episodes(run_dir, last, &out.recorded_episodes);
  out.result = rescore(inputs, out.base, out.weights);
  return out;
}

}  // namespace fragaria::rl
