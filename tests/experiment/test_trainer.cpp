// The trainer end to end on the real picking world with small networks: resume
// after a kill continues byte for byte, live changes apply at the step named,
// numerical faults stop the run and keep the last good checkpoint, transfer
// carries the buffer over, and bad output directories are refused.
#include "rl/experiment/trainer.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cstdlib>
#include <deque>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <sstream>

#include "sim/input/input_error.h"
#include "rl/agents/replay_buffer.h"
#include "rl/experiment/binary_io.h"
#include "rl/experiment/evaluation.h"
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
ExperimentConfig small_config(const std::string& algo, int steps_per_epoch, int epochs,
                              const std::string& scene = "scenes/four.toml") {
  ExperimentConfig c;
  c.train.scene = scene;
  c.train.algo = algo;
  c.train.seed = 3;
  c.train.steps_per_epoch = steps_per_epoch;
  c.train.epochs = epochs;
  c.agent.common.hidden_units = 32;
  c.agent.common.batch_size = 16;
  c.agent.common.learning_starts = 40;
  c.agent.common.buffer_size = 5000;
  return c;
}

std::string refusal(const ExperimentConfig& config, const fs::path& dir,
                    const std::vector<ParamChange>& schedule) {
  try {
    Trainer::create(config, dir, {}, schedule);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

void run_to_end(Trainer& t) {
  while (t.step_once()) {
  }
}

TEST(Trainer, ResumeAfterKillContinuesByteForByte) {
  const fs::path a = scratch("straight"), b = scratch("killed");
  const ExperimentConfig config = small_config("drfw-tqc", 120, 2);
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
  std::vector<ParamChange> schedule{{"reward.delta1", "55", 60, "s.txt:1"},
                                    {"gfwn.groups", "2", 80, "s.txt:2"}};
  auto t = Trainer::create(small_config("drfw-tqc", 100, 1), dir, {}, schedule);
  run_to_end(*t);
  const std::string events = slurp(dir / "events.jsonl");
  EXPECT_NE(events.find(R"({"step":60,"type":"param","key":"reward.delta1","value":55.0,"previous":100.0)"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find(R"x({"step":80,"type":"param","key":"gfwn.groups","value":2,"previous":4,"source":"schedule","note":"GFWN layer re-initialised (K 4 -> 2)"})x"),
            std::string::npos)
      << events;
  const std::string config = slurp(dir / "config.toml");
  EXPECT_NE(config.find("delta1 = 100.0"), std::string::npos);  // the configuration as started
  fs::remove_all(dir);
}

// Every line is checked, in step order, before anything is written: a K that would be
// refused at step 90 (after the change to 2 at step 80) stops the run before it starts.
TEST(Trainer, AScheduleWithABadValueWritesNothing) {
  const fs::path dir = scratch("bad_schedule");
  const ExperimentConfig config = small_config("drfw-tqc", 100, 1);
  EXPECT_EQ(refusal(config, dir,
                    {{"gfwn.groups", "2", 80, "s.txt:2"}, {"gfwn.groups", "5", 90, "s.txt:3"}}),
            "s.txt:3: gfwn.groups = 5: expected K dividing agent.hidden_units = 32 and "
            "gfwn.norm_groups (0: K) dividing 32 / K: with norm_groups = 0, K is one of 1, 2, 4");
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(refusal(config, dir, {{"reward.delta1", "abc", 10, "s.txt:1"}}),
            "s.txt:1: reward.delta1 = 'abc': expected a number (decimal or scientific "
            "notation, e.g. 80 or 1e-3)");
  EXPECT_EQ(refusal(config, dir, {{"reward.delta1", "nan", 10, "s.txt:1"}}).substr(0, 36),
            "s.txt:1: reward.delta1 = 'nan': expe");
  EXPECT_EQ(refusal(config, dir, {{"train.epochs", "3", 10, "s.txt:4"}}).substr(0, 61),
            "s.txt:4: train.epochs = '3': cannot change while a run trains");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Trainer, ResumeKeepsLiveValuesAndTheDashboardHistory) {
  const fs::path dir = scratch("resume_live");
  std::vector<ParamChange> schedule{{"reward.delta1", "55", 30, "s.txt:1"},
                                    {"dl2.lambda0", "0.002", 40, "s.txt:2"}};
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

// A resumed run's dashboard and a fork's show the episodes that ended before, with their
// reward terms (episodes.csv joined with episode_terms.csv), not an empty panel until the
// next episode ends. 20-step episodes: five of them in 100 steps.
TEST(Trainer, AResumedOrForkedRunShowsItsLastEpisodes) {
  const fs::path dir = scratch("resume_episodes"), fork_dir = scratch("fork_episodes");
  ExperimentConfig c = small_config("tqc", 50, 4);
  c.env.max_steps = 20;
  std::deque<EpisodeRecord> before;
  {
    auto t = Trainer::create(c, dir);
    while (t->step() < 100) ASSERT_TRUE(t->step_once());  // two epochs, checkpointed
    before = t->snapshot().recent_episodes;
  }
  ASSERT_EQ(before.size(), 5u);
  const auto same = [&](const std::deque<EpisodeRecord>& shown) {
    ASSERT_EQ(shown.size(), before.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      EXPECT_EQ(shown[i].episode, before[i].episode);
      EXPECT_EQ(shown[i].steps, 20);
      EXPECT_DOUBLE_EQ(shown[i].episode_return, before[i].episode_return);
      EXPECT_DOUBLE_EQ(shown[i].r_dis, before[i].r_dis);
      EXPECT_DOUBLE_EQ(shown[i].r_tru, before[i].r_tru);
      EXPECT_NE(shown[i].r_dis, 0.0);
      EXPECT_EQ(shown[i].factors.steps, 20);
    }
  };
  {
    auto resumed = Trainer::resume(dir);
    const TrainerSnapshot s = resumed->snapshot();
    same(s.recent_episodes);
    EXPECT_TRUE(s.episode_terms);
  }
  ForkOptions f;
  f.parent = dir;
  f.settings = {{"reward.delta1", "80"}};
  auto forked = Trainer::fork(f, fork_dir);
  same(forked->snapshot().recent_episodes);
  forked.reset();
  fs::remove_all(dir);
  fs::remove_all(fork_dir);
}

TEST(Trainer, RefusesLiveChangesToPartsTheVariantLacks) {
  const fs::path dir = scratch("absent_parts");
  const ExperimentConfig tqc = small_config("tqc", 50, 1);
  // From a schedule: refused before the run starts.
  EXPECT_EQ(refusal(tqc, dir, {{"gfwn.groups", "8", 10, "s.txt:1"}}),
            "s.txt:1: gfwn.groups = '8': does not apply to tqc (only when gfwn.enabled = true)");
  EXPECT_FALSE(fs::exists(dir));
  // From the TUI while it trains: refused with an error event, nothing changes.
  auto t = Trainer::create(tqc, dir);
  t->param_queue().push({"gfwn.groups", "8", 0, "the TUI"});
  t->param_queue().push({"dl2.lambda0", "0.005", 0, "the TUI"});
  EXPECT_TRUE(t->check_change("dl2.lambda0", "0.005"));
  EXPECT_FALSE(t->check_change("reward.delta1", "50"));
  run_to_end(*t);
  const std::string events = slurp(dir / "events.jsonl");
  EXPECT_NE(events.find(R"({"step":0,"type":"error","key":"gfwn.groups")"), std::string::npos)
      << events;
  EXPECT_NE(events.find("does not apply to tqc (only when gfwn.enabled = true)"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find(R"({"step":0,"type":"error","key":"dl2.lambda0")"), std::string::npos);
  EXPECT_EQ(events.find(R"("type":"param")"), std::string::npos) << events;
  EXPECT_EQ(t->setting("gfwn.groups"), "4");
  fs::remove_all(dir);
}

// A non-finite loss stops the run with a message and keeps the last checkpoint. The
// settings' ranges keep every value they accept finite, so the fault is planted in the
// checkpoint's replay buffer: rewards that are NaN.
TEST(Trainer, NonFiniteLossStopsAndKeepsLastCheckpoint) {
  const fs::path dir = scratch("nan");
  {
    auto t = Trainer::create(small_config("tqc", 100, 3), dir);
    while (t->step() < 100) ASSERT_TRUE(t->step_once());
  }
  const fs::path ckpt = dir / "checkpoint" / "checkpoint.bin";
  BlobFile file = BlobFile::load(ckpt);
  agents::ReplayBuffer poisoned(5000, 10, 7);
  const std::vector<float> obs(10, 0.1f), action(7, 0.0f);
  for (int i = 0; i < 100; ++i) poisoned.add(obs, action, std::nanf(""), obs, false);
  std::ostringstream out;
  poisoned.save(out);
  file.blobs["buffer"] = out.str();
  file.save_atomic(ckpt);
  auto t = Trainer::resume(dir);
  run_to_end(*t);
  EXPECT_NE(t->failure().find("step 101: the critic loss is nan; training stopped"),
            std::string::npos)
      << t->failure();
  EXPECT_NE(t->failure().find("the last good checkpoint"), std::string::npos) << t->failure();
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
    ExperimentConfig c = small_config("sac", 120, 1);
    c.env.max_steps = 50;  // several episodes end within the run
    auto t = Trainer::create(c, dir);
    run_to_end(*t);
  }
  int frames = 0;
  const EpisodeRecord e = replay_episode(dir, 1, true, [&](const sim::PickingEnv&) { ++frames; });
  EXPECT_EQ(frames, e.steps + 1);  // the reset and every step
  EXPECT_GE(e.steps, 1);
  EXPECT_LE(e.steps, 50);
  const std::string episodes = slurp(dir / "episodes.csv");
  EXPECT_NE(episodes.find("\n1," + std::to_string(e.seed) + ","), std::string::npos) << episodes;
  EXPECT_THROW(replay_episode(dir, 99, true, [](const sim::PickingEnv&) {}), InputError);
  EXPECT_THROW(replay_episode(dir / "missing", 0, true, [](const sim::PickingEnv&) {}),
               InputError);
  fs::remove_all(dir);
}

// The checkpoint's event is logged once its file is in place; a checkpoint that cannot be
// written (here a folder where its temporary file goes) fails the run with an error event
// and no checkpoint event, and the last good checkpoint stays.
TEST(Trainer, ACheckpointEventFollowsItsFileAndAFailedWriteLogsAnError) {
  const fs::path dir = scratch("ckpt-order");
  const fs::path ckpt = dir / "checkpoint" / "checkpoint.bin";
  {
    auto t = Trainer::create(small_config("tqc", 50, 3), dir);
    while (t->step() < 50) ASSERT_TRUE(t->step_once());
    const std::string events = slurp(dir / "events.jsonl");
    EXPECT_EQ(events.substr(events.rfind('{')),
              "{\"step\":50,\"type\":\"checkpoint\",\"epoch\":1}\n");
    EXPECT_TRUE(fs::exists(ckpt));
    const std::string good = slurp(ckpt);
    fs::create_directories(dir / "checkpoint" / "checkpoint.bin.tmp" / "in-the-way");
    run_to_end(*t);
    EXPECT_EQ(t->step(), 100);
    EXPECT_EQ(t->state(), RunState::Failed);
    EXPECT_EQ(t->failure().rfind("step 100: cannot write the checkpoint (" +
                                     (dir / "checkpoint" / "checkpoint.bin.tmp").string() +
                                     ": cannot create: Is a directory); training stopped, "
                                     "the last good checkpoint (" + ckpt.string() + ") is kept",
                                 0),
              0u)
        << t->failure();
    EXPECT_EQ(slurp(ckpt), good);
  }
  const std::string events = slurp(dir / "events.jsonl");
  const std::string last = events.substr(events.rfind('{'));
  EXPECT_EQ(last.rfind("{\"step\":100,\"type\":\"error\",\"message\":\"step 100: cannot write "
                       "the checkpoint",
                       0),
            0u)
      << last;
  EXPECT_EQ(events.find("\"step\":100,\"type\":\"checkpoint\""), std::string::npos) << events;
  fs::remove_all(dir / "checkpoint" / "checkpoint.bin.tmp");
  // From the good one; its event is logged again where the checkpoint left the log.
  auto t = Trainer::resume(dir);
  EXPECT_EQ(t->step(), 50);
  const std::string resumed = slurp(dir / "events.jsonl");
  const std::string tail =
      "{\"step\":50,\"type\":\"checkpoint\",\"epoch\":1}\n"
      "{\"step\":50,\"type\":\"resume\",\"epoch\":1}\n";
  ASSERT_GE(resumed.size(), tail.size());
  EXPECT_EQ(resumed.substr(resumed.size() - tail.size()), tail) << resumed;
  EXPECT_EQ(resumed.find("\"type\":\"error\""), std::string::npos) << resumed;
  fs::remove_all(dir);
}

// A finished run resumed is left as it is: its finish stays, nothing is written.
TEST(Trainer, ResumingAFinishedRunKeepsItsFinishAndDoesNothing) {
  const fs::path dir = scratch("finished");
  {
    auto t = Trainer::create(small_config("sac", 50, 1), dir);
    run_to_end(*t);
    ASSERT_EQ(t->state(), RunState::Finished);
  }
  const std::string events = slurp(dir / "events.jsonl"), epochs = slurp(dir / "epochs.csv");
  EXPECT_EQ(events.substr(events.rfind('{')), "{\"step\":50,\"type\":\"finish\",\"epochs\":1}\n");
  {
    auto t = Trainer::resume(dir);
    EXPECT_EQ(t->state(), RunState::Finished);
    EXPECT_EQ(t->step(), 50);
    EXPECT_EQ(Trainer::resume(dir)->state(), RunState::Finished);  // it holds no lock
    EXPECT_FALSE(t->step_once());
    t->checkpoint();  // nothing to write
    RunControl control;
    EXPECT_EQ(t->run(control), RunState::Finished);
  }
  EXPECT_EQ(slurp(dir / "events.jsonl"), events);
  EXPECT_EQ(slurp(dir / "epochs.csv"), epochs);
  fs::remove_all(dir);
}

// config.toml is what the run began with: an edit is refused on resume, not ignored.
TEST(Trainer, AnEditedConfigIsRefusedOnResume) {
  const fs::path dir = scratch("edited");
  {
    auto t = Trainer::create(small_config("sac", 50, 2), dir);
    while (t->step() < 60) ASSERT_TRUE(t->step_once());
  }
  const std::string config = slurp(dir / "config.toml");
  const auto at = config.find("delta1 = 100.0");
  ASSERT_NE(at, std::string::npos) << config;
  std::string edited = config;
  edited.replace(at, 14, "delta1 = 80.0");
  std::ofstream(dir / "config.toml", std::ios::binary) << edited;
  const std::string events = slurp(dir / "events.jsonl");
  try {
    Trainer::resume(dir);
    ADD_FAILURE() << "the edit was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "config.toml").string() +
                  ": reward.delta1 = 80.0, but the run began with 100.0: a run's configuration "
                  "cannot be changed on resume (put it back; to change a live setting give "
                  "--schedule, for anything else start a new run)");
  }
  EXPECT_EQ(slurp(dir / "events.jsonl"), events);  // nothing written
  // A comment changes no value: accepted.
  std::ofstream(dir / "config.toml", std::ios::binary) << "# noted\n" << config;
  auto t = Trainer::resume(dir);
  EXPECT_EQ(t->step(), 50);
  fs::remove_all(dir);
}

TEST(Trainer, RefusesExistingOutputAndMissingRun) {
  const fs::path dir = scratch("exists");
  fs::create_directories(dir);
  EXPECT_THROW(Trainer::create(small_config("sac", 50, 1), dir), InputError);
  EXPECT_THROW(Trainer::resume(dir / "nope"), InputError);
  EXPECT_THROW(Trainer::resume(dir), InputError);  // no checkpoint
  EXPECT_THROW(Trainer::create(small_config("tqc++", 50, 1), scratch("bad")), InputError);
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
