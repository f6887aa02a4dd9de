// `fragaria sweep` end to end with the local backend: plan, run with 2 jobs,
// kill the sweep mid-way (SIGKILL of the runner, then a Ctrl-C stop), run again:
// every run finishes exactly once and the results equal those of an
// uninterrupted sweep, byte for byte. Once with the fake_train stand-in (the
// orchestration, always), once with the real `fragaria train` (skipped while
// this build has no trainer). Also: a failing run and its reason, and a
// transfer sweep that waits for its source.
#include <gtest/gtest.h>

#include <fstream>

#include "rl/rundir/run_lock.h"
#include "tests/experiment/sweep_test_util.h"

using namespace sweep_test;

namespace {

const std::string kBinary = FRAGARIA_BINARY;
const std::string kFake = FAKE_TRAIN;
const std::string kScene = std::string(FRAGARIA_SOURCE_DIR) + "/scenes/four.toml";

struct Sweep {
  fs::path dir;
  std::vector<fs::path> runs;  // run directories, manifest order
};

Sweep plan(const fs::path& dir, const TrainerChoice& t, const std::string& methods,
           const std::string& seeds, const fs::path& log, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{kBinary,   "sweep", "plan",  "--methods", methods,
                                "--seeds", seeds,   "--out", dir.string()};
  for (const auto& s : t.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  EXPECT_EQ(run(args, t.env, log), 0) << read_file(log);
  Sweep s{dir, {}};
  const std::string manifest = read_file(dir / "sweep.toml");
  for (std::size_t at = manifest.find("\nrun_dir = \""); at != std::string::npos;
       at = manifest.find("\nrun_dir = \"", at + 1)) {
    const std::size_t start = at + 12, end = manifest.find('"', start);
    s.runs.push_back(dir / manifest.substr(start, end - start));
  }
  return s;
}

void interrupted_equals_uninterrupted(const TrainerChoice& t, const std::string& methods,
                                      const std::string& seeds, double timeout_s) {
  const fs::path root = scratch(t.real ? "sweep_e2e_real" : "sweep_e2e_fake");
  const fs::path log = root / "log.txt";
  std::map<std::string, std::string> env = t.env;
  env["FAKE_TRAIN_CALLS"] = (root / "calls.txt").string();

  const Sweep ref = plan(root / "ref", t, methods, seeds, log);
  const Sweep sw = plan(root / "sweep", t, methods, seeds, log);
  ASSERT_FALSE(sw.runs.empty());
  ASSERT_EQ(run({kBinary, "sweep", "run", ref.dir.string(), "--jobs", "2"}, t.env, log, timeout_s),
            0)
      << read_file(log);

  // 1. SIGKILL the runner once a run has progress and not every run is done:
  //    its trainers get SIGTERM (parent-death signal), checkpoint and exit.
  pid_t p = spawn({kBinary, "sweep", "run", sw.dir.string(), "--jobs", "2"}, env, log);
  auto progress = [&] {
    int with_epochs = 0, finished = 0;
    for (const auto& r : sw.runs) {
      const int rows = epoch_rows(r);
      with_epochs += rows > 0;
      finished += count_of(read_file(r / "events.jsonl"), "\"type\":\"finish\"") > 0;
    }
    return std::pair{with_epochs, finished};
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (progress().first < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_LT(progress().second, static_cast<int>(sw.runs.size()))
      << "the sweep ended before the kill";
  ::kill(p, SIGKILL);
  EXPECT_EQ(wait_exit(p, 30), 128 + SIGKILL);

  // 2. Start again and stop it with SIGINT (Ctrl-C): exit 130, checkpoints kept.
  p = spawn({kBinary, "sweep", "run", sw.dir.string(), "--jobs", "2"}, env, log);
  const int before = progress().first;
  while (progress().first <= before && progress().second < static_cast<int>(sw.runs.size()) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(p, SIGINT);
  const int stopped = wait_exit(p, 60);
  EXPECT_TRUE(stopped == 130 || stopped == 0) << stopped << "\n" << read_file(log);

  // 3. Run to the end.
  ASSERT_EQ(run({kBinary, "sweep", "run", sw.dir.string(), "--jobs", "2"}, env, log, timeout_s), 0)
      << read_file(log);

  int resumes = 0;
  for (std::size_t i = 0; i < sw.runs.size(); ++i) {
    SCOPED_TRACE(sw.runs[i].string());
    const std::string events = read_file(sw.runs[i] / "events.jsonl");
    EXPECT_EQ(count_of(events, "\"type\":\"finish\""), 1);
    EXPECT_EQ(count_of(events, "\"type\":\"start\""), 1);  // created once, then only resumed
    resumes += count_of(events, "\"type\":\"resume\"");
    const std::string csv = read_file(sw.runs[i] / "epochs.csv");
    EXPECT_FALSE(csv.empty());
    EXPECT_EQ(csv, read_file(ref.runs[i] / "epochs.csv"));
  }
  EXPECT_GE(resumes, 1) << "no run was resumed: the interruption tested nothing";
  if (!t.real) {
    // No trainer was started on a finished run: one start per run in the call log.
    const std::string calls = read_file(root / "calls.txt");
    for (const auto& r : sw.runs) EXPECT_EQ(count_of(calls, "start " + r.string() + "\n"), 1);
  }
  // A fourth run has nothing to do.
  EXPECT_EQ(run({kBinary, "sweep", "run", sw.dir.string()}, env, log), 0);
  const fs::path st = root / "status.txt";
  EXPECT_EQ(run({kBinary, "sweep", "status", sw.dir.string()}, env, st), 0);
  EXPECT_NE(read_file(st).find(std::to_string(sw.runs.size()) +
                               " runs: " + std::to_string(sw.runs.size()) +
                               " done, 0 running, 0 pending, 0 failed"),
            std::string::npos)
      << read_file(st);
  fs::remove_all(root);
}

}  // namespace

TEST(SweepLocalE2E, FakeTrainerKilledAndRestartedEqualsUninterrupted) {
  interrupted_equals_uninterrupted(fake_trainer(kFake, 5, 120), "tqc,sac", "0-2", 60);
}

TEST(SweepLocalE2E, RealTrainerKilledAndRestartedEqualsUninterrupted) {
  std::string settings;
  if (!binary_trains(kBinary, settings)) {
    GTEST_SKIP() << "this build of fragaria cannot train (`fragaria train --list-settings` "
                    "failed: the trainer needs branches sim and rl); the fake_train test covers "
                    "the orchestration";
  }
  interrupted_equals_uninterrupted(real_trainer(settings, 3, 40), "tqc,sac", "0-1", 150);
}

TEST(SweepLocalE2E, FailedRunHasItsReasonAndIsNotRetriedUnlessAsked) {
  const fs::path root = scratch("sweep_e2e_fail");
  const fs::path log = root / "log.txt";
  TrainerChoice t = fake_trainer(kFake, 2, 20);
  t.env["FAKE_TRAIN_FAIL_SEED"] = "1";
  t.env["FAKE_TRAIN_CALLS"] = (root / "calls.txt").string();
  const Sweep sw = plan(root / "sweep", t, "tqc", "0-2", log);
  EXPECT_EQ(run({kBinary, "sweep", "run", sw.dir.string(), "--jobs", "2"}, t.env, log), 1);
  const fs::path st = root / "status.txt";
  EXPECT_EQ(run({kBinary, "sweep", "status", sw.dir.string()}, t.env, st), 0);
  const std::string status = read_file(st);
  EXPECT_NE(status.find("3 runs: 2 done, 0 running, 0 pending, 1 failed"), std::string::npos)
      << status;
  EXPECT_NE(status.find("failed   tqc/seed-1  step 10: the critic loss is nan"), std::string::npos)
      << status;
  EXPECT_EQ(run({kBinary, "sweep", "run", sw.dir.string()}, t.env, log), 1);
  EXPECT_EQ(count_of(read_file(root / "calls.txt"), "start "), 3);  // not started again
  EXPECT_EQ(run({kBinary, "sweep", "run", sw.dir.string(), "--retry-failed"}, t.env, log), 1);
  EXPECT_EQ(count_of(read_file(root / "calls.txt"), "start "), 4);
  // Bad input: exit 2 and nothing written.
  EXPECT_EQ(
      run({kBinary, "sweep", "plan", "--seeds", "3-1", "--out", (root / "bad").string()}, {}, log),
      2);
  EXPECT_FALSE(fs::exists(root / "bad"));
  // A value the agent refuses, and a scene that does not parse: refused when planning, as
  // `fragaria train` would refuse them, not when every run fails.
  EXPECT_EQ(run({kBinary, "sweep", "plan", "--seeds", "0", "--scene", kScene, "--set",
                 "agent.gamma=2", "--out", (root / "bad").string()},
                {}, log),
            2);
  EXPECT_NE(read_file(log).find("agent.gamma"), std::string::npos) << read_file(log);
  EXPECT_FALSE(fs::exists(root / "bad"));
  {
    std::ofstream broken(root / "broken.toml");
    broken << "name = \"x\n[physics]\n";
  }
  EXPECT_EQ(run({kBinary, "sweep", "plan", "--seeds", "0", "--scene",
                 (root / "broken.toml").string(), "--out", (root / "bad").string()},
                {}, log),
            2);
  EXPECT_NE(read_file(log).find("broken.toml"), std::string::npos) << read_file(log);
  EXPECT_FALSE(fs::exists(root / "bad"));
  EXPECT_EQ(run({kBinary, "sweep", "run", (root / "nothing").string()}, {}, log), 2);
  fs::remove_all(root);
}

// `sweep plan --config FILE`: the file lies under every run's method, seed and --set (as
// with `train --config`), the manifest names it, and a missing file or a bad value in it
// stops the plan with exit 2 naming the file and key, writing nothing.
TEST(SweepPlanE2E, AConfigFileUnderEveryRun) {
  const fs::path root = scratch("sweep_plan_config");
  fs::create_directories(root);
  const fs::path log = root / "log.txt";
  {
    std::ofstream(root / "base.toml") << "[train]\nscene = \"" << kScene
                                      << "\"\nepochs = 7\n[reward]\ndelta1 = 80.0\n"
                                         "delta2 = 90.0\n[agent]\nhidden_units = 64\n";
  }
  ASSERT_EQ(run({kBinary, "sweep", "plan", "--methods", "tqc,drfw-tqc", "--seeds", "0-1",
                 "--config", (root / "base.toml").string(), "--set", "reward.delta2=95",
                 "--out", (root / "sw").string()},
                {}, log),
            0)
      << read_file(log);
  const std::string manifest = read_file(root / "sw" / "sweep.toml");
  EXPECT_NE(manifest.find("config_file = \"" + (root / "base.toml").string() + "\""),
            std::string::npos)
      << manifest;
  for (const char* name : {"tqc/seed-0", "drfw-tqc/seed-1"}) {
    const std::string c = read_file(root / "sw" / "configs" / (std::string(name) + ".toml"));
    EXPECT_NE(c.find("delta1 = 80.0"), std::string::npos) << name << "\n" << c;
    EXPECT_NE(c.find("delta2 = 95.0"), std::string::npos) << c;  // --set over the file
    EXPECT_NE(c.find("epochs = 7"), std::string::npos) << c;
    EXPECT_NE(c.find("hidden_units = 64"), std::string::npos) << c;
  }
  EXPECT_NE(read_file(root / "sw" / "configs" / "drfw-tqc" / "seed-1.toml").find("seed = 1"),
            std::string::npos);
  EXPECT_EQ(run({kBinary, "sweep", "plan", "--seeds", "0", "--config",
                 (root / "missing.toml").string(), "--out", (root / "bad").string()},
                {}, log),
            2);
  EXPECT_NE(read_file(log).find("missing.toml: no such file"), std::string::npos) << read_file(log);
  {
    std::ofstream(root / "negative.toml") << "[reward]\ndelta1 = -5.0\n";
  }
  EXPECT_EQ(run({kBinary, "sweep", "plan", "--seeds", "0", "--scene", kScene, "--config",
                 (root / "negative.toml").string(), "--out", (root / "bad").string()},
                {}, log),
            2);
  EXPECT_NE(read_file(log).find("negative.toml"), std::string::npos) << read_file(log);
  EXPECT_NE(read_file(log).find("reward.delta1"), std::string::npos) << read_file(log);
  EXPECT_FALSE(fs::exists(root / "bad"));
  fs::remove_all(root);
}

// A run that another process holds is refused by the runner: its attempt records exit 2
// (bad input, as `train` exits on it) with the reason, the other runs go on, and the held
// run's folder is left as it is.
TEST(SweepLocalE2E, AHeldRunIsRefusedWithExitTwo) {
  const fs::path root = scratch("sweep_e2e_held");
  const fs::path log = root / "log.txt";
  const TrainerChoice t = fake_trainer(kFake, 2, 20);
  const Sweep sw = plan(root / "sweep", t, "tqc", "0-1", log);
  ASSERT_EQ(sw.runs.size(), 2u);
  fs::create_directories(sw.runs[0]);
  std::ofstream(sw.runs[0] / "config.toml") << "[train]\n";
  {
    const fragaria::rl::RunLock held = fragaria::rl::RunLock::acquire(sw.runs[0]);
    EXPECT_EQ(run({kBinary, "sweep", "run", sw.dir.string(), "--jobs", "1"}, t.env, log), 1);
  }
  const std::string attempts = read_file(sw.dir / "attempts.jsonl");
  EXPECT_NE(attempts.find("\"index\":0,\"exit_code\":2,"), std::string::npos) << attempts;
  EXPECT_NE(attempts.find("is being written by process"), std::string::npos) << attempts;
  EXPECT_EQ(read_file(sw.runs[0] / "config.toml"), "[train]\n");
  EXPECT_TRUE(fs::exists(sw.runs[1] / "epochs.csv"));
  fs::remove_all(root);
}

TEST(SweepLocalE2E, TransferSweepWaitsForItsSource) {
  const fs::path root = scratch("sweep_e2e_transfer");
  const fs::path log = root / "log.txt";
  const TrainerChoice t = fake_trainer(kFake, 2, 20);
  const Sweep four = plan(root / "four", t, "drfw-tqc", "0-1", log);
  const Sweep eight = plan(root / "eight", t, "drfw-tqc", "1,0", log,
                           {"--transfer-from", (root / "four").string()});
  ASSERT_EQ(eight.runs.size(), 2u);
  // The source has not run: nothing starts, the runner says why.
  EXPECT_EQ(run({kBinary, "sweep", "run", eight.dir.string()}, t.env, log), 1);
  EXPECT_NE(read_file(log).find("wait for transfer sources that nobody runs"), std::string::npos);
  EXPECT_FALSE(fs::exists(eight.runs[0]));
  const fs::path st = root / "status.txt";
  EXPECT_EQ(run({kBinary, "sweep", "status", eight.dir.string()}, t.env, st), 0);
  EXPECT_NE(read_file(st).find("waits for drfw-tqc/seed-1 of"), std::string::npos) << read_file(st);
  ASSERT_EQ(run({kBinary, "sweep", "run", four.dir.string()}, t.env, log), 0);
  ASSERT_EQ(run({kBinary, "sweep", "run", eight.dir.string()}, t.env, log), 0) << read_file(log);
  // Seed 1 of eight starts from seed 1 of four.
  EXPECT_NE(
      read_file(eight.runs[0] / "events.jsonl")
          .find("\"type\":\"transfer\",\"from\":\"" + fs::absolute(four.runs[1]).string() + "\""),
      std::string::npos)
      << read_file(eight.runs[0] / "events.jsonl");
  fs::remove_all(root);
}

TEST(SweepLocalE2E, ReportGroupsASweepByMethodAndGridValue) {
  const fs::path root = scratch("sweep_e2e_report");
  const fs::path log = root / "log.txt";
  const TrainerChoice t = fake_trainer(kFake, 12, 5);  // the metrics use the last 10 epochs
  const Sweep sw =
      plan(root / "sweep", t, "tqc,drfw-tqc", "0-2", log, {"--grid", "gfwn.groups=2,4"});
  ASSERT_EQ(sw.runs.size(), 12u);
  ASSERT_EQ(run({kBinary, "sweep", "run", sw.dir.string(), "--jobs", "2"}, t.env, log), 0)
      << read_file(log);
  fs::remove_all(sw.runs[0]);  // one run not finished: left out, said so
  const fs::path out = root / "report.json";
  const fs::path err = root / "report.err";
  ASSERT_EQ(run({kBinary, "report", "--sweep", sw.dir.string(), "--format", "json", "--out",
                 out.string()},
                {}, err),
            0)
      << read_file(err);
  const std::string report = read_file(out);
  for (const char* g : {"tqc gfwn.groups=2", "tqc gfwn.groups=4", "drfw-tqc gfwn.groups=2",
                        "drfw-tqc gfwn.groups=4"}) {
    EXPECT_NE(report.find(std::string("\"") + g + "\""), std::string::npos) << g << "\n" << report;
  }
  EXPECT_NE(read_file(err).find("tqc gfwn.groups=2: 1 of 3 runs not finished, left out"),
            std::string::npos)
      << read_file(err);
  EXPECT_EQ(run({kBinary, "report", "--format", "json"}, {}, err),
            2);  // neither --group nor --sweep
  fs::remove_all(root);
}
