// The trainer's records beyond the paper's logs on a small deterministic run: learner.csv's
// columns against values known by hand (the updates from learning_starts and train_freq,
// alpha before any update, lambda from Eq. 17) and against the updates' own figures, and the
// same files after a kill and a resume.
#include "rl/experiment/run_records.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/experiment/experiment_config.h"
#include "tests/experiment/run_test_util.h"
#include "rl/experiment/trainer.h"
#include "rl/experiment/trainer_state.h"
#include "rl/rundir/layout.h"
#include "rl/rundir/learner.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;
using test::slurp;
fs::path scratch(const std::string& name) { return test::scratch("records", name); }

// Three epochs of 60 steps; updates from step 71 on, every `train_freq` steps.
std::string config(int train_freq) {
  return test::small_run_config({{"train.algo", "drfw-tqc"},
                                 {"train.seed", "2"},
                                 {"train.steps_per_epoch", "60"},
                                 {"train.epochs", "3"},
                                 {"env.max_steps", "40"},
                                 {"agent.learning_starts", "70"},
                                 {"agent.train_freq", std::to_string(train_freq)},
                                 {"dl2.horizon_steps", "1000"}});
}

TEST(RunRecords, LearnerColumnsAgainstHandValuesAndTheUpdatesOwnFigures) {
  const fs::path dir = scratch("one_update");
  // train_freq 60: one update at step 120 (epoch 2) and one at 180 (epoch 3).
  auto t = Trainer::create(config_from_toml(config(60), "test config"), dir);
  RunControl control;
  ASSERT_EQ(t->run(control), RunState::Finished);
  const TrainerSnapshot s = t->snapshot();
  const auto rows = read_learner(dir / kLearnerFile);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].epoch, 60);
  EXPECT_EQ(rows[0].updates, 0);
  EXPECT_EQ(rows[0].epoch_updates, 0);
  EXPECT_TRUE(std::isnan(rows[0].critic_loss));  // no update yet: an empty cell
  EXPECT_TRUE(std::isnan(rows[0].entropy));
  EXPECT_EQ(rows[0].alpha, 1.0);  // agent.initial_alpha, not yet learned
  EXPECT_EQ(rows[0].lambda, 0.0);
  EXPECT_EQ(rows[1].updates, 1);
  EXPECT_EQ(rows[2].updates, 2);
  EXPECT_EQ(rows[2].epoch_updates, 1);
  // Eq. 17 at the update of step 120 and of step 180: 1e-3 (1 - t / 1000).
  EXPECT_NEAR(rows[1].lambda, 1e-3 * (1 - 120.0 / 1000), 1e-9);
  EXPECT_NEAR(rows[2].lambda, 1e-3 * (1 - 180.0 / 1000), 1e-9);
  // One update in the epoch: its mean is that update's own figures, as the dashboard got them.
  EXPECT_EQ(rows[2].critic_loss, s.critic_loss);
  EXPECT_EQ(rows[2].actor_loss, s.actor_loss);
  EXPECT_EQ(rows[2].dl2_term, s.dl2_term);
  EXPECT_EQ(rows[2].alpha, s.alpha);
  EXPECT_NE(rows[2].alpha, 1.0);  // learned by then
  EXPECT_TRUE(std::isfinite(rows[2].entropy));
  EXPECT_GT(rows[2].steps_per_s, 0.0);
  ASSERT_EQ(s.learner.size(), 3u);
  EXPECT_EQ(s.learner[2].critic_loss, rows[2].critic_loss);
  fs::remove_all(dir);
}

// learner.csv without its rate columns (wall clock), which differ between runs.
std::string without_rates(const fs::path& file) {
  std::string out;
  for (const auto& r : read_learner(file)) {
    LearnerRow copy = r;
    copy.steps_per_s = copy.updates_per_s = 0;
    out += format_learner_row(copy) + "\n";
  }
  return out;
}

TEST(RunRecords, AKilledAndResumedRunWritesTheSameRecords) {
  const fs::path a = scratch("straight"), b = scratch("killed");
  {
    auto t = Trainer::create(config_from_toml(config(1), "test config"), a);
    while (t->step_once()) {
    }
  }
  {
    auto t = Trainer::create(config_from_toml(config(1), "test config"), b);
    while (t->step() < 60 + 47) t->step_once();  // 47 steps after the epoch-1 checkpoint
  }
  {
    auto t = Trainer::resume(b);
    while (t->step_once()) {
    }
  }
  const auto rows = read_learner(a / kLearnerFile);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].epoch_updates, 50);  // steps 71 to 120
  EXPECT_EQ(rows[2].epoch_updates, 60);
  EXPECT_EQ(rows[2].updates, 110);
  EXPECT_EQ(without_rates(b / kLearnerFile), without_rates(a / kLearnerFile));
  EXPECT_EQ(slurp(b / "episode_terms.csv"), slurp(a / "episode_terms.csv"));
  EXPECT_EQ(slurp(b / "actions.bin"), slurp(a / "actions.bin"));
  fs::remove_all(a);
  fs::remove_all(b);
}

// What a sweep may clear when a run died before its first checkpoint: every name the trainer
// wrote, and nothing a user put there.
TEST(RunRecords, EveryFileTheTrainerWritesIsARunFile) {
  const fs::path dir = scratch("names");
  {
    auto t = Trainer::create(config_from_toml(config(60), "test config"), dir);
    RunControl control;
    ASSERT_EQ(t->run(control), RunState::Finished);
  }
  int names = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_TRUE(is_run_file(e.path().filename().string())) << e.path();
    ++names;
  }
  EXPECT_GE(names, 9);  // config, four paper logs, three records, checkpoint/
  EXPECT_TRUE(is_run_file(".lock"));
  EXPECT_TRUE(is_run_file("epochs.csv.tmp"));
  EXPECT_FALSE(is_run_file("notes.txt"));
  EXPECT_FALSE(is_run_file("epochs.csv.bak"));
  EXPECT_FALSE(is_run_file(""));
  fs::remove_all(dir);
}

// The trainer's state through a checkpoint's blob: every field comes back (the episode's
// factors and touches excepted: a resume's replay gives them), the metrics count resets as
// the setting says, and a damaged or foreign blob is refused.
TEST(TrainerState, EncodedAndDecodedEveryFieldComesBack) {
  TrainerState s;
  s.step = 12345;
  s.epochs_done = 6;
  s.episode = 41;
  s.now.seed = 18446744073709551615ull;
  s.now.start_step = 12300;
  s.now.actions = {0.25f, -1.5f, 3e-8f};
  s.now.changes = {{3, "reward.delta1", "80"}, {40, "gfwn.groups", "8"}};
  s.now.start_config = "[reward]\ndelta1 = 100.0\n";
  s.now.sums.episode_return = -123.456;
  s.now.sums.r_dis = -100.5;
  s.now.sums.r_tru = -2;
  s.now.sums.r_col = -25;
  s.now.sums.r_suc = 500;
  s.now.sums.factors.steps = 45;  // not in the blob
  s.now.angle_sum = 0.375;
  s.now.picks = 2;
  s.now.touching = {{1, 2}, {3, 0}};
  s.now.obs = {1.f, 2.f};
  s.metrics.on_step(-5.0, 1, {});
  s.metrics.on_episode_end(true, false, 12000);
  s.episode_seeds.seed(99);
  s.episode_seeds.discard(7);
  s.schedule_next = 2;
  s.logs = {100, 200, 300, 400};
  const std::string blob = encode_trainer_state(s);
  const TrainerState b = decode_trainer_state(blob, true);
  EXPECT_EQ(b.step, 12345);
  EXPECT_EQ(b.epochs_done, 6);
  EXPECT_EQ(b.episode, 41);
  EXPECT_EQ(b.now.seed, s.now.seed);
  EXPECT_EQ(b.now.start_step, 12300);
  EXPECT_EQ(b.now.actions, s.now.actions);
  ASSERT_EQ(b.now.changes.size(), 2u);
  EXPECT_EQ(b.now.changes[1].episode_step, 40);
  EXPECT_EQ(b.now.changes[1].key, "gfwn.groups");
  EXPECT_EQ(b.now.changes[1].value, "8");
  EXPECT_EQ(b.now.start_config, s.now.start_config);
  EXPECT_EQ(b.now.sums.episode_return, -123.456);
  EXPECT_EQ(b.now.sums.r_dis, -100.5);
  EXPECT_EQ(b.now.sums.r_tru, -2);
  EXPECT_EQ(b.now.sums.r_col, -25);
  EXPECT_EQ(b.now.sums.r_suc, 500);
  EXPECT_EQ(b.now.sums.factors.steps, 0);
  EXPECT_EQ(b.now.angle_sum, 0.375);
  EXPECT_EQ(b.now.picks, 2);
  EXPECT_EQ(b.now.touching, s.now.touching);
  EXPECT_EQ(b.now.obs, s.now.obs);
  const EpochRow row = b.metrics.peek(12345);
  EXPECT_EQ(row.reset_count, 1);
  EXPECT_EQ(row.success_count, 1);
  EXPECT_EQ(row.first_success, 12000);
  EXPECT_EQ(row.reward, -5.0);
  EXPECT_EQ(row.collision, 1);
  // The metrics count as the setting says: at the step of an episode's end, counting resets
  // leaves out the reset that follows it (the next epoch's).
  for (const bool count_resets : {true, false}) {
    TrainerState c = decode_trainer_state(blob, count_resets);
    c.metrics.on_episode_end(false, false, 12400);
    EXPECT_EQ(c.metrics.peek(12400).reset_count, count_resets ? 1 : 2);
  }
  std::mt19937_64 expected(99);
  expected.discard(7);
  std::mt19937_64 seeds = b.episode_seeds;
  EXPECT_EQ(seeds(), expected());
  EXPECT_EQ(b.schedule_next, 2u);
  EXPECT_EQ(b.logs.events, 400u);
  EXPECT_EQ(b.logs.episodes, 200u);
  EXPECT_EQ(encode_trainer_state(b), blob);  // the same bytes again
  const CheckpointPoint p = decode_checkpoint_point(blob);
  EXPECT_EQ(p.step, 12345);
  EXPECT_EQ(p.epochs, 6);
  EXPECT_THROW(decode_trainer_state(blob.substr(0, blob.size() - 3), true), std::invalid_argument);
  std::string other = blob;
  other[0] = 2;  // another version
  EXPECT_THROW(decode_checkpoint_point(other), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::rl
