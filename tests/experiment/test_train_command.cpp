// `fragaria train` as a user runs it: bad input exits 2 naming what was wrong
// and writes nothing; SIGINT checkpoints and exits 130; --resume continues the run.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "rl/experiment/experiment_config.h"
#include "rl/experiment/trainer.h"

extern char** environ;

namespace {
namespace fs = std::filesystem;

const std::string kBinary = FRAGARIA_BINARY;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("fragaria-train-cmd-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

pid_t spawn(std::vector<std::string> args, const fs::path& output) {
  args.insert(args.begin(), kBinary);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  posix_spawn(&pid, kBinary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& output) {
  return wait_exit(spawn(args, output));
}

const std::vector<std::string> kSmall = {
    "--scene", "scenes/four.toml", "--algo", "tqc", "--seed", "5",
    "--set", "agent.hidden_units=32", "--set", "agent.batch_size=16",
    "--set", "agent.learning_starts=20", "--set", "train.steps_per_epoch=60"};

std::vector<std::string> train_args(const fs::path& out, int epochs) {
  std::vector<std::string> a = {"train", "--out", out.string(), "--epochs", std::to_string(epochs)};
  a.insert(a.end(), kSmall.begin(), kSmall.end());
  return a;
}

TEST(TrainCommand, BadInputExitsTwoAndWritesNothing) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path log = scratch("bad.log");
  const fs::path out = scratch("bad");

  auto args = train_args(out, 1);
  args.insert(args.end(), {"--set", "reward.delta9=3"});
  EXPECT_EQ(run(args, log), 2);
  EXPECT_NE(slurp(log).find("--set: reward.delta9 = '3': unknown setting"), std::string::npos)
      << slurp(log);
  EXPECT_FALSE(fs::exists(out));

  args = train_args(out, 1);
  args.insert(args.end(), {"--set", "train.epochs=0"});
  EXPECT_EQ(run(args, log), 2);
  EXPECT_NE(slurp(log).find("--set: train.epochs = 0: expected 1 to 1e+06"), std::string::npos)
      << slurp(log);

  args = train_args(out, 1);
  std::replace(args.begin(), args.end(), std::string("scenes/four.toml"),
               std::string("scenes/missing.toml"));
  EXPECT_EQ(run(args, log), 2);
  EXPECT_NE(slurp(log).find("missing.toml"), std::string::npos) << slurp(log);
  EXPECT_FALSE(fs::exists(out));

  fs::create_directories(out);
  EXPECT_EQ(run(train_args(out, 1), log), 2);
  EXPECT_NE(slurp(log).find("already exists"), std::string::npos) << slurp(log);
  EXPECT_EQ(run({"train", "--resume", (out / "nope").string()}, log), 2);
  EXPECT_NE(slurp(log).find("no such run directory"), std::string::npos) << slurp(log);
  fs::remove_all(out);
  fs::remove(log);
}

TEST(TrainCommand, NumericOptionsOutOfRangeAreRefused) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path log = scratch("numbers.log");
  const fs::path out = scratch("numbers");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--steps", "0"}, "--steps 0: expected 1 or more steps"},
      {{"--steps=-5"}, "--steps -5: expected 1 or more steps"},
      {{"--epochs", "-1"}, "--epochs -1: expected 1 or more epochs"},
      {{"--seed", "-1"}, "--seed -1: expected 0 or more"},
      {{"--threads", "0"}, "--threads 0: expected 1 to 64"},
      {{"--steps", "7", "--epochs", "3"}, "--steps must be a multiple of --epochs"},
  };
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> args = {"train", "--out", out.string()};
    args.insert(args.end(), kSmall.begin(), kSmall.end());
    if (extra[0] == "--seed") {  // in place of kSmall's own --seed 5
      const auto seed = std::find(args.begin(), args.end(), "--seed");
      args.erase(seed, seed + 2);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(run(args, log), 2) << extra[0];
    EXPECT_NE(slurp(log).find(message), std::string::npos) << slurp(log);
    EXPECT_FALSE(fs::exists(out));
  }
  // --resume takes its run's configuration: other run options are refused.
  EXPECT_EQ(run({"train", "--resume", out.string(), "--algo", "sac"}, log), 2);
  EXPECT_NE(slurp(log).find("--resume continues a run with its own configuration"),
            std::string::npos)
      << slurp(log);
  fs::remove(log);
}

TEST(TrainCommand, StepsWithEpochsShareTheSteps) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path log = scratch("share.log");
  const fs::path out = scratch("share");
  std::vector<std::string> args = {"train", "--out", out.string(), "--steps", "80", "--epochs",
                                   "2"};
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  ASSERT_EQ(run(args, log), 0) << slurp(log);
  const std::string config = slurp(out / "config.toml");
  EXPECT_NE(config.find("steps_per_epoch = 40"), std::string::npos) << config;
  EXPECT_NE(config.find("epochs = 2"), std::string::npos) << config;
  const std::string epochs = slurp(out / "epochs.csv");
  EXPECT_EQ(std::count(epochs.begin(), epochs.end(), '\n'), 3);  // header and two epochs
  fs::remove_all(out);
  fs::remove(log);
}

// A scene's [reward] section takes effect, in `rollout` and in a run on the scene, under
// --set. With every term's weight 0 but the truncation penalty p, an episode of n steps
// returns -p (n - 1) (Eq. 3: the penalty every step before the last), whatever the policy
// does.
TEST(SceneTaskSections, TakeEffectAsTheLayerAboveTheDefaults) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path dir = scratch("scene-layer");
  fs::create_directories(dir / "robots");
  const fs::path source = fs::path(FRAGARIA_SOURCE_DIR) / "scenes";
  fs::copy_file(source / "robots" / "panda.urdf", dir / "robots" / "panda.urdf");
  const std::string four = slurp(source / "four.toml");
  const fs::path plain = dir / "plain.toml", weighted = dir / "weighted.toml";
  std::ofstream(plain) << four;
  std::ofstream(weighted)
      << four
      << "\n[reward]\ndelta1 = 0.0\ndelta2 = 0.0\ndelta3 = 0.0\ntruncation_penalty = 3.0\n"
         "penalty_other_ripe = 0.0\nrisk_unripe = 0.0\nrisk_floor = 0.0\nrisk_ridge = 0.0\n"
         "risk_leaf = 0.0\nrisk_self_collision = 0.0\nrisk_stalk = 0.0\nsuccess_reward = 0.0\n"
         "failed_grasp_penalty = 0.0\n";
  const fs::path log = dir / "log";
  const auto rollout = [&](const fs::path& scene) {
    EXPECT_EQ(run({"rollout", "--scene", scene.string(), "--policy", "scripted", "--episodes",
                   "2", "--json"},
                  log),
              0)
        << slurp(log);
    return nlohmann::json::parse(slurp(log));
  };
  const auto with_section = rollout(weighted);
  for (const auto& e : with_section["episodes"]) {
    const int steps = e["steps"].get<int>();
    EXPECT_GT(steps, 1);
    EXPECT_DOUBLE_EQ(e["return"].get<double>(), -3.0 * (steps - 1)) << e.dump();
  }
  const auto without = rollout(plain);
  EXPECT_NE(without["episodes"][0]["return"].get<double>(),
            -3.0 * (without["episodes"][0]["steps"].get<int>() - 1));

  // A run on the scene: the scene's value, and --set over it.
  for (const auto& [set, penalty] : {std::pair<std::string, double>{"", 3.0},
                                     std::pair<std::string, double>{"reward.truncation_penalty=4", 4.0}}) {
    const fs::path out = dir / ("run" + std::to_string(static_cast<int>(penalty)));
    std::vector<std::string> args = train_args(out, 1);
    std::replace(args.begin(), args.end(), std::string("scenes/four.toml"), weighted.string());
    args.insert(args.end(), {"--set", "env.max_steps=25"});
    if (!set.empty()) args.insert(args.end(), {"--set", set});
    ASSERT_EQ(run(args, log), 0) << slurp(log);
    std::istringstream episodes(slurp(out / "episodes.csv"));
    std::string line;
    std::getline(episodes, line);  // header: episode,seed,start_step,steps,return,...
    int rows = 0;
    while (std::getline(episodes, line)) {
      std::vector<std::string> cells;
      std::string cell;
      std::istringstream row(line);
      while (std::getline(row, cell, ',')) cells.push_back(cell);
      ASSERT_GE(cells.size(), 5u) << line;
      EXPECT_DOUBLE_EQ(std::stod(cells[4]), -penalty * (std::stoi(cells[3]) - 1)) << line;
      ++rows;
    }
    EXPECT_GE(rows, 2);  // 60 steps, episodes of at most 25
    EXPECT_NE(slurp(out / "config.toml").find("truncation_penalty = " + std::to_string(static_cast<int>(penalty)) + ".0"),
              std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(TrainCommand, InterruptCheckpointsAndResumeContinues) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path out = scratch("sigint");
  const fs::path log = scratch("sigint.log");
  const pid_t pid = spawn(train_args(out, 400), log);
  // Wait for the first epoch, then interrupt as Ctrl-C would.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string epochs = slurp(out / "epochs.csv");
    if (std::count(epochs.begin(), epochs.end(), '\n') >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << slurp(log);
  EXPECT_NE(slurp(log).find("continue with: fragaria train --resume"), std::string::npos)
      << slurp(log);
  const std::string events = slurp(out / "events.jsonl");
  EXPECT_NE(events.find("\"type\":\"stop\""), std::string::npos) << events;
  ASSERT_TRUE(fs::exists(out / "checkpoint" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "checkpoint" / "checkpoint.bin.tmp"));

  // Resume it and stop it again: the resume is recorded and checkpointed in turn.
  const pid_t again = spawn({"train", "--resume", out.string()}, log);
  // Interrupt once the resume is under way (on a loaded machine the restore can take
  // seconds; a signal before the handler is installed would kill the trainer).
  const auto resumed_by = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < resumed_by &&
         slurp(out / "events.jsonl").find("\"type\":\"resume\"") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(again, SIGINT);
  EXPECT_EQ(wait_exit(again), 130) << slurp(log);
  EXPECT_NE(slurp(out / "events.jsonl").find("\"type\":\"resume\""), std::string::npos);
  fs::remove_all(out);
  fs::remove(log);
}

// Two processes on one run directory: the second (a resume, as `train --resume`, `tui --run`
// and a sweep's task do) is refused with exit 2 naming the first, which goes on with its
// files whole: one start, no resume, epochs in order and each once. A finished run resumed
// says there is nothing to do and keeps its finish.
TEST(TrainCommand, ASecondProcessOnARunIsRefusedAndTheFirstsFilesStayWhole) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path out = scratch("two");
  const fs::path log = scratch("two.log"), second = scratch("two-second.log");
  const pid_t first = spawn(train_args(out, 400), log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline &&
         !fs::exists(out / "checkpoint" / "checkpoint.bin"))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(out / "checkpoint" / "checkpoint.bin")) << slurp(log);
  EXPECT_EQ(run({"train", "--resume", out.string()}, second), 2) << slurp(second);
  EXPECT_NE(slurp(second).find(out.string() + ": is being written by process " +
                               std::to_string(first) + ", which holds its lock"),
            std::string::npos)
      << slurp(second);
  ::kill(first, SIGINT);  // it went on until told to stop
  EXPECT_EQ(wait_exit(first), 130) << slurp(log);
  const std::string epochs = slurp(out / "epochs.csv");
  EXPECT_EQ(epochs.find("\n\n"), std::string::npos) << epochs;
  std::istringstream rows(epochs);
  std::string row;
  std::getline(rows, row);  // header
  int n = 0;
  while (std::getline(rows, row)) {
    ++n;
    EXPECT_EQ(row.substr(0, row.find(',')), std::to_string(60 * n)) << epochs;
  }
  EXPECT_GE(n, 1);
  const auto count = [](const std::string& events, const std::string& type) {
    std::size_t k = 0;
    const std::string key = "\"type\":\"" + type + "\"";
    for (auto at = events.find(key); at != std::string::npos; at = events.find(key, at + 1)) ++k;
    return k;
  };
  std::string events = slurp(out / "events.jsonl");
  EXPECT_EQ(count(events, "start"), 1u) << events;
  EXPECT_EQ(count(events, "resume"), 0u) << events;
  EXPECT_EQ(count(events, "stop"), 1u) << events;
  EXPECT_EQ(count(events, "finish"), 0u) << events;
  fs::remove_all(out);

  // Finished: a resume has nothing to do, says so, and leaves the finish where it is.
  ASSERT_EQ(run(train_args(out, 1), log), 0) << slurp(log);
  events = slurp(out / "events.jsonl");
  EXPECT_EQ(count(events, "finish"), 1u) << events;
  EXPECT_EQ(run({"train", "--resume", out.string()}, second), 0) << slurp(second);
  EXPECT_NE(slurp(second).find(out.string() + ": finished already at step 60: nothing to do"),
            std::string::npos)
      << slurp(second);
  EXPECT_EQ(slurp(out / "events.jsonl"), events);
  fs::remove_all(out);
  fs::remove(log);
  fs::remove(second);
}

// `train --fork DIR --at EPOCH --set k=v --out NEW`: an epoch without a checkpoint exits 2
// naming it and writes nothing; a fork of a kept epoch trains on with the change logged.
TEST(TrainCommand, ForkAtAnEpochWithAChange) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path parent = scratch("fork-parent"), out = scratch("fork"),
                 log = scratch("fork.log");
  auto args = train_args(parent, 3);
  args.insert(args.end(), {"--set", "train.keep_checkpoints=2"});
  ASSERT_EQ(run(args, log), 0) << slurp(log);

  EXPECT_EQ(run({"train", "--fork", parent.string(), "--at", "1", "--out", out.string()}, log), 2);
  EXPECT_NE(slurp(log).find(": --at 1: no checkpoint of epoch 1 (it has the latest, at step 180 "
                            "(3 epochs done), epoch 2, epoch 3;"),
            std::string::npos)
      << slurp(log);
  EXPECT_FALSE(fs::exists(out));
  // The latest is the last epoch's: nothing would be left to train.
  EXPECT_EQ(run({"train", "--fork", parent.string(), "--out", out.string()}, log), 2);
  EXPECT_NE(slurp(log).find("a fork of it would have nothing to train"), std::string::npos)
      << slurp(log);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run({"train", "--fork", parent.string(), "--scene", "scenes/four.toml", "--out",
                 out.string()},
                log),
            2);
  EXPECT_NE(slurp(log).find("--fork continues another run"), std::string::npos) << slurp(log);
  EXPECT_EQ(run({"train", "--at", "3", "--out", out.string()}, log), 2);
  EXPECT_NE(slurp(log).find("--at EPOCH: only with --fork DIR"), std::string::npos) << slurp(log);

  // From epoch 2's end (step 120) with delta1 = 80: the first two epochs are the parent's.
  EXPECT_EQ(run({"train", "--fork", parent.string(), "--at", "2", "--set", "reward.delta1=80",
                 "--out", out.string()},
                log),
            0)
      << slurp(log);
  EXPECT_NE(slurp(log).find("forked " + parent.string() + " at step 120 into " + out.string()),
            std::string::npos)
      << slurp(log);
  const std::string events = slurp(out / "events.jsonl");
  EXPECT_NE(events.find("{\"step\":120,\"type\":\"fork\",\"parent\":\"" +
                        fs::absolute(parent).lexically_normal().string() + "\",\"epoch\":2,"),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("{\"step\":120,\"type\":\"param\",\"key\":\"reward.delta1\","
                        "\"value\":80.0,\"previous\":100.0,\"source\":\"fork\"}"),
            std::string::npos)
      << events;
  const std::string mine = slurp(out / "epochs.csv"), theirs = slurp(parent / "epochs.csv");
  const auto two_rows = [](const std::string& s) {
    std::size_t at = 0;
    for (int line = 0; line < 3; ++line) at = s.find('\n', at) + 1;
    return s.substr(0, at);
  };
  EXPECT_EQ(two_rows(mine), two_rows(theirs));
  EXPECT_NE(mine, theirs);
  EXPECT_EQ(std::count(mine.begin(), mine.end(), '\n'), 4);
  fs::remove_all(parent);
  fs::remove_all(out);
  fs::remove(log);
}

// `fragaria schedule --run DIR`: the live changes of a run made from the TUI's queue and a
// fork, as a schedule file; `train --config DIR/config.toml --schedule FILE` trains the very
// run again (epochs.csv and episodes.csv byte for byte).
TEST(ScheduleCommand, ExportedScheduleReproducesTheRun) {
  if (kBinary.empty()) GTEST_SKIP() << "the fragaria binary is not built";
  const fs::path parent = scratch("sched-parent"), fork = scratch("sched-fork"),
                 again = scratch("sched-again"), file = scratch("sched.txt"),
                 log = scratch("sched.log");
  {
    fragaria::rl::ExperimentConfig c;
    c.train.scene = "scenes/four.toml";
    c.train.algo = "drfw-tqc";
    c.train.seed = 4;
    c.train.steps_per_epoch = 60;
    c.train.epochs = 3;
    c.agent.common.hidden_units = 32;
    c.agent.common.batch_size = 16;
    c.agent.common.learning_starts = 20;
    c.agent.common.buffer_size = 5000;
    auto t = fragaria::rl::Trainer::create(c, parent);
    // Changes as the TUI sends them, at steps 50 and 75 (and a refused one, not logged).
    while (t->step() < 50) t->step_once();
    t->param_queue().push({"reward.delta1", "70", 0, "the TUI"});
    t->param_queue().push({"agent.learning_rate", "-1", 0, "the TUI"});
    while (t->step() < 75) t->step_once();
    t->param_queue().push({"gfwn.groups", "2", 0, "the TUI"});
    t->param_queue().push({"reward.d_phi_m", "0.05", 0, "the TUI"});
    while (t->step() < 120) t->step_once();
    t->checkpoint();
  }
  // The fork adds its own change at step 120 and runs to the end.
  ASSERT_EQ(run({"train", "--fork", parent.string(), "--set", "reward.delta2=35", "--out",
                 fork.string()},
                log),
            0)
      << slurp(log);
  ASSERT_EQ(run({"schedule", "--run", fork.string(), "--out", file.string()}, log), 0)
      << slurp(log);
  EXPECT_NE(slurp(log).find("wrote " + file.string() + " (4 live changes)"), std::string::npos)
      << slurp(log);
  const std::string schedule = slurp(file);
  EXPECT_NE(schedule.find("\n50 reward.delta1=70.0\n75 gfwn.groups=2\n75 reward.d_phi_m=0.05\n"
                          "120 reward.delta2=35.0\n"),
            std::string::npos)
      << schedule;
  ASSERT_EQ(run({"train", "--config", (fork / "config.toml").string(), "--schedule",
                 file.string(), "--out", again.string()},
                log),
            0)
      << slurp(log);
  const std::string epochs = slurp(fork / "epochs.csv");
  EXPECT_EQ(std::count(epochs.begin(), epochs.end(), '\n'), 4);
  EXPECT_EQ(slurp(again / "epochs.csv"), epochs);
  EXPECT_EQ(slurp(again / "episodes.csv"), slurp(fork / "episodes.csv"));

  EXPECT_EQ(run({"schedule", "--run", (parent / "nope").string()}, log), 2);
  EXPECT_NE(slurp(log).find("nope: no such run directory"), std::string::npos) << slurp(log);
  for (const auto& p : {parent, fork, again}) fs::remove_all(p);
  fs::remove(file);
  fs::remove(log);
}

}  // namespace
