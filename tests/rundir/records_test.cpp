// episodes.csv, episode_terms.csv and learner.csv: rows read back exactly as written, a row
// still being written left out, another build's header refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rl/rundir/episode_terms.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/learner.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;

class RunFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fragaria-records-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(RunFiles, EpisodeRowsReadBackExactly) {
  EpisodeRecord e;
  e.episode = 12;
  e.seed = 18446744073709551557ull;
  e.start_step = 480;
  e.steps = 33;
  e.episode_return = -1234.5678901234567;
  e.picks = 1;
  e.targets = 4;
  e.terminated = true;
  e.ee[1] = 0.1 + 0.2;  // 0.30000000000000004
  e.mean_angle_error = std::nan("");
  const auto rows = read_episodes(write("episodes.csv", std::string(kEpisodesHeader) + "\n" +
                                                           format_episode_row(e) + "\n" +
                                                           format_episode_row(e)));  // live
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].seed, e.seed);
  EXPECT_EQ(rows[0].episode_return, e.episode_return);
  EXPECT_EQ(rows[0].ee[1], 0.1 + 0.2);
  EXPECT_TRUE(rows[0].terminated);
  EXPECT_TRUE(std::isnan(rows[0].mean_angle_error));
}

TEST_F(RunFiles, EpisodeTermsReadBackExactly) {
  EpisodeTerms t;
  t.episode = 3;
  t.episode_return = -57.25;
  t.sums.distance = -60.5;
  t.sums.collision = -5;
  t.factors.steps = 40;
  t.factors.distance_steps = 39;
  t.factors.distance_sq_m2 = 1.0 / 3.0;
  t.factors.pick_ordinals = 3;
  t.touch_steps[4] = 7;  // leaves
  t.reward_changed = true;
  const auto file = write("episode_terms.csv", episode_terms_header() + "\n" +
                                                   format_episode_terms_row(t) + "\n");
  const auto rows = read_episode_terms(file);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].factors.distance_sq_m2, 1.0 / 3.0);
  EXPECT_EQ(rows[0].factors.distance_steps, 39);
  EXPECT_EQ(rows[0].factors.pick_ordinals, 3);
  EXPECT_EQ(rows[0].touch_steps[4], 7);
  EXPECT_EQ(rows[0].sums.collision, -5);
  EXPECT_TRUE(rows[0].reward_changed);
  EXPECT_NE(episode_terms_header().find(",touch_leaf,"), std::string::npos);
  try {
    read_episode_terms(write("old.csv", "episode,return\n1,2\n"));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("old.csv:1: the header is not this build's"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(RunFiles, LearnerRowsAreMeansOfTheEpochsUpdates) {
  LearnerSums s;
  s.updates = 4;
  s.critic_loss = 10;  // 2.5 a mean
  s.actor_loss = -2;
  s.entropy = 6;
  s.lambda = 0.0009;
  const LearnerRow r = learner_row(s, 200, 150, 0.5, 80, 60);
  EXPECT_EQ(r.critic_loss, 2.5);
  EXPECT_EQ(r.actor_loss, -0.5);
  EXPECT_EQ(r.entropy, 1.5);
  EXPECT_EQ(r.epoch_updates, 4);
  EXPECT_EQ(learner_value(r, "lambda"), 0.0009);
  EXPECT_THROW(learner_value(r, "reward"), std::invalid_argument);
  const LearnerRow none = learner_row(LearnerSums{}, 100, 0, 1.0, 80, 0);
  EXPECT_TRUE(std::isnan(none.critic_loss));
  const auto rows = read_learner(write("learner.csv", learner_header() + "\n" +
                                                         format_learner_row(none) + "\n" +
                                                         format_learner_row(r) + "\n"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(std::isnan(rows[0].critic_loss));  // an empty cell
  EXPECT_EQ(rows[1].critic_loss, 2.5);
  EXPECT_EQ(rows[1].updates, 150);
}

}  // namespace
}  // namespace fragaria::rl
