// The trainer end to end on the real picking world with small networks: resume
// after a kill continues byte for byte, live changes apply at the step named,
// numerical faults stop the run and keep the last good checkpoint, transfer
// carries the buffer over, and bad output directories are refused.
#include "rl/experiment/trainer.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/experiment_config.h"
#include "sim/picking_env.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("fragaria-trainer-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Small and fast, but every mechanism of the real protocol.
std::string small_config(const std::string& algo, int steps_per_epoch, int epochs,
                         const std::string& scene = "scenes/four.toml") {
  BoundConfig b;
  b.settings.set("train.scene", scene, "test");
  b.settings.set("train.algo", algo, "test");
  b.settings.set("train.seed", "3", "test");
  b.settings.set("train.steps_per_epoch", std::to_string(steps_per_epoch), "test");
  b.settings.set("train.epochs", std::to_string(epochs), "test");
  b.settings.set("agent.hidden_units", "32", "test");
  b.settings.set("agent.batch_size", "16", "test");
  b.settings.set("agent.learning_starts", "40", "test");
  b.settings.set("agent.buffer_size", "5000", "test");
  return b.settings.to_toml();
}

void run_to_end(Trainer& t) {
  while (t.step_once()) {
  }
}

TEST(Trainer, ResumeAfterKillContinuesByteForByte) {
  const fs::path a = scratch("straight"), b = scratch("killed");
  const std::string config = small_config("drfw-tqc", 120, 2);
  {
    auto t = Trainer::create(config, a);
    run_to_end(*t);
    ASSERT_TRUE(t->failure().empty()) << t->failure();
  }
  {
    auto t = Trainer::create(config, b);
    // One epoch (checkpointed at its end), then 37 steps into the next, then
    // "killed": destroyed without another checkpoint, the logs ahead of it.
    while (t->step() < 120 + 37) t->step_once();
  }
  {
    auto t = Trainer::resume(b);
    EXPECT_EQ(t->step(), 120);
    run_to_end(*t);
  }
  const std::string straight = slurp(a / "epochs.csv");
  EXPECT_EQ(std::count(straight.begin(), straight.end(), '\n'), 3);  // header + 2 epochs
  EXPECT_EQ(slurp(b / "epochs.csv"), straight);
  EXPECT_EQ(slurp(b / "episodes.csv"), slurp(a / "episodes.csv"));
  EXPECT_NE(slurp(b / "events.jsonl").find("\"type\":\"resume\""), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Trainer, ScheduledChangeAppliesAtItsStepAndIsLogged) {
  const fs::path dir = scratch("schedule");
  // K = 2 fits 32 units (norm_groups 0 = K, and K divides 32 / K), 5 does not divide 32.
  std::vector<ParamChange> schedule{{"reward.delta1", "55", 60}, {"gfwn.groups", "2", 80},
                                    {"gfwn.groups", "5", 90}};
  auto t = Trainer::create(small_config("drfw-tqc", 100, 1), dir, {}, schedule);
  run_to_end(*t);
  const std::string events = slurp(dir / "events.jsonl");
  EXPECT_NE(events.find(R"({"step":60,"type":"param","key":"reward.delta1","value":55.0,"previous":100.0)"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find(R"x({"step":80,"type":"param","key":"gfwn.groups","value":2,"previous":4,"source":"schedule","note":"GFWN layer re-initialised (K 4 -> 2)"})x"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find(R"({"step":90,"type":"error","key":"gfwn.groups","value":"5")"),
            std::string::npos);
  const std::string config = slurp(dir / "config.toml");
  EXPECT_NE(config.find("delta1 = 100.0"), std::string::npos);  // the configuration as started
  fs::remove_all(dir);
}

TEST(Trainer, ResumeKeepsLiveValuesAndTheDashboardHistory) {
  const fs::path dir = scratch("resume_live");
  std::vector<ParamChange> schedule{{"reward.delta1", "55", 30}, {"dl2.lambda0", "0.002", 40}};
  {
    auto t = Trainer::create(small_config("drfw-tqc", 50, 3), dir, {}, schedule);
    while (t->step() < 100) ASSERT_TRUE(t->step_once());  // two epochs, checkpointed
  }
  auto resumed = Trainer::resume(dir);
  // The values in effect, not config.toml's (which holds 100 and 0.001).
  EXPECT_EQ(resumed->setting("reward.delta1"), "55.0");
  EXPECT_EQ(resumed->setting("dl2.lambda0"), "0.002");
  const TrainerSnapshot s = resumed->snapshot();
  ASSERT_EQ(s.epochs.size(), 2u);
  EXPECT_EQ(s.epochs[0].epoch, 50);
  EXPECT_EQ(s.epochs[1].epoch, 100);
  EXPECT_EQ(s.change_steps, (std::vector<std::int64_t>{30, 40}));
  EXPECT_FALSE(s.recent_events.empty());
  fs::remove_all(dir);
}

TEST(Trainer, RefusesLiveChangesToPartsTheVariantLacks) {
  const fs::path dir = scratch("absent_parts");
  std::vector<ParamChange> schedule{{"gfwn.groups", "8", 10}, {"dl2.lambda0", "0.005", 20}};
  auto t = Trainer::create(small_config("tqc", 50, 1), dir, {}, schedule);
  run_to_end(*t);
  const std::string events = slurp(dir / "events.jsonl");
  EXPECT_NE(events.find(R"({"step":10,"type":"error","key":"gfwn.groups")"), std::string::npos)
      << events;
  EXPECT_NE(events.find("tqc has no GFWN layer"), std::string::npos) << events;
  EXPECT_NE(events.find(R"({"step":20,"type":"error","key":"dl2.lambda0")"), std::string::npos);
  EXPECT_EQ(events.find(R"("type":"param")"), std::string::npos) << events;
  fs::remove_all(dir);
}

TEST(Trainer, NonFiniteLossStopsAndKeepsLastCheckpoint) {
  const fs::path dir = scratch("nan");
  // In the second epoch the reward weight overflows float: the critic loss is
  // no longer finite.
  std::vector<ParamChange> schedule{{"reward.delta1", "1e300", 130}};
  auto t = Trainer::create(small_config("tqc", 100, 3), dir, {}, schedule);
  run_to_end(*t);
  EXPECT_NE(t->failure().find("critic loss"), std::string::npos) << t->failure();
  EXPECT_NE(t->failure().find("step 1"), std::string::npos) << t->failure();
  // The checkpoint of epoch 1 is the last one and is intact.
  const BlobFile f = BlobFile::load(dir / "checkpoint" / "checkpoint.bin");
  auto resumed = Trainer::resume(dir);
  EXPECT_EQ(resumed->step(), 100);
  fs::remove_all(dir);
}

TEST(Trainer, TransferCarriesNetworksAndBuffer) {
  const fs::path src = scratch("src"), dst = scratch("dst");
  {
    auto t = Trainer::create(small_config("drfw-tqc", 100, 1), src);
    run_to_end(*t);
  }
  TransferOptions transfer;
  transfer.from = src;
  auto t = Trainer::create(small_config("drfw-tqc", 100, 1, "scenes/eight.toml"), dst, transfer);
  const std::string events = slurp(dst / "events.jsonl");
  EXPECT_NE(events.find(R"("type":"transfer")"), std::string::npos);
  EXPECT_NE(events.find(R"("transitions":100)"), std::string::npos) << events;
  run_to_end(*t);
  EXPECT_TRUE(t->failure().empty()) << t->failure();
  fs::remove_all(src);
  fs::remove_all(dst);
}

TEST(Trainer, ReplayEpisodeFollowsTheRecordedSeed) {
  const fs::path dir = scratch("replay");
  {
    BoundConfig b;
    b.settings.load_toml_string(small_config("sac", 120, 1), "test");
    b.settings.set("env.max_steps", "50", "test");  // several episodes end within the run
    auto t = Trainer::create(b.settings.to_toml(), dir);
    run_to_end(*t);
  }
  int frames = 0;
  const EpisodeRecord e = replay_episode(dir, 1, true, [&](const sim::PickingEnv&) { ++frames; });
  EXPECT_EQ(frames, e.steps + 1);  // the reset and every step
  EXPECT_GE(e.steps, 1);
  EXPECT_LE(e.steps, 50);
  const std::string episodes = slurp(dir / "episodes.csv");
  EXPECT_NE(episodes.find("\n1," + std::to_string(e.seed) + ","), std::string::npos) << episodes;
  EXPECT_THROW(replay_episode(dir, 99, true, [](const sim::PickingEnv&) {}),
               std::invalid_argument);
  EXPECT_THROW(replay_episode(dir / "missing", 0, true, [](const sim::PickingEnv&) {}),
               std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Trainer, RefusesExistingOutputAndMissingRun) {
  const fs::path dir = scratch("exists");
  fs::create_directories(dir);
  EXPECT_THROW(Trainer::create(small_config("sac", 50, 1), dir), std::invalid_argument);
  EXPECT_THROW(Trainer::resume(dir / "nope"), std::invalid_argument);
  EXPECT_THROW(Trainer::resume(dir), std::invalid_argument);  // no checkpoint
  EXPECT_THROW(Trainer::create(small_config("tqc++", 50, 1), scratch("bad")), std::invalid_argument);
  EXPECT_FALSE(fs::exists(scratch("bad")));  // nothing written for bad input
  fs::remove_all(dir);
}


// train.threads = 0: the processors the process may use, at most 2, unless the sweep runner's
// FRAGARIA_THREADS_PER_RUN says how many; a malformed value is refused by name.
TEST(Trainer, AutomaticThreadsFollowTheAffinityAndTheSweep) {
  ::unsetenv("FRAGARIA_THREADS_PER_RUN");
  cpu_set_t before, one;
  ASSERT_EQ(sched_getaffinity(0, sizeof(before), &before), 0);
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &before)) {
      CPU_SET(c, &one);
      break;
    }
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  EXPECT_EQ(automatic_threads(), 1);
  ASSERT_EQ(sched_setaffinity(0, sizeof(before), &before), 0);
  EXPECT_EQ(automatic_threads(), CPU_COUNT(&before) >= 2 ? 2 : 1);

  ::setenv("FRAGARIA_THREADS_PER_RUN", "3", 1);
  EXPECT_EQ(automatic_threads(), 3);
  for (const char* bad : {"0", "65", "2x", ""}) {
    ::setenv("FRAGARIA_THREADS_PER_RUN", bad, 1);
    try {
      automatic_threads();
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("FRAGARIA_THREADS_PER_RUN = '") + bad + "'"),
                std::string::npos)
          << e.what();
    }
  }
  ::unsetenv("FRAGARIA_THREADS_PER_RUN");
}

}  // namespace
}  // namespace fragaria::rl
