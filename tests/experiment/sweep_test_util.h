// Helpers of the sweep end-to-end tests: scratch folders, child processes of
// the fragaria binary with extra environment, files, and the choice of trainer
// (the real `fragaria train` when this build has it, else tests/experiment's
// fake_train stand-in).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace sweep_test {
namespace fs = std::filesystem;

inline fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("fragaria_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

inline int epoch_rows(const fs::path& run_dir) {
  const std::string t = read_file(run_dir / "epochs.csv");
  return t.empty() ? 0 : count_of(t, "\n") - 1;
}

// Starts `exe args...` with `env` added to this process's environment; its
// stdout and stderr go to `log` (appended).
inline pid_t spawn(const std::vector<std::string>& args,
                   const std::map<std::string, std::string>& env, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid` at most `timeout_s`; kills it (and returns -1) on timeout.
inline int wait_exit(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

inline int run(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
               const fs::path& log, double timeout_s = 120) {
  return wait_exit(spawn(args, env, log), timeout_s);
}

// The trainer the end-to-end tests drive.
struct TrainerChoice {
  bool real = false;
  std::map<std::string, std::string> env;  // FRAGARIA_TRAIN_EXECUTABLE for the stand-in
  std::vector<std::string> sets;           // tiny runs
};

// Whether this build's fragaria has a working `train` (it needs branches sim and rl).
inline bool binary_trains(const std::string& binary, std::string& settings) {
  const fs::path out =
      fs::temp_directory_path() / ("fragaria_settings_" + std::to_string(::getpid()));
  fs::remove(out);
  const int code = run({binary, "train", "--list-settings"}, {}, out, 60);
  settings = read_file(out);
  fs::remove(out);
  return code == 0 && settings.find("[train]") != std::string::npos;
}

inline TrainerChoice real_trainer(const std::string& settings, int epochs, int steps_per_epoch) {
  TrainerChoice c;
  c.real = true;
  c.sets = {"train.epochs=" + std::to_string(epochs),
            "train.steps_per_epoch=" + std::to_string(steps_per_epoch), "train.threads=1"};
  // Smaller networks and batches where the settings have them.
  auto has = [&](const std::string& section, const std::string& key) {
    const auto at = settings.find("[" + section + "]");
    if (at == std::string::npos) return false;
    const auto end = settings.find("\n[", at + 1);
    const auto k = settings.find("\n" + key + " = ", at);
    return k != std::string::npos && (end == std::string::npos || k < end);
  };
  if (has("agent", "batch_size")) c.sets.push_back("agent.batch_size=16");
  if (has("agent", "hidden_units")) c.sets.push_back("agent.hidden_units=32");
  if (has("agent", "learning_starts")) c.sets.push_back("agent.learning_starts=20");
  if (has("train", "log_contacts")) c.sets.push_back("train.log_contacts=false");
  return c;
}

inline TrainerChoice fake_trainer(const std::string& fake_path, int epochs, int epoch_ms) {
  TrainerChoice c;
  c.env["FRAGARIA_TRAIN_EXECUTABLE"] = fake_path;
  c.env["FAKE_TRAIN_EPOCH_MS"] = std::to_string(epoch_ms);
  c.sets = {"train.epochs=" + std::to_string(epochs), "train.steps_per_epoch=10"};
  return c;
}

}  // namespace sweep_test
