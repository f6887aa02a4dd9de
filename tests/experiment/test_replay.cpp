// Replays of recorded episodes against a real (small) run: every ended episode, from every
// epoch, live changes and a kill-and-resume included, replays to the same steps, return (bit
// for bit), picks and ending as episodes.csv records; a changed world is a mismatch, not a
// video; the episode in progress replays to the trainer's own state.
#include "rl/experiment/replay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <algorithm>

#include "rl/experiment/experiment_config.h"
#include "tests/experiment/run_test_util.h"
#include "rl/experiment/trainer.h"
#include "rl/rundir/episodes.h"
#include "sim/picking_env.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;
using test::slurp;
fs::path scratch(const std::string& name) { return test::scratch("replay", name); }

// Three epochs of 100 steps, episodes of at most 40 steps, the actor acting from step 40.
std::string small_config(const std::string& algo) {
  return test::small_run_config({{"train.algo", algo},
                                 {"train.seed", "5"},
                                 {"train.steps_per_epoch", "100"},
                                 {"train.epochs", "3"},
                                 {"env.max_steps", "40"},
                                 {"agent.learning_starts", "40"}});
}

// A run with live reward changes (one between episodes' resets, one within an episode) and
// a kill after epoch 1 followed by a resume.
fs::path recorded_run(const std::string& name) {
  const fs::path dir = scratch(name);
  const std::vector<ParamChange> schedule{{"reward.delta1", "60", 70},
                                          {"reward.d_phi_m", "0.2", 150},
                                          {"grasp.grasp_radius_m", "0.1", 215}};
  {
    auto t = Trainer::create(config_from_toml(small_config("drfw-tqc"), "test config"), dir, {}, schedule);
    while (t->step() < 100 + 23) t->step_once();  // killed 23 steps after the checkpoint
  }
  auto t = Trainer::resume(dir, schedule);
  while (t->step_once()) {
  }
  EXPECT_TRUE(t->failure().empty()) << t->failure();
  return dir;
}

TEST(Replay, EveryRecordedEpisodeReplaysExactlyAsEpisodesCsvRecordsIt) {
  const fs::path dir = recorded_run("exact");
  const auto rows = read_episodes(dir / kEpisodesFile);
  ASSERT_GE(rows.size(), 6u);
  int epochs_seen[3] = {0, 0, 0};
  for (const EpisodeRecord& row : rows) {
    int frames = 0;
    const EpisodeRecord got =
        replay_recorded_episode(dir, row.episode, [&](const sim::PickingEnv&) { ++frames; });
    EXPECT_EQ(got.steps, row.steps) << "episode " << row.episode;
    EXPECT_EQ(got.episode_return, row.episode_return) << "episode " << row.episode;  // bit for bit
    EXPECT_EQ(got.picks, row.picks);
    EXPECT_EQ(got.truncated, row.truncated);
    EXPECT_EQ(got.terminated, row.terminated);
    EXPECT_EQ(frames, row.steps + 1);  // the reset and every step
    ++epochs_seen[std::min<std::int64_t>(row.start_step / 100, 2)];
  }
  // Episodes from every epoch, those before and after the kill and every live change.
  EXPECT_GT(epochs_seen[0], 0);
  EXPECT_GT(epochs_seen[1], 0);
  EXPECT_GT(epochs_seen[2], 0);
  // The change at step 215 fell within an episode: its record holds it at its episode step.
  bool within = false;
  for (const auto& r : read_episode_actions(dir / kActionsFile))
    for (const auto& c : r.changes)
      within |= c.key == "grasp.grasp_radius_m" && c.episode_step == 215 - r.start_step &&
                c.episode_step > 0;
  EXPECT_TRUE(within);
  fs::remove_all(dir);
}

TEST(Replay, AChangedWorldIsAMismatchNamingTheField) {
  const fs::path dir = recorded_run("mismatch");
  // The configuration the run started from, edited after the run: delta1 200 instead of 100.
  std::string config = slurp(dir / "config.toml");
  const auto at = config.find("delta1 = 100.0");
  ASSERT_NE(at, std::string::npos);
  config.replace(at, 14, "delta1 = 200.0");
  std::ofstream(dir / "config.toml", std::ios::binary) << config;
  try {
    replay_recorded_episode(dir, 0, {});
    FAIL() << "no mismatch reported";
  } catch (const ReplayMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("episode 0 of"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("differs from episodes.csv in return"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(replay_recorded_episode(dir, 9999, {}), std::invalid_argument);
  EXPECT_THROW(replay_recorded_episode(dir / "missing", 0, {}), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Replay, TheEpisodeInProgressIsTheStartOfTheEpisodeAsItEnds) {
  const fs::path dir = scratch("now");
  const std::vector<ParamChange> schedule{{"reward.delta1", "70", 52}};
  EpisodeActions now;
  {
    auto t = Trainer::create(config_from_toml(small_config("sac"), "test config"), dir, {}, schedule);
    while (t->step() < 140) ASSERT_TRUE(t->step_once());
    RunControl control;
    control.stop = true;
    t->run(control);  // stops with a checkpoint; the snapshot holds the episode in progress
    now = t->snapshot().episode_now;
    EXPECT_EQ(now.start_step + now.steps(), 140);
    ASSERT_GT(now.steps(), 0);
  }
  const fs::path file = dir / "now.actions";
  write_episode_actions_file(file, now);
  const auto records = read_episode_actions(file);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].actions, now.actions);
  const EpisodeRecord part = replay_actions(dir, records[0], {});
  EXPECT_EQ(part.steps, now.steps());
  // The run goes on from its checkpoint: the episode's record, once it has ended, begins with
  // the actions the TUI was given, from the same reset.
  auto t = Trainer::resume(dir);
  while (t->step_once()) {
  }
  const auto ended = find_episode_actions(dir / kActionsFile, now.episode);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->seed, now.seed);
  EXPECT_EQ(ended->start_settings, now.start_settings);
  ASSERT_GE(ended->actions.size(), now.actions.size());
  EXPECT_TRUE(std::equal(now.actions.begin(), now.actions.end(), ended->actions.begin()));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
