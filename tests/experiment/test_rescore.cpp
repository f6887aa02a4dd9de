// Re-scoring a real (small) run's recorded episodes: the run's own weights give back the
// recorded returns; a changed delta1 gives what the hand formula says and what replaying the
// same actions under that weight returns; keys a re-score cannot answer for are refused.
#include "rl/experiment/rescore.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "rl/experiment/experiment_config.h"
#include "tests/experiment/run_test_util.h"
#include "rl/experiment/replay.h"
#include "rl/experiment/trainer.h"
#include "rl/rundir/actions.h"
#include "rl/rundir/episode_terms.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;
using test::slurp;
fs::path scratch(const std::string& name) { return test::scratch("rescore", name); }

fs::path run(const std::string& name, std::vector<ParamChange> schedule = {}) {
  const fs::path dir = scratch(name);
  const std::string config = test::small_run_config({{"train.algo", "tqc"},
                                                     {"train.seed", "11"},
                                                     {"train.steps_per_epoch", "100"},
                                                     {"train.epochs", "2"},
                                                     {"env.max_steps", "30"},
                                                     {"agent.learning_starts", "40"}});
  auto t = Trainer::create(config_from_toml(config, "test config"), dir, {}, std::move(schedule));
  while (t->step_once()) {
  }
  return dir;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

TEST(Rescore, TheRunsOwnWeightsGiveBackTheRecordedReturns) {
  const fs::path dir = run("same");
  const RunRescore r = rescore_run(dir, {}, 0);
  ASSERT_GE(r.result.episodes.size(), 5u);
  EXPECT_EQ(r.recorded_episodes, static_cast<std::int64_t>(r.result.episodes.size()));
  for (const auto& e : r.result.episodes) {
    EXPECT_TRUE(close(e.rescored, e.recorded)) << e.episode << ": " << e.rescored << " vs " << e.recorded;
    EXPECT_FALSE(e.other_weights);
    EXPECT_EQ(e.rank_before, e.rank_after);
  }
  EXPECT_EQ(r.result.moved, 0);
  EXPECT_DOUBLE_EQ(r.result.spearman_rho, 1.0);
  EXPECT_EQ(rescore_run(dir, {}, 3).result.episodes.size(), 3u);  // the last three
  fs::remove_all(dir);
}

TEST(Rescore, AChangedDelta1GivesTheHandFormulaAndTheReplayedReturn) {
  const fs::path dir = run("delta1");
  const RunRescore r = rescore_run(dir, {{"reward.delta1", "80"}}, 0);
  const auto terms = read_episode_terms(dir / kEpisodeTermsFile);
  ASSERT_EQ(terms.size(), r.result.episodes.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const sim::RewardFactors& f = terms[i].factors;
    // -delta1 sum (d + d_phi)^2 with d_phi 0.3: 20 less weight on it than the recorded 100.
    const double approach = f.distance_sq_m2 + 2 * 0.3 * f.distance_m + f.distance_steps * 0.09;
    const double expected = terms[i].episode_return + 20.0 * approach;
    EXPECT_TRUE(close(r.result.episodes[i].rescored, expected))
        << r.result.episodes[i].rescored << " vs " << expected;
    EXPECT_GT(approach, 0.0);
    // The same actions replayed under delta1 = 80 return the same (to rounding).
    auto record = find_episode_actions(dir / kActionsFile, terms[i].episode);
    ASSERT_TRUE(record.has_value());
    record->start_settings.push_back({"reward.delta1", "80"});
    const EpisodeRecord replayed = replay_actions(dir, *record, {});
    EXPECT_TRUE(close(r.result.episodes[i].rescored, replayed.episode_return))
        << r.result.episodes[i].rescored << " vs replayed " << replayed.episode_return;
  }
  fs::remove_all(dir);
}

TEST(Rescore, EpisodesBeforeALiveChangeAreMarkedAndOtherKeysRefused) {
  const fs::path dir = run("live", {{"reward.delta1", "60", 120}});
  const RunRescore r = rescore_run(dir, {}, 0);
  int before = 0, after = 0;
  const auto terms = read_episode_terms(dir / kEpisodeTermsFile);
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const auto record = find_episode_actions(dir / kActionsFile, terms[i].episode);
    const bool ended_before = record->start_step + record->steps() <= 120;
    const bool began_after = record->start_step >= 120;
    if (ended_before) before += r.result.episodes[i].other_weights ? 1 : 0;
    if (began_after) after += r.result.episodes[i].other_weights ? 0 : 1;
    if (began_after) {
      EXPECT_FALSE(r.result.episodes[i].other_weights);
    }
    if (!ended_before && !began_after) {
      EXPECT_TRUE(terms[i].reward_changed);
    }
  }
  EXPECT_GT(before, 0);  // episodes under delta1 = 100 do not give back their return at 60
  EXPECT_GT(after, 0);
  try {
    rescore_run(dir, {{"reward.risk_leaf", "9"}}, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reward.risk_leaf is kept as recorded"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("reward.delta1"), std::string::npos);
  }
  EXPECT_THROW(rescore_run(dir, {{"reward.delta1", "eighty"}}, 0), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
