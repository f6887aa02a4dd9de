#include "rl/experiment/sweep_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rl/experiment/run_files.h"
#include "rl/rundir/events.h"
#include "rl/rundir/layout.h"
#include "rl/rundir/run_lock.h"
#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

fs::path lock_path(const fs::path& sweep_dir, int index) {
  return sweep_dir / "locks" / (std::to_string(index) + ".lock");
}

// An exclusive lock on a run, or -1 when another process holds it. The fd is
// close-on-exec; launch() hands it to the trainer on purpose.
int try_lock_run(const fs::path& sweep_dir, int index) {
  std::error_code ec;
  fs::create_directories(sweep_dir / "locks", ec);
  const int fd = ::open(lock_path(sweep_dir, index).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error(lock_path(sweep_dir, index).string() +
                             ": cannot open: " + std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool run_is_locked(const fs::path& sweep_dir, int index) {
  std::error_code ec;
  if (!fs::exists(lock_path(sweep_dir, index), ec)) return false;
  const int fd = ::open(lock_path(sweep_dir, index).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return locked;
}

// One whole line appended with a single write (O_APPEND keeps lines whole
// when several tasks append at once).
void append_line(const fs::path& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot append: " + std::strerror(errno));
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::fsync(fd);
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size())) {
    throw std::runtime_error(path.string() + ": short write");
  }
}

std::string last_nonempty_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last;
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

std::string hostname() {
  char buf[256] = {0};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// Forks and execs `exe args...` with stdout and stderr appended to `log`,
// stdin from /dev/null, `lock_fd` kept open across exec, and SIGTERM sent to
// the child if this process dies (so killing a runner stops its trainers
// cleanly: they checkpoint on SIGTERM).
pid_t launch(const fs::path& exe, const std::vector<std::string>& args, const fs::path& log,
             int lock_fd, const std::string& workdir) {
  std::error_code ec;
  fs::create_directories(log.parent_path(), ec);
  {
    std::string cmd = exe.string();
    for (const auto& a : args) cmd += " " + a;
    append_line(log, "=== " + now_utc() + " on " + hostname() + ": " + cmd);
  }
  std::vector<std::string> argv_text;
  argv_text.push_back(exe.string());
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_text = log.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(130);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(log_text.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (in >= 0) ::dup2(in, 0);
    if (out >= 0) {
      ::dup2(out, 1);
      ::dup2(out, 2);
    }
    if (lock_fd >= 0) ::fcntl(lock_fd, F_SETFD, 0);
    if (!workdir.empty() && ::chdir(workdir.c_str()) != 0) {
      const std::string msg =
          "fragaria sweep: cannot enter the sweep's working directory " + workdir + "\n";
      [[maybe_unused]] auto n = ::write(2, msg.data(), msg.size());
      ::_exit(127);
    }
    ::execv(argv[0], argv.data());
    const std::string msg =
        "fragaria sweep: cannot run " + argv_text[0] + ": " + std::strerror(errno) + "\n";
    [[maybe_unused]] auto n = ::write(2, msg.data(), msg.size());
    ::_exit(127);
  }
  return pid;
}

// How an ended trainer is recorded: failures carry the trainer's message.
AttemptRecord make_attempt(const fs::path& sweep_dir, const SweepRun& run, int wait_status,
                           const std::string& backend) {
  AttemptRecord a;
  a.index = run.index;
  a.backend = backend;
  if (WIFEXITED(wait_status)) {
    a.exit_code = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    a.exit_code = -1;
    a.signal = WTERMSIG(wait_status);
  }
  if (a.exit_code == 1 || a.exit_code == 2 || a.exit_code == 127) {
    const RunFacts f = read_run_facts(sweep_dir / run.run_dir(), run.epochs);
    a.reason = !f.error.empty() ? f.error : last_nonempty_line(sweep_dir / run.log_file());
    if (a.reason.empty()) a.reason = "exit code " + std::to_string(a.exit_code);
    if (a.exit_code == 127) a.exit_code = 1;
  }
  return a;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--";
  char buf[48];
  const long s = std::lround(seconds);
  if (s >= 86400) {
    std::snprintf(buf, sizeof buf, "%ldd %02ldh", s / 86400, (s % 86400) / 3600);
  } else if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh %02ldm", s / 3600, (s % 3600) / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm %02lds", s / 60, s % 60);
  }
  return buf;
}

struct SourceSweep {
  fs::path dir;
  SweepManifest manifest;
};

std::optional<SourceSweep> read_source(const SweepManifest& m) {
  if (m.transfer_from.empty()) return std::nullopt;
  return SourceSweep{m.transfer_from, read_manifest(m.transfer_from)};
}

// Runs a command, returns its stdout (stderr dropped) and exit status.
std::pair<int, std::string> capture(const std::string& command) {
  std::FILE* p = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (!p) return {-1, ""};
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

struct Submission {
  std::string job_id;
  std::vector<int> indices;
};

std::vector<Submission> read_submissions(const fs::path& sweep_dir) {
  std::vector<Submission> subs;
  std::ifstream in(sweep_dir / "slurm" / "submissions.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    // {"step":0,"type":"submission","job_id":"12","array":"0-3,5",...}
    std::map<std::string, std::string> fields;
    if (!parse_flat_json(line, fields)) continue;
    auto field = [&](const std::string& key) -> std::string {
      const auto it = fields.find(key);
      return it == fields.end() ? "" : it->second;
    };
    Submission s;
    s.job_id = field("job_id");
    const std::string array = field("array");
    if (s.job_id.empty() || array.empty()) continue;
    try {
      for (auto i : parse_seed_list(array, "submission")) s.indices.push_back(static_cast<int>(i));
    } catch (const std::invalid_argument&) {
      continue;
    }
    subs.push_back(std::move(s));
  }
  return subs;
}

std::string job_of(const std::vector<Submission>& subs, int index) {
  for (auto it = subs.rbegin(); it != subs.rend(); ++it) {
    if (std::find(it->indices.begin(), it->indices.end(), index) != it->indices.end()) {
      return it->job_id;
    }
  }
  return "";
}

struct SlurmTaskState {
  std::string state, reason;
};

// squeue's view of the array tasks of `job_ids` (finished ones while Slurm
// still remembers them); sacct fills in the rest where accounting is on.
std::map<std::string, SlurmTaskState> query_slurm(const std::vector<std::string>& job_ids,
                                                  bool& answered) {
  std::map<std::string, SlurmTaskState> states;
  answered = false;
  for (const auto& job : job_ids) {
    auto [code, out] = capture("squeue -h -r -t all -o '%i|%T|%r' -j " + sh_quote(job));
    if (code == 0) answered = true;
    std::istringstream lines(out);
    std::string line;
    while (std::getline(lines, line)) {
      const auto a = line.find('|'), b = line.find('|', a + 1);
      if (a == std::string::npos || b == std::string::npos) continue;
      states[line.substr(0, a)] = {line.substr(a + 1, b - a - 1), line.substr(b + 1)};
    }
    auto [acode, aout] = capture("sacct -n -P -X -o JobID,State -j " + sh_quote(job));
    if (acode != 0) continue;
    answered = true;
    std::istringstream alines(aout);
    while (std::getline(alines, line)) {
      const auto a = line.find('|');
      if (a == std::string::npos) continue;
      const std::string id = line.substr(0, a);
      std::string state = line.substr(a + 1);
      state = state.substr(0, state.find(' '));  // "CANCELLED by 0"
      if (!states.count(id)) states[id] = {state, ""};
    }
  }
  return states;
}

}  // namespace

fs::path self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot read /proc/self/exe: " + ec.message());
  return p;
}

fs::path train_executable() {
  if (const char* e = std::getenv("FRAGARIA_TRAIN_EXECUTABLE"); e && *e) return fs::absolute(e);
  return self_executable();
}

std::vector<std::string> prepare_train_arguments(const fs::path& sweep_dir, const SweepRun& run) {
  const fs::path run_dir = fs::absolute(sweep_dir / run.run_dir()).lexically_normal();
  // A run another process trains is neither resumed nor cleared: the task is refused.
  if (const long holder = run_lock_holder(run_dir)) {
    throw InputError(run_dir.string() + ": is being written by process " +
                     std::to_string(holder) + ", which holds its lock " +
                     (run_dir / kLockFile).string() + "; the sweep's task for it is refused");
  }
  const RunFacts f = read_run_facts(run_dir, run.epochs);
  if (f.has_checkpoint) return {"train", "--resume", run_dir.string()};
  std::error_code ec;
  if (f.exists) {
    // Killed before its first checkpoint: nothing to keep but less than an epoch.
    // Only a folder that looks like a run (or is empty) is removed.
    bool is_run = true;
    for (const auto& e : fs::directory_iterator(run_dir, ec)) {
      if (!is_run_file(e.path().filename().string())) is_run = false;
    }
    if (!is_run) {
      throw std::runtime_error(run_dir.string() +
                               ": exists, has no checkpoint and holds files a run does not "
                               "write; move it away to let the sweep start this run");
    }
    fs::remove_all(run_dir, ec);
    if (ec) throw std::runtime_error(run_dir.string() + ": cannot remove: " + ec.message());
  }
  const fs::path cfg = fs::absolute(sweep_dir / run.config_file()).lexically_normal();
  if (!fs::exists(cfg, ec)) {
    fs::create_directories(cfg.parent_path(), ec);
    write_file_atomic(cfg, run.config_toml);
  }
  fs::create_directories(run_dir.parent_path(), ec);
  std::vector<std::string> args{"train", "--config", cfg.string(), "--out", run_dir.string()};
  if (!run.transfer_from.empty()) {
    args.push_back("--transfer-from");
    args.push_back(run.transfer_from);
  }
  return args;
}

// ---- the local backend -------------------------------------------------------------

int run_sweep_local(const fs::path& sweep_dir, const LocalRunOptions& opt) {
  const SweepManifest m = read_manifest(sweep_dir);
  const std::optional<SourceSweep> source = read_source(m);
  const fs::path exe = train_executable();
  const int jobs =
      opt.jobs > 0 ? opt.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  // Trainers left at train.threads = 0 share the cores (automatic_threads).
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  ::setenv("FRAGARIA_THREADS_PER_RUN", std::to_string(std::max(1, cores / jobs)).c_str(), 1);
  std::FILE* out = opt.out ? opt.out : stdout;
  const std::size_t n = m.runs.size();
  std::error_code ec;
  fs::create_directories(sweep_dir / "logs", ec);

  struct Child {
    int index;
    pid_t pid;
    int lock_fd;
  };
  std::vector<Child> children;
  std::vector<int> attempts(n, 0);     // started in this session
  std::vector<bool> failed(n, false);  // failed (this session or before)
  std::vector<bool> done(n, false);
  std::vector<int> epochs_done(n, 0);
  std::map<int, AttemptRecord> last = read_last_attempts(sweep_dir);
  for (std::size_t i = 0; i < n; ++i) {
    const RunFacts f = read_run_facts(sweep_dir / m.runs[i].run_dir(), m.runs[i].epochs);
    done[i] = f.finished;
    epochs_done[i] = f.epochs_done;
    auto it = last.find(static_cast<int>(i));
    if (!done[i] && it != last.end() && (it->second.exit_code == 1 || it->second.exit_code == 2)) {
      failed[i] = !opt.retry_failed;
    }
  }
  auto steps_done = [&] {
    std::int64_t s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      s += std::min<std::int64_t>(epochs_done[i], m.runs[i].epochs) * m.runs[i].steps_per_epoch;
    }
    return s;
  };
  std::int64_t total_steps = 0;
  for (const auto& r : m.runs) total_steps += r.total_steps();
  const std::int64_t start_steps = steps_done();
  const auto start = Clock::now();
  auto last_report = Clock::now() - std::chrono::hours(1);
  bool line_open = false;

  auto say = [&](const std::string& text) {
    if (opt.tty && line_open) std::fprintf(out, "\r\x1b[K");
    line_open = false;
    std::fprintf(out, "%s\n", text.c_str());
    std::fflush(out);
  };
  auto report = [&](bool force) {
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_report).count();
    if (!force && since < (opt.tty ? 1.0 : opt.report_every_s)) return;
    last_report = now;
    int n_done = 0, n_failed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      n_done += done[i];
      n_failed += failed[i] && !done[i];
    }
    const std::int64_t s = steps_done();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double rate = elapsed > 0 ? static_cast<double>(s - start_steps) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_steps - s) / rate : NAN;
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "sweep: %d/%zu done, %zu running, %d failed | %.1f%% of %lld steps | %s "
        "elapsed | ETA %s",
        n_done, n, children.size(), n_failed,
        total_steps > 0 ? 100.0 * static_cast<double>(s) / static_cast<double>(total_steps) : 0.0,
        static_cast<long long>(total_steps), format_duration(elapsed).c_str(),
        format_duration(eta).c_str());
    if (opt.tty) {
      std::fprintf(out, "\r%s\x1b[K", buf);
      line_open = true;
    } else {
      std::fprintf(out, "%s\n", buf);
    }
    std::fflush(out);
  };

  auto source_state = [&](const SweepRun& r) -> std::pair<bool, bool> {  // (finished, running)
    if (!source || r.depends_on < 0) return {true, false};
    const SweepRun& s = source->manifest.runs.at(static_cast<std::size_t>(r.depends_on));
    const RunFacts f = read_run_facts(source->dir / s.run_dir(), s.epochs);
    return {f.finished, run_is_locked(source->dir, s.index)};
  };

  int stops_seen = 0;
  bool stopping = false;
  while (true) {
    const int stops = opt.stop_requests ? opt.stop_requests->load() : 0;
    if (stops > stops_seen) {
      stops_seen = stops;
      stopping = true;
      const int sig = stops >= 2 ? SIGKILL : SIGTERM;
      for (const auto& c : children) ::kill(c.pid, sig);
      if (!children.empty()) {
        say(sig == SIGTERM ? "sweep: stopping: the running trainers checkpoint and exit"
                           : "sweep: killing the running trainers");
      }
    }
    // Reap ended trainers.
    for (auto it = children.begin(); it != children.end();) {
      int status = 0;
      const pid_t r = ::waitpid(it->pid, &status, WNOHANG);
      if (r == 0) {
        ++it;
        continue;
      }
      const SweepRun& run = m.runs[static_cast<std::size_t>(it->index)];
      const AttemptRecord a = make_attempt(sweep_dir, run, status, "local");
      append_line(sweep_dir / "attempts.jsonl", attempt_to_json(a));
      ::close(it->lock_fd);
      const RunFacts f = read_run_facts(sweep_dir / run.run_dir(), run.epochs);
      epochs_done[static_cast<std::size_t>(it->index)] = f.epochs_done;
      if (f.finished) {
        done[static_cast<std::size_t>(it->index)] = true;
        say("finished " + run.name);
      } else if (a.exit_code == 1 || a.exit_code == 2) {
        failed[static_cast<std::size_t>(it->index)] = true;
        say("failed   " + run.name + ": " + a.reason);
      } else if (!stopping) {
        say("stopped  " + run.name + " at epoch " + std::to_string(f.epochs_done) + " (" +
            (a.signal ? "signal " + std::to_string(a.signal)
                      : "exit " + std::to_string(a.exit_code)) +
            "); it resumes");
      }
      it = children.erase(it);
    }
    if (stopping) {
      if (children.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    // Progress of the running ones.
    for (const auto& c : children) {
      const SweepRun& run = m.runs[static_cast<std::size_t>(c.index)];
      epochs_done[static_cast<std::size_t>(c.index)] =
          read_run_facts(sweep_dir / run.run_dir(), run.epochs).epochs_done;
    }
    // Start what can start; note what others run or what waits on a source.
    bool others_running = false, waiting_on_running_source = false;
    std::vector<std::string> blocked;
    for (std::size_t i = 0; i < n && static_cast<int>(children.size()) <= jobs; ++i) {
      if (done[i] || failed[i]) continue;
      if (std::any_of(children.begin(), children.end(),
                      [&](auto& c) { return c.index == static_cast<int>(i); })) {
        continue;
      }
      const SweepRun& run = m.runs[i];
      const RunFacts f = read_run_facts(sweep_dir / run.run_dir(), run.epochs);
      epochs_done[i] = f.epochs_done;
      if (f.finished) {
        done[i] = true;
        continue;
      }
      if (attempts[i] >= 3) {
        failed[i] = true;
        say("failed   " + run.name + ": interrupted three times in this session");
        continue;
      }
      const auto [source_finished, source_running] = source_state(run);
      if (!source_finished) {
        if (source_running) {
          waiting_on_running_source = true;
        } else {
          blocked.push_back(run.name);
        }
        continue;
      }
      if (static_cast<int>(children.size()) >= jobs) {
        others_running = true;  // more to do: keep going
        continue;
      }
      const int fd = try_lock_run(sweep_dir, run.index);
      if (fd < 0) {
        others_running = true;
        continue;
      }
      try {
        const std::vector<std::string> args = prepare_train_arguments(sweep_dir, run);
        const pid_t pid = launch(exe, args, sweep_dir / run.log_file(), fd, m.workdir);
        children.push_back({run.index, pid, fd});
        ++attempts[i];
        say((args[1] == "--resume" ? "resumed  " : "started  ") + run.name +
            (args[1] == "--resume" ? " at epoch " + std::to_string(f.epochs_done) : ""));
      } catch (const std::exception& e) {
        ::close(fd);
        failed[i] = true;
        AttemptRecord a;
        a.index = run.index;
        // Refused as bad input (a run another process holds): 2, as `train` would exit.
        a.exit_code = dynamic_cast<const InputError*>(&e) ? 2 : 1;
        a.reason = e.what();
        a.backend = "local";
        append_line(sweep_dir / "attempts.jsonl", attempt_to_json(a));
        say("failed   " + run.name + ": " + e.what());
      }
    }
    report(false);
    if (children.empty() && !others_running && !waiting_on_running_source) {
      if (!blocked.empty()) {
        say("sweep: " + std::to_string(blocked.size()) + " runs wait for transfer sources that " +
            "nobody runs (first: " + blocked.front() + "); run `fragaria sweep run " +
            m.transfer_from + "` first");
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  report(true);
  if (opt.tty && line_open) std::fprintf(out, "\n");
  if (stopping) {
    say("sweep: stopped; run the same command again to continue");
    return 130;
  }
  const bool all_done = std::all_of(done.begin(), done.end(), [](bool d) { return d; });
  return all_done ? 0 : 1;
}

// ---- one Slurm task ----------------------------------------------------------------

namespace {
std::atomic<pid_t> g_task_child{0};
void forward_signal(int sig) {
  if (const pid_t p = g_task_child.load(); p > 0) ::kill(p, sig);
}
}  // namespace

int run_sweep_task(const fs::path& sweep_dir, int index, const std::string& backend) {
  const SweepManifest m = read_manifest(sweep_dir);
  if (index < 0 || index >= static_cast<int>(m.runs.size())) {
    throw InputError("--index " + std::to_string(index) + ": the sweep has runs 0 to " +
                                std::to_string(m.runs.size() - 1));
  }
  const SweepRun& run = m.runs[static_cast<std::size_t>(index)];
  // A requeued task may start while its previous instance still exits.
  int fd = -1;
  for (int tries = 0; tries < 600 && fd < 0; ++tries) {
    fd = try_lock_run(sweep_dir, index);
    if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (fd < 0)
    throw std::runtime_error(run.name + ": another process has held its lock for 2 minutes");
  if (read_run_facts(sweep_dir / run.run_dir(), run.epochs).finished) {
    std::printf("%s: already finished\n", run.name.c_str());
    ::close(fd);
    return 0;
  }
  if (!run.transfer_from.empty()) {
    const SweepManifest src = read_manifest(m.transfer_from);
    const SweepRun& s = src.runs.at(static_cast<std::size_t>(run.depends_on));
    if (!read_run_facts(fs::path(m.transfer_from) / s.run_dir(), s.epochs).finished) {
      ::close(fd);
      throw std::runtime_error(run.name + ": its transfer source " + run.transfer_from +
                               " has not finished");
    }
  }
  const std::vector<std::string> args = prepare_train_arguments(sweep_dir, run);
  std::printf("%s: %s\n", run.name.c_str(), args[1] == "--resume" ? "resuming" : "starting");
  std::fflush(stdout);
  struct sigaction sa {};
  sa.sa_handler = forward_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGINT, &sa, nullptr);
  const pid_t pid = launch(train_executable(), args, sweep_dir / run.log_file(), fd, m.workdir);
  g_task_child.store(pid);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  g_task_child.store(0);
  const AttemptRecord a = make_attempt(sweep_dir, run, status, backend);
  append_line(sweep_dir / "attempts.jsonl", attempt_to_json(a));
  ::close(fd);
  if (a.signal) return 128 + a.signal;
  return a.exit_code;
}

// ---- status --------------------------------------------------------------------------

int SweepStatus::count(RunStatus s) const {
  return static_cast<int>(std::count_if(
      rows.begin(), rows.end(), [&](const RunStatusRow& r) { return r.status.status == s; }));
}

std::string submitted_job_of(const fs::path& sweep_dir, int index) {
  return job_of(read_submissions(sweep_dir), index);
}

SweepStatus sweep_status(const fs::path& sweep_dir, bool query) {
  SweepStatus st;
  st.manifest = read_manifest(sweep_dir);
  const auto last = read_last_attempts(sweep_dir);
  const auto subs = read_submissions(sweep_dir);
  std::map<std::string, SlurmTaskState> slurm;
  if (query && !subs.empty()) {
    std::vector<std::string> jobs;
    for (const auto& s : subs) {
      if (std::find(jobs.begin(), jobs.end(), s.job_id) == jobs.end()) jobs.push_back(s.job_id);
    }
    slurm = query_slurm(jobs, st.slurm_queried);
    if (!st.slurm_queried) st.slurm_note = "squeue and sacct did not answer; run directories only";
  }
  std::optional<SourceSweep> source;
  std::vector<RunFacts> source_facts;
  if (!st.manifest.transfer_from.empty()) {
    source = read_source(st.manifest);
    for (const auto& s : source->manifest.runs) {
      source_facts.push_back(read_run_facts(source->dir / s.run_dir(), s.epochs));
    }
  }
  for (const auto& run : st.manifest.runs) {
    RunStatusRow row;
    row.run = &run;
    row.facts = read_run_facts(sweep_dir / run.run_dir(), run.epochs);
    StatusInputs in;
    in.facts = row.facts;
    in.locked = run_is_locked(sweep_dir, run.index);
    if (auto it = last.find(run.index); it != last.end()) in.last = it->second;
    const std::string job = job_of(subs, run.index);
    if (!job.empty()) {
      row.slurm_job = job + "_" + std::to_string(run.index);
      if (auto it = slurm.find(row.slurm_job); it != slurm.end()) {
        in.slurm_state = it->second.state;
        in.slurm_reason = it->second.reason;
      }
    }
    if (source && run.depends_on >= 0) {
      const auto& f = source_facts.at(static_cast<std::size_t>(run.depends_on));
      in.source_name = source->manifest.runs.at(static_cast<std::size_t>(run.depends_on)).name +
                       " of " + source->dir.string();
      in.source_status = f.finished         ? RunStatus::Done
                         : !f.error.empty() ? RunStatus::Failed
                                            : RunStatus::Pending;
    }
    row.status = classify_run(in, run.epochs);
    st.rows.push_back(std::move(row));
  }
  return st;
}

std::string format_status(const SweepStatus& st, bool all) {
  std::ostringstream out;
  out << st.rows.size() << " runs: " << st.count(RunStatus::Done) << " done, "
      << st.count(RunStatus::Running) << " running, " << st.count(RunStatus::Pending)
      << " pending, " << st.count(RunStatus::Failed) << " failed\n";
  if (!st.slurm_note.empty()) out << "note: " << st.slurm_note << "\n";
  std::size_t width = 0;
  for (const auto& r : st.rows) width = std::max(width, r.run->name.size());
  int not_started = 0;
  for (const RunStatus s :
       {RunStatus::Failed, RunStatus::Running, RunStatus::Pending, RunStatus::Done}) {
    for (const auto& r : st.rows) {
      if (r.status.status != s) continue;
      if (!all && s == RunStatus::Done) continue;
      // Runs not started yet say nothing one by one (180 lines at first).
      if (!all && s == RunStatus::Pending && r.status.detail == "not started" &&
          r.slurm_job.empty()) {
        ++not_started;
        continue;
      }
      char name[512];
      std::snprintf(name, sizeof name, "%-8s %-*s  ", status_name(s), static_cast<int>(width),
                    r.run->name.c_str());
      out << name << r.status.detail;
      if (!r.slurm_job.empty()) out << " [job " << r.slurm_job << "]";
      out << "\n";
    }
  }
  if (not_started > 0) {
    out << "pending  " << not_started << (not_started == 1 ? " run" : " runs")
        << " not started (--all lists them)\n";
  }
  return out.str();
}

// ---- submission -------------------------------------------------------------------------

SubmitResult submit_sweep(const fs::path& sweep_dir, SbatchOptions options, bool dry_run,
                          bool retry_failed) {
  const fs::path dir = fs::absolute(sweep_dir).lexically_normal();
  const SweepStatus st = sweep_status(dir, true);
  const auto last = read_last_attempts(dir);
  SubmitResult result;
  for (const auto& row : st.rows) {
    const auto& s = row.status;
    if (s.status == RunStatus::Done || s.status == RunStatus::Running) continue;
    if (s.status == RunStatus::Pending && s.detail.rfind("slurm ", 0) == 0) continue;  // queued
    if (s.status == RunStatus::Failed) {
      if (s.detail.rfind("its transfer source ", 0) == 0) continue;  // cannot run
      const auto it = last.find(row.run->index);
      const bool trainer_failed =
          it != last.end() && (it->second.exit_code == 1 || it->second.exit_code == 2);
      if (trainer_failed && !retry_failed) continue;
    }
    result.indices.push_back(row.run->index);
  }
  if (result.indices.empty()) return result;

  const SweepManifest& m = st.manifest;
  if (!m.transfer_from.empty()) {
    const fs::path src = m.transfer_from;
    const SweepManifest source = read_manifest(src);
    const auto subs = read_submissions(src);
    result.dependency = slurm_dependency(
        m.runs, result.indices, [&](int i) { return job_of(subs, i); },
        [&](int i) {
          const SweepRun& r = source.runs.at(static_cast<std::size_t>(i));
          return read_run_facts(src / r.run_dir(), r.epochs).finished;
        });
  }
  options.dependency = result.dependency;
  std::vector<std::pair<std::string, std::string>> env;
  if (const char* e = std::getenv("FRAGARIA_TRAIN_EXECUTABLE"); e && *e) {
    env.emplace_back("FRAGARIA_TRAIN_EXECUTABLE", fs::absolute(e).string());
  }
  const std::string script = sbatch_script(options, result.indices, self_executable(), dir, env);
  std::error_code ec;
  fs::create_directories(dir / "slurm", ec);
  fs::create_directories(dir / "logs", ec);
  int k = 0;
  while (fs::exists(dir / "slurm" / ("array-" + std::to_string(k) + ".sbatch"), ec)) ++k;
  result.script = dir / "slurm" / ("array-" + std::to_string(k) + ".sbatch");
  write_file_atomic(result.script, script);
  if (dry_run) return result;

  const std::string command = "sbatch --parsable " + sh_quote(result.script.string());
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("cannot run sbatch");
  std::string text;
  char buf[1024];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, got);
  const int status = ::pclose(p);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("sbatch " + result.script.string() + " failed: " + text);
  }
  // --parsable prints "JOBID" or "JOBID;CLUSTER" (after any warnings).
  std::string job =
      text.substr(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
  job = job.substr(0, job.find(';'));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error("sbatch printed no job id: " + text);
  }
  result.job_id = job;
  append_line(dir / "slurm" / "submissions.jsonl", JsonLine(0, "submission")
                                                       .add("job_id", job)
                                                       .add("array", array_spec(result.indices))
                                                       .add("script", result.script.string())
                                                       .add("dependency", result.dependency)
                                                       .add("time", now_utc())
                                                       .str());
  return result;
}

}  // namespace fragaria::rl
