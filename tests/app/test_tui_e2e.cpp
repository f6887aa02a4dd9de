// End-to-end: the real `fragaria` executable inside tmux (its own server socket), driven
// with send-keys and read with capture-pane.
//  - SceneEditor: `fragaria scene edit` on a copy of scenes/four.toml; a too-small window
//    gets the size message, a resize brings the editor; select a fruit, move it, save;
//    `fragaria scene check` accepts the saved file and it loads back to the edited scene.
//  - Watch: `fragaria tui --watch DIR` on a run directory the test writes: header, charts
//    with the live-change marks in the right columns, episodes and events; read-only.
//  - Training: `fragaria tui` trains DRFW-TQC on four.toml with short epochs; delta1 and
//    K are changed in the parameter panel; the changes appear in events.jsonl and on the
//    screen; the scene editor tab moves a fruit and saves. Skipped (with the reason) when
//    the binary was built without the trainer.
//  - Locked: `fragaria tui --run DIR` on a run another process holds is refused, exit 2.
//  - Re-score and fork: delta1 = 80 typed (not applied) re-scores the recorded episodes on
//    the panel; F forks the run with it; the fork trains beside its parent, the runs tab
//    lists both with the fork point, and `plot curves` draws both with the fork marked.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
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

#include "sim/scene_file.h"

namespace fs = std::filesystem;
namespace sim = fragaria::sim;

namespace {

struct Result {
  int code = -1;
  std::string out;
};

Result shell(const std::string& command) {
  Result r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A tmux server of our own: nothing else on the machine is touched.
class Tmux {
 public:
  Tmux() : socket_("fragaria_e2e_" + std::to_string(::getpid())) {}
  ~Tmux() { shell(tmux() + " kill-server"); }
  std::string tmux() const { return "tmux -L " + socket_; }
  bool start(const std::string& command, int width, int height) {
    return shell(tmux() + " new-session -d -s e2e -x " + std::to_string(width) + " -y " +
                 std::to_string(height) + " " + quote(command))
               .code == 0;
  }
  void keys(const std::string& keys) { shell(tmux() + " send-keys -t e2e " + keys); }
  std::string screen() { return shell(tmux() + " capture-pane -p -t e2e").out; }
  void resize(int width, int height) {
    shell(tmux() + " resize-window -t e2e -x " + std::to_string(width) + " -y " +
          std::to_string(height));
  }
  // Polls the screen until it contains `text`.
  bool wait_for(const std::string& text, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (screen().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  // The line the cursor is on: the first whose first mark is '>'.
  std::string cursor_line() {
    std::istringstream lines(screen());
    for (std::string line; std::getline(lines, line);) {
      const auto first = line.find_first_not_of(' ');
      if (first != std::string::npos && line[first] == '>') return line;
    }
    return {};
  }
  // Presses `key` until the cursor's line holds `text`, one press at a time: each press waits
  // until the cursor has moved, so it never runs past the line it is looking for (a live
  // screen changes by itself, so "the screen changed" would not say the key was read).
  bool step_to(const std::string& text, const std::string& key, int presses) {
    for (int i = 0; i < presses; ++i) {
      const std::string before = cursor_line();
      if (before.find(text) != std::string::npos) return true;
      keys(key);
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
      while (cursor_line() == before && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    return cursor_line().find(text) != std::string::npos;
  }
  bool alive() { return shell(tmux() + " has-session -t e2e").code == 0; }
  bool wait_exit(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (!alive()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

 private:
  std::string socket_;
};

// A scratch copy of scenes/four.toml with the robot file beside it.
fs::path scratch_scene(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("fragaria_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "robots");
  const fs::path source = fs::path(FRAGARIA_SOURCE_DIR) / "scenes";
  fs::copy_file(source / "four.toml", dir / "four.toml");
  if (fs::exists(source / "robots" / "panda.urdf")) {
    fs::copy_file(source / "robots" / "panda.urdf", dir / "robots" / "panda.urdf");
  } else {
    // The editor never reads the robot; the scene parser only checks that the file exists.
    std::ofstream(dir / "robots" / "panda.urdf") << "<robot name=\"panda\"/>\n";
  }
  return dir;
}

std::string skip_reason(const std::string& subcommand) {
  const std::string binary = FRAGARIA_BINARY;
  if (binary.empty() || !fs::exists(binary)) return "FRAGARIA_BINARY is not built";
  if (shell("tmux -V").code != 0) return "tmux is not installed";
  if (shell(quote(binary) + " " + subcommand + " --help").code != 0) {
    return "FRAGARIA_BINARY has no `" + subcommand + "` command";
  }
  return "";
}

TEST(TuiEndToEnd, SceneEditorMovesAFruitAndSaves) {
  if (const auto why = skip_reason("scene edit"); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = scratch_scene("editor");
  const fs::path file = dir / "four.toml";
  const sim::SceneSpec before = sim::load_scene(file);

  Tmux t;
  ASSERT_TRUE(t.start(quote(FRAGARIA_BINARY) + " scene edit " + quote(file.string()), 60, 20));
  ASSERT_TRUE(t.wait_for("needs at least 80x24", 10)) << t.screen();
  EXPECT_NE(t.screen().find("60x20"), std::string::npos) << t.screen();
  t.resize(120, 40);
  ASSERT_TRUE(t.wait_for("Top view", 10)) << t.screen();
  EXPECT_NE(t.screen().find("Side view"), std::string::npos);
  EXPECT_NE(t.screen().find("Problems (0)"), std::string::npos) << t.screen();

  t.keys("]");   // fruits[1]
  t.keys("Up");  // +1 cm in x
  ASSERT_TRUE(t.wait_for("fruits[1] ripe fruit at (0.610", 10)) << t.screen();
  EXPECT_TRUE(t.wait_for("[modified]", 5));
  t.keys("w");
  ASSERT_TRUE(t.wait_for("saved", 10)) << t.screen();
  t.keys("?");
  ASSERT_TRUE(t.wait_for("Esc, q or ? closes", 5)) << t.screen();
  t.keys("Escape");
  t.keys("q");
  ASSERT_TRUE(t.wait_for("Quit fragaria?", 5)) << t.screen();
  t.keys("y");
  EXPECT_TRUE(t.wait_exit(10));

  const Result check = shell(quote(FRAGARIA_BINARY) + " scene check " + quote(file.string()));
  EXPECT_EQ(check.code, 0) << check.out;
  const sim::SceneSpec after = sim::load_scene(file);
  EXPECT_NEAR(after.fruits[1].position_m.x(), before.fruits[1].position_m.x() + 0.01, 1e-12);
  sim::SceneSpec expected = before;
  expected.fruits[1].position_m.x() += 0.01;
  EXPECT_TRUE(sim::scene_specs_equal(after, expected));
  fs::remove_all(dir);
}

// A run directory as the trainer writes it (docs/run-directory.md): 30 epochs of 100
// steps, live changes at steps 1000 and 2000 (epochs 10 and 20, 0-based).
fs::path synthetic_run(const fs::path& scene_dir) {
  const fs::path run = scene_dir / "run";
  fs::create_directories(run);
  std::ofstream(run / "config.toml")
      << "[train]\nscene = \"" << (scene_dir / "four.toml").string()
      << "\"\nalgo = \"drfw-tqc\"\nseed = 7\nsteps_per_epoch = 100\nepochs = 40\n\n"
         "[reward]\ndelta1 = 100.0\n";
  std::ofstream epochs(run / "epochs.csv");
  epochs << "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,"
            "angle_error\n";
  for (int i = 1; i <= 30; ++i) {
    epochs << i * 100 << ",1,4," << std::min(1.0, i / 25.0) << "," << -2000 + 60 * i << "," << i
           << "," << i << ",50,0.05\n";
  }
  std::ofstream episodes(run / "episodes.csv");
  episodes << "episode,seed,start_step,steps,return,picks,targets,success,terminated,truncated,"
              "ee_x,ee_y,ee_z,target_x,target_y,target_z,grasp_correct,angle_error\n";
  for (int i = 0; i < 40; ++i) {
    episodes << i << "," << i << "," << i * 75 << ",75," << -300 + 10 * i << ",2,4,0,1,0,"
             << "0.6,0,0.3,0.6,0,0.3,1,0.05\n";
  }
  episodes << "40,40,3000,61,123.5,4,4,1,1,0,0.6,0,0.3,0.6,0,0.3,1,0.04\n";
  std::ofstream(run / "events.jsonl")
      << "{\"step\":0,\"type\":\"start\"}\n"
         "{\"step\":1000,\"type\":\"param\",\"key\":\"reward.delta1\",\"value\":250,\"previous\":"
         "100}\n"
         "{\"step\":2000,\"type\":\"param\",\"key\":\"gfwn.groups\",\"value\":8,\"previous\":4}\n";
  return run;
}

// `tui --run` on a run that another process trains is refused before the terminal is taken
// over: exit 2, naming that process (here the test, holding the run's lock as a trainer
// does: an flock on DIR/.lock, which holds its pid), and nothing written.
TEST(TuiEndToEnd, RunOfARunAnotherProcessTrainsIsRefused) {
  if (const auto why = skip_reason("tui"); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = scratch_scene("locked");
  const fs::path run = synthetic_run(dir);
  fs::create_directories(run / "checkpoint");
  std::ofstream(run / "checkpoint" / "checkpoint.bin") << "x";
  const int fd = ::open((run / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::write(fd, (pid + "\n").data(), pid.size() + 1),
            static_cast<ssize_t>(pid.size() + 1));
  const std::string events = read_file(run / "events.jsonl");
  Tmux t;
  ASSERT_TRUE(t.start("sh -c " + quote(quote(FRAGARIA_BINARY) + " tui --ascii --run " +
                                       quote(run.string()) + "; echo exit=$?; sleep 60"),
                      400, 20));
  ASSERT_TRUE(t.wait_for("exit=", 30)) << t.screen();
  const std::string screen = t.screen();
  EXPECT_NE(screen.find(run.string() + ": is being written by process " + pid +
                        ", which holds its lock"),
            std::string::npos)
      << screen;
  EXPECT_NE(screen.find("exit=2"), std::string::npos) << screen;
  EXPECT_EQ(read_file(run / "events.jsonl"), events);
  ::close(fd);
  fs::remove_all(dir);
}

TEST(TuiEndToEnd, WatchShowsARunDirectory) {
  if (const auto why = skip_reason("tui"); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = scratch_scene("watch");
  const fs::path run = synthetic_run(dir);
  Tmux t;
  ASSERT_TRUE(
      t.start(quote(FRAGARIA_BINARY) + " tui --ascii --watch " + quote(run.string()), 120, 30));
  ASSERT_TRUE(t.wait_for("epoch 30/40", 10)) << t.screen();
  const std::string screen = t.screen();
  EXPECT_NE(screen.find("drfw-tqc on four.toml  seed 7  watching  step 3000/4000"),
            std::string::npos)
      << screen;
  EXPECT_NE(screen.find("#40  61 steps  return 123.5  picks 4/4"), std::string::npos) << screen;
  EXPECT_NE(screen.find("step 2000  param  gfwn.groups = 8 (was 4)"), std::string::npos) << screen;
  // Each chart's x axis runs over the protocol's 40 epochs with epoch numbers under it; the
  // changes in epochs 11 and 21 (steps 1000 and 2000 at 100 steps an epoch) are marked
  // between the labels 10 and 15 and between 20 and 25. Each has a y scale.
  std::vector<std::string> rows;
  std::string line;
  for (std::istringstream lines(screen); std::getline(lines, line);) rows.push_back(line);
  int axes = 0;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const std::string& axis = rows[i];
    if (axis.find("+-") == std::string::npos || axis.find('^') == std::string::npos) continue;
    ++axes;
    const std::string& labels = rows[i + 1];
    const auto at = [&](const char* label) { return labels.find(std::string(" ") + label + " ") + 1; };
    const auto first = axis.find('^'), second = axis.find('^', first + 1);
    EXPECT_GT(first, at("10")) << axis << "\n" << labels;
    EXPECT_LT(first, at("15")) << axis << "\n" << labels;
    EXPECT_GT(second, at("20")) << axis << "\n" << labels;
    EXPECT_LT(second, at("25")) << axis << "\n" << labels;
    EXPECT_NE(labels.find("ep"), std::string::npos) << labels;
  }
  EXPECT_NE(screen.find("100%+"), std::string::npos) << screen;  // the success rate's scale
  EXPECT_NE(screen.find("-2k+"), std::string::npos) << screen;   // the reward's
  EXPECT_EQ(axes, 2);  // success rate and reward
  t.keys("p");
  EXPECT_TRUE(t.wait_for("read-only", 5)) << t.screen();
  // The panel starts from the run's configuration (delta1 = 100.0, K = 4) and follows the
  // changes the run logged (delta1 = 250 at step 1000, K = 8 at step 2000).
  t.keys("Tab");
  EXPECT_TRUE(t.wait_for("delta1 (distance)    250.0        250.0", 5)) << t.screen();
  EXPECT_TRUE(t.step_to("K (GFWN groups)", "Down", 80)) << t.screen();
  EXPECT_TRUE(t.wait_for(">K (GFWN groups)      8            8", 5)) << t.screen();
  t.keys("Tab");  // the runs held: this one
  EXPECT_TRUE(t.wait_for("watching, shown", 5)) << t.screen();
  t.keys("Tab");  // the run's scene in the editor
  EXPECT_TRUE(t.wait_for("Top view", 5)) << t.screen();
  t.keys("BTab");  // shift-Tab goes back
  EXPECT_TRUE(t.wait_for("Runs (up/down choose", 5)) << t.screen();
  t.keys("q");
  t.keys("n");
  EXPECT_TRUE(t.wait_exit(10));
  fs::remove_all(dir);
}

TEST(TuiEndToEnd, TrainingLiveChangesAndSceneEditor) {
  if (const auto why = skip_reason("tui"); !why.empty()) GTEST_SKIP() << why;
  const Result help = shell(quote(FRAGARIA_BINARY) + " tui --help");
  if (help.out.find("training: available") == std::string::npos) {
    GTEST_SKIP() << "FRAGARIA_BINARY was built without the trainer (`fragaria tui --help` says "
                    "training is not built in): the picking environment and learners are not "
                    "merged yet";
  }
  const fs::path dir = scratch_scene("train");
  const fs::path run = dir / "run";
  const fs::path config = dir / "short.toml";
  std::ofstream(config) << "[train]\nscene = \"" << (dir / "four.toml").string()
                        << "\"\nalgo = \"drfw-tqc\"\nsteps_per_epoch = 200\nepochs = 50\n";

  Tmux t;
  ASSERT_TRUE(t.start("cd " + quote(dir.string()) + " && " + quote(FRAGARIA_BINARY) +
                          " tui --config " + quote(config.string()) + " --run " +
                          quote(run.string()),
                      140, 45));
  ASSERT_TRUE(t.wait_for("drfw-tqc on four.toml", 60)) << t.screen();
  ASSERT_TRUE(t.wait_for("steps/s", 10));
  t.keys("Tab");
  ASSERT_TRUE(t.wait_for("Live parameters", 5)) << t.screen();
  t.keys("2 5 0 Enter");  // delta1 = 250
  // Down to K, wherever the declarations put it among the live settings.
  ASSERT_TRUE(t.step_to("K (GFWN groups)", "Down", 80)) << t.screen();
  t.keys("Right");  // 4 -> 8
  t.keys("a");
  ASSERT_TRUE(t.wait_for("sent 2 change(s)", 5)) << t.screen();

  // The trainer logs both changes once it reaches its next step.
  bool logged = false;
  for (int i = 0; i < 300 && !logged; ++i) {
    const std::string events = read_file(run / "events.jsonl");
    logged = events.find("\"reward.delta1\"") != std::string::npos &&
             events.find("\"gfwn.groups\"") != std::string::npos;
    if (!logged) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(logged) << read_file(run / "events.jsonl");
  const std::string events = read_file(run / "events.jsonl");
  EXPECT_NE(events.find("250"), std::string::npos) << events;
  EXPECT_NE(events.find("\"value\":8"), std::string::npos) << events;
  t.keys("BTab");  // back to the dashboard, whose event log shows them
  EXPECT_TRUE(t.wait_for("reward.delta1", 10)) << t.screen();
  EXPECT_TRUE(t.wait_for("gfwn.groups", 10)) << t.screen();

  t.keys("e");
  ASSERT_TRUE(t.wait_for("Top view", 5)) << t.screen();
  const sim::SceneSpec before = sim::load_scene(dir / "four.toml");
  t.keys("] Up w");
  ASSERT_TRUE(t.wait_for("saved", 10)) << t.screen();
  t.keys("q");
  ASSERT_TRUE(t.wait_for("Checkpoint the run", 5)) << t.screen();
  t.keys("y");
  EXPECT_TRUE(t.wait_exit(60)) << t.screen();
  const sim::SceneSpec after = sim::load_scene(dir / "four.toml");
  EXPECT_NEAR(after.fruits[1].position_m.x(), before.fruits[1].position_m.x() + 0.01, 1e-12);
  EXPECT_EQ(
      shell(quote(FRAGARIA_BINARY) + " scene check " + quote((dir / "four.toml").string())).code,
      0);
  EXPECT_TRUE(fs::exists(run / "checkpoint"));
  fs::remove_all(dir);
}

// `n` with "keep this run going": a second run (another algorithm, the tuned delta1 kept)
// trains beside the first; the runs tab lists both; quitting checkpoints both.
TEST(TuiEndToEnd, NewRunBesideTheCurrentOne) {
  if (const auto why = skip_reason("tui"); !why.empty()) GTEST_SKIP() << why;
  if (shell(quote(FRAGARIA_BINARY) + " tui --help").out.find("training: available") ==
      std::string::npos)
    GTEST_SKIP() << "FRAGARIA_BINARY was built without the trainer";
  const fs::path dir = scratch_scene("beside");
  const fs::path run = dir / "run";
  const fs::path config = dir / "short.toml";
  std::ofstream(config) << "[train]\nscene = \"" << (dir / "four.toml").string()
                        << "\"\nalgo = \"drfw-tqc\"\nsteps_per_epoch = 100\nepochs = 50\n";
  Tmux t;
  ASSERT_TRUE(t.start("cd " + quote(dir.string()) + " && " + quote(FRAGARIA_BINARY) +
                          " tui --config " + quote(config.string()) + " --run " +
                          quote(run.string()),
                      160, 48));
  ASSERT_TRUE(t.wait_for("steps/s", 60)) << t.screen();
  t.keys("Tab");
  t.keys("8 0 Enter a");  // delta1 = 80
  ASSERT_TRUE(t.wait_for("sent 1 change(s)", 5)) << t.screen();
  bool applied = false;  // once the trainer has logged it, the panel's applied value is 80
  for (int i = 0; i < 600 && !applied; ++i) {
    applied = read_file(run / "events.jsonl").find("\"reward.delta1\"") != std::string::npos;
    if (!applied) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(applied) << read_file(run / "events.jsonl");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  t.keys("n");
  ASSERT_TRUE(t.wait_for("keep this run going beside the new one", 5)) << t.screen();
  EXPECT_NE(t.screen().find("keep this run's values (delta1 80"), std::string::npos)
      << t.screen();
  t.keys("Down g Enter");  // tqc, this run going on
  ASSERT_TRUE(t.wait_for("goes on (Runs lists both)", 60)) << t.screen();
  t.keys("Tab");  // Parameters of the new run: delta1 kept
  EXPECT_TRUE(t.wait_for("delta1 (distance)    80", 10)) << t.screen();
  t.keys("Tab");  // Runs
  ASSERT_TRUE(t.wait_for("running, shown", 10)) << t.screen();
  const std::string screen = t.screen();
  EXPECT_NE(screen.find("drfw-tqc"), std::string::npos) << screen;
  EXPECT_NE(screen.find(" 2  tqc-"), std::string::npos) << screen;
  t.keys("q");
  ASSERT_TRUE(t.wait_for("Checkpoint the 2 runs", 5)) << t.screen();
  t.keys("y");
  EXPECT_TRUE(t.wait_exit(90)) << t.screen();
  EXPECT_TRUE(fs::exists(run / "checkpoint"));
  int tqc_checkpoints = 0;
  for (const auto& entry : fs::directory_iterator(dir / "runs")) {
    tqc_checkpoints += fs::exists(entry.path() / "checkpoint");
    const std::string cfg = read_file(entry.path() / "config.toml");
    EXPECT_NE(cfg.find("algo = \"tqc\""), std::string::npos) << cfg;
    EXPECT_NE(cfg.find("delta1 = 80"), std::string::npos) << cfg;
  }
  EXPECT_EQ(tqc_checkpoints, 1);
  fs::remove_all(dir);
}

TEST(TuiEndToEnd, ReScoreTypedWeightsThenForkWithThem) {
  if (const auto why = skip_reason("tui"); !why.empty()) GTEST_SKIP() << why;
  if (shell(quote(FRAGARIA_BINARY) + " tui --help").out.find("training: available") ==
      std::string::npos)
    GTEST_SKIP() << "FRAGARIA_BINARY was built without the trainer";
  const fs::path dir = scratch_scene("fork");
  const fs::path run = dir / "run", fork = dir / "run-fork1";
  const fs::path config = dir / "short.toml";
  std::ofstream(config) << "[train]\nscene = \"" << (dir / "four.toml").string()
                        << "\"\nalgo = \"drfw-tqc\"\nsteps_per_epoch = 100\nepochs = 50\n";
  Tmux t;
  ASSERT_TRUE(t.start("cd " + quote(dir.string()) + " && " + quote(FRAGARIA_BINARY) +
                          " tui --config " + quote(config.string()) + " --run " +
                          quote(run.string()),
                      160, 48));
  ASSERT_TRUE(t.wait_for("steps/s", 60)) << t.screen();
  // Two episodes recorded (episode_terms.csv: the header and two rows).
  bool recorded = false;
  for (int i = 0; i < 1200 && !recorded; ++i) {
    const std::string terms = read_file(run / "episode_terms.csv");
    recorded = std::count(terms.begin(), terms.end(), '\n') >= 3;
    if (!recorded) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(recorded) << read_file(run / "episode_terms.csv");
  t.keys("Tab");
  ASSERT_TRUE(t.wait_for("Live parameters", 5)) << t.screen();
  t.keys("8 0 Enter");  // delta1 = 80, typed, not applied
  ASSERT_TRUE(t.wait_for("Re-score, nothing applied: the last", 10)) << t.screen();
  EXPECT_NE(t.screen().find("recorded episodes under delta1 (distance) = 80"), std::string::npos)
      << t.screen();
  EXPECT_NE(t.screen().find("episode  recorded  re-scored    change  rank"), std::string::npos)
      << t.screen();
  EXPECT_TRUE(t.wait_for("moved rank, Spearman's rho", 5)) << t.screen();
  EXPECT_EQ(read_file(run / "events.jsonl").find("\"reward.delta1\""), std::string::npos);

  t.keys("F");  // the run forks with the typed delta1; it keeps its own
  ASSERT_TRUE(t.wait_for("both go on (Runs lists them)", 90)) << t.screen();
  EXPECT_EQ(t.screen().find("forked run 1 at step 0 "), std::string::npos) << t.screen();
  const std::string events = read_file(fork / "events.jsonl");
  EXPECT_NE(events.find("\"type\":\"fork\",\"parent\":\"" + run.string() + "\""),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("\"key\":\"reward.delta1\",\"value\":80.0,\"previous\":100.0,"
                        "\"source\":\"fork\""),
            std::string::npos)
      << events;
  EXPECT_EQ(read_file(run / "events.jsonl").find("\"reward.delta1\""), std::string::npos);
  // Side by side on two cores: the parent goes on with one learner thread, a logged change.
  bool one_thread = false;
  for (int i = 0; i < 300 && !one_thread; ++i) {
    one_thread = read_file(run / "events.jsonl")
                     .find("\"key\":\"train.threads\",\"value\":1,\"previous\":0") !=
                 std::string::npos;
    if (!one_thread) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(one_thread) << read_file(run / "events.jsonl");
  t.keys("Tab");  // the fork's panel: delta1 80 applied
  EXPECT_TRUE(t.wait_for("delta1 (distance)    80.0         80.0", 10)) << t.screen();
  t.keys("Tab");  // Runs: both, the fork said
  ASSERT_TRUE(t.wait_for("fork of run at", 10)) << t.screen();
  EXPECT_NE(t.screen().find(" 1  run "), std::string::npos) << t.screen();
  EXPECT_NE(t.screen().find(" 2  run-fork1 "), std::string::npos) << t.screen();
  EXPECT_NE(t.screen().find(" fork, in the run's colour"), std::string::npos) << t.screen();
  // Both train on: the parent's epochs grow after the fork too.
  const auto epochs = [](const fs::path& r) {
    const std::string s = read_file(r / "epochs.csv");
    return std::count(s.begin(), s.end(), '\n');
  };
  const auto parent_then = epochs(run), fork_then = epochs(fork);
  bool both = false;
  for (int i = 0; i < 1200 && !both; ++i) {
    both = epochs(run) > parent_then && epochs(fork) > fork_then;
    if (!both) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(both) << epochs(run) << " " << epochs(fork);
  t.keys("q");
  ASSERT_TRUE(t.wait_for("Checkpoint the 2 runs", 5)) << t.screen();
  t.keys("y");
  EXPECT_TRUE(t.wait_exit(90)) << t.screen();

  // Compared in a PNG: both runs, the fork point and its change marked.
  const fs::path png = dir / "compare.png";
  const Result plot = shell(quote(FRAGARIA_BINARY) + " plot curves --run " + quote(run.string()) +
                            " --run " + quote(fork.string()) + " --out " + quote(png.string()));
  EXPECT_EQ(plot.code, 0) << plot.out;
  // The changes: the fork's delta1 and the parent's learner threads (labelled as such).
  EXPECT_NE(plot.out.find("2 groups, 2 panels, 2 live changes, 1 fork point marked"), std::string::npos)
      << plot.out;
  EXPECT_TRUE(fs::exists(png));
  fs::remove_all(dir);
}

}  // namespace
