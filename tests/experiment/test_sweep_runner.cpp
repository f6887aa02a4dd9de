// The runner's pieces on fabricated sweep directories: the train arguments
// (start, resume, a run killed before its first checkpoint, a folder in the
// way), the status of a sweep from run directories, attempt records and
// locks, and its text.
#include "rl/experiment/sweep_runner.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>

#include "rl/rundir/run_lock.h"
#include "sim/input/input_error.h"

namespace fs = std::filesystem;
using namespace fragaria::rl;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("fragaria_test_sweep_runner_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

SweepManifest three_runs(const fs::path& dir) {
  SweepPlanRequest req;
  req.methods = {"tqc"};
  req.seeds = {0, 1, 2};
  req.sets = {"train.epochs=4"};
  const SweepManifest m = plan_sweep(req, overrides_only_config);
  write_sweep_directory(dir, m);
  return m;
}

const std::string kHeader =
    "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,"
    "angle_error\n";

}  // namespace

TEST(PrepareTrainArguments, StartResumeAndCleanUp) {
  const fs::path dir = fs::absolute(scratch("prepare"));
  const SweepManifest m = three_runs(dir);
  const SweepRun& r = m.runs[1];
  const fs::path run_dir = dir / "runs/tqc/seed-1";

  EXPECT_EQ(
      prepare_train_arguments(dir, r),
      (std::vector<std::string>{"train", "--config", (dir / "configs/tqc/seed-1.toml").string(),
                                "--out", run_dir.string()}));
  EXPECT_TRUE(fs::is_directory(run_dir.parent_path()));

  // Killed in its first epoch: the folder goes, the run starts again.
  write(run_dir / "config.toml", "[train]\n");
  write(run_dir / "epochs.csv", kHeader);
  write(run_dir / "events.jsonl.tmp", "");
  EXPECT_EQ(prepare_train_arguments(dir, r)[1], "--config");
  EXPECT_FALSE(fs::exists(run_dir));

  // With a checkpoint: resume.
  write(run_dir / "checkpoint/checkpoint.bin", "x");
  EXPECT_EQ(prepare_train_arguments(dir, r),
            (std::vector<std::string>{"train", "--resume", run_dir.string()}));
  fs::remove_all(run_dir);

  // A run another process trains (its lock held) is neither cleared nor resumed: refused,
  // naming the holder.
  write(run_dir / "config.toml", "[train]\n");
  {
    const RunLock held = RunLock::acquire(run_dir);
    try {
      prepare_train_arguments(dir, r);
      ADD_FAILURE() << "a held run was prepared";
    } catch (const fragaria::InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                run_dir.string() + ": is being written by process " +
                    std::to_string(::getpid()) + ", which holds its lock " +
                    (run_dir / ".lock").string() + "; the sweep's task for it is refused");
    }
    EXPECT_TRUE(fs::exists(run_dir / "config.toml"));
  }
  EXPECT_EQ(prepare_train_arguments(dir, r)[1], "--config");  // let go: cleared, started
  EXPECT_FALSE(fs::exists(run_dir));

  // Something else in the way is left alone.
  write(run_dir / "notes.txt", "mine");
  EXPECT_THROW(prepare_train_arguments(dir, r), std::runtime_error);
  EXPECT_TRUE(fs::exists(run_dir / "notes.txt"));

  // A missing config file is written again from the manifest.
  fs::remove(dir / "configs/tqc/seed-2.toml");
  prepare_train_arguments(dir, m.runs[2]);
  std::ifstream cfg(dir / "configs/tqc/seed-2.toml");
  std::string text((std::istreambuf_iterator<char>(cfg)), {});
  EXPECT_EQ(text, m.runs[2].config_toml);
  fs::remove_all(dir);
}

TEST(SweepStatus, FromRunDirectoriesAttemptsAndLocks) {
  const fs::path dir = scratch("status");
  three_runs(dir);
  // seed-0 finished, seed-1 in progress (its lock held here), seed-2 failed.
  write(dir / "runs/tqc/seed-0/events.jsonl",
        "{\"step\":0,\"type\":\"start\"}\n{\"step\":9,\"type\":\"finish\"}\n");
  write(dir / "runs/tqc/seed-1/epochs.csv", kHeader + "1,0,1,0,0,0,0,0,0\n");
  write(dir / "runs/tqc/seed-1/checkpoint/checkpoint.bin", "x");
  write(dir / "runs/tqc/seed-2/epochs.csv", kHeader);
  AttemptRecord a;
  a.index = 2;
  a.exit_code = 1;
  a.reason = "step 40: the actor loss is nan";
  write(dir / "attempts.jsonl", attempt_to_json(a) + "\n");
  fs::create_directories(dir / "locks");
  const int fd = ::open((dir / "locks/1.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);

  SweepStatus st = sweep_status(dir, false);
  ASSERT_EQ(st.rows.size(), 3u);
  EXPECT_EQ(st.rows[0].status.status, RunStatus::Done);
  EXPECT_EQ(st.rows[1].status.status, RunStatus::Running);
  EXPECT_EQ(st.rows[1].status.detail, "epoch 1/4");
  EXPECT_EQ(st.rows[2].status.status, RunStatus::Failed);
  EXPECT_EQ(format_status(st, false),
            "3 runs: 1 done, 1 running, 0 pending, 1 failed\n"
            "failed   tqc/seed-2  step 40: the actor loss is nan\n"
            "running  tqc/seed-1  epoch 1/4\n");

  ::close(fd);  // the process working on seed-1 is gone
  st = sweep_status(dir, false);
  EXPECT_EQ(st.rows[1].status.status, RunStatus::Pending);
  EXPECT_EQ(st.rows[1].status.detail, "interrupted at epoch 1/4: resumes from its checkpoint");
  fs::remove_all(dir / "runs/tqc/seed-1");
  EXPECT_EQ(format_status(sweep_status(dir, false), false),
            "3 runs: 1 done, 0 running, 1 pending, 1 failed\n"
            "failed   tqc/seed-2  step 40: the actor loss is nan\n"
            "pending  1 run not started (--all lists them)\n");
  EXPECT_NE(format_status(sweep_status(dir, false), true).find("done     tqc/seed-0  "),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(SweepTask, RejectsAnIndexOutsideTheSweep) {
  const fs::path dir = scratch("task");
  three_runs(dir);
  EXPECT_THROW(run_sweep_task(dir, 3, "test"), std::invalid_argument);
  EXPECT_THROW(run_sweep_task(dir, -1, "test"), std::invalid_argument);
  // A finished run is not started again.
  write(dir / "runs/tqc/seed-0/events.jsonl", "{\"step\":9,\"type\":\"finish\"}\n");
  ::setenv("FRAGARIA_TRAIN_EXECUTABLE", "/nonexistent/trainer", 1);
  EXPECT_EQ(run_sweep_task(dir, 0, "test"), 0);
  // A trainer that cannot be run is a failure with its reason recorded.
  EXPECT_EQ(run_sweep_task(dir, 1, "test"), 1);
  ::unsetenv("FRAGARIA_TRAIN_EXECUTABLE");
  const auto last = read_last_attempts(dir);
  ASSERT_EQ(last.count(1), 1u);
  EXPECT_NE(last.at(1).reason.find("cannot run /nonexistent/trainer"), std::string::npos)
      << last.at(1).reason;
  fs::remove_all(dir);
}

TEST(SubmitSweep, DryRunSelectsWhatIsLeft) {
  const fs::path dir = fs::absolute(scratch("submit"));
  SweepPlanRequest req;
  req.methods = {"tqc"};
  req.seeds = {0, 1, 2, 3};
  write_sweep_directory(dir, plan_sweep(req, overrides_only_config));
  write(dir / "runs/tqc/seed-0/events.jsonl", "{\"step\":9,\"type\":\"finish\"}\n");
  write(dir / "runs/tqc/seed-1/epochs.csv", kHeader);
  AttemptRecord a;
  a.index = 1;
  a.exit_code = 1;
  a.reason = "nan";
  write(dir / "attempts.jsonl", attempt_to_json(a) + "\n");
  write(dir / "runs/tqc/seed-3/checkpoint/checkpoint.bin", "x");

  SbatchOptions o;
  o.time_limit = "01:00:00";
  SubmitResult r = submit_sweep(dir, o, true);
  EXPECT_EQ(r.indices, (std::vector<int>{2, 3}));
  EXPECT_EQ(r.script, dir / "slurm/array-0.sbatch");
  EXPECT_TRUE(r.job_id.empty());
  std::ifstream in(r.script);
  const std::string script((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(script.find("#SBATCH --array=2-3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --time=01:00:00\n"), std::string::npos);
  EXPECT_NE(script.find(" sweep task '" + dir.string() + "' --index"), std::string::npos) << script;

  r = submit_sweep(dir, o, true, true);
  EXPECT_EQ(r.indices, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(r.script, dir / "slurm/array-1.sbatch");  // earlier scripts are kept
  fs::remove_all(dir);
}
