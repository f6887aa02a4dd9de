// `fragaria sweep submit` against a real single-node Slurm: the test starts
// munged, slurmctld and slurmd (Debian's munge and slurm-wlm) with a
// configuration it writes into a scratch folder (loopback only, unused
// ports), submits a small sweep as a job array, SIGKILLs one array task while
// it runs, requeues it (scontrol requeue), and checks that every run completes,
// the killed one resumed from its checkpoint, with the results of an
// uninterrupted local sweep. The daemons are stopped by their pid files.
// Skipped with a message where Slurm cannot start (not root, no packages...).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <regex>

#include "tests/experiment/sweep_test_util.h"

using namespace sweep_test;

namespace {

const std::string kBinary = FRAGARIA_BINARY;
const std::string kFake = FAKE_TRAIN;

std::string find_program(const std::string& name) {
  for (const char* dir :
       {"/usr/sbin", "/usr/bin", "/sbin", "/bin", "/usr/local/sbin", "/usr/local/bin"}) {
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(s);
    return -1;
  }
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

// Output of a command (stdout and stderr) and its exit code.
std::pair<int, std::string> sh(const std::vector<std::string>& args, const fs::path& scratch_dir) {
  const fs::path out = scratch_dir / "cmd.out";
  fs::remove(out);
  const int code = run(args, {}, out, 60);
  return {code, read_file(out)};
}

// A one-node Slurm cluster in a scratch folder, for as long as the object lives.
class Cluster {
 public:
  explicit Cluster(fs::path dir) : dir_(std::move(dir)) {}
  ~Cluster() { stop(); }

  // Returns "" when the cluster is up, else why it could not start.
  std::string start() {
    if (::geteuid() != 0) return "the test runs Slurm's daemons as root (SlurmUser=root); not root";
    for (const char* p :
         {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "scancel", "sinfo"}) {
      if (find_program(p).empty())
        return std::string(p) + " is not installed (packages munge, slurm-wlm)";
    }
    char host[256] = {0};
    ::gethostname(host, sizeof host - 1);
    std::string node = host;
    node = node.substr(0, node.find('.'));
    const int ctld_port = free_port(), d_port = free_port();
    if (ctld_port <= 0 || d_port <= 0 || ctld_port == d_port) return "no free loopback ports";

    const fs::path munge = dir_ / "munge";
    fs::create_directories(munge);
    fs::permissions(munge, fs::perms::owner_all);
    {
      std::ifstream rnd("/dev/urandom", std::ios::binary);
      std::string key(1024, '\0');
      rnd.read(key.data(), 1024);
      std::ofstream(munge / "munge.key", std::ios::binary) << key;
      fs::permissions(munge / "munge.key", fs::perms::owner_read);
    }
    socket_ = (munge / "socket").string();
    munged_pid_ = munge / "munged.pid";
    auto [mcode, mout] =
        sh({find_program("munged"), "--force", "--key-file=" + (munge / "munge.key").string(),
            "--socket=" + socket_, "--pid-file=" + munged_pid_.string(),
            "--log-file=" + (munge / "munged.log").string(),
            "--seed-file=" + (munge / "seed").string()},
           dir_);
    if (mcode != 0) return "munged did not start: " + mout;

    for (const char* d : {"state", "spool", "log"}) fs::create_directories(dir_ / d);
    std::ofstream(dir_ / "plugstack.conf") << "";
    conf_ = dir_ / "slurm.conf";
    ctld_pid_ = dir_ / "slurmctld.pid";
    d_pid_ = dir_ / "slurmd.pid";
    std::ofstream c(conf_);
    c << "ClusterName=fragariatest\n"
      << "SlurmctldHost=" << node << "(127.0.0.1)\n"
      << "SlurmUser=root\nSlurmdUser=root\n"
      << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket_ << "\n"
      << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << d_port << "\n"
      << "StateSaveLocation=" << (dir_ / "state").string() << "\n"
      << "SlurmdSpoolDir=" << (dir_ / "spool").string() << "\n"
      << "SlurmctldPidFile=" << ctld_pid_.string() << "\nSlurmdPidFile=" << d_pid_.string() << "\n"
      << "SlurmctldLogFile=" << (dir_ / "log/slurmctld.log").string() << "\n"
      << "SlurmdLogFile=" << (dir_ / "log/slurmd.log").string() << "\n"
      << "PlugStackConfig=" << (dir_ / "plugstack.conf").string() << "\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
      << "ReturnToService=2\nJobRequeue=1\nMpiDefault=none\nSwitchType=switch/none\n"
      << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n"
      << "JobAcctGatherType=jobacct_gather/none\nMinJobAge=600\nKillWait=5\nInactiveLimit=0\n"
      << "SlurmctldTimeout=30\nSlurmdTimeout=30\n"
      << "NodeName=" << node
      << " NodeAddr=127.0.0.1 CPUs=" << std::max(1u, std::thread::hardware_concurrency())
      << " RealMemory=1000 State=UNKNOWN\n"
      << "PartitionName=test Nodes=" << node << " Default=YES MaxTime=INFINITE State=UP\n";
    c.close();
    ::setenv("SLURM_CONF", conf_.c_str(), 1);
    started_ = true;
    auto [ccode, cout] = sh({find_program("slurmctld"), "-f", conf_.string()}, dir_);
    if (ccode != 0) return "slurmctld did not start: " + cout;
    auto [dcode, dout] = sh({find_program("slurmd"), "-f", conf_.string()}, dir_);
    if (dcode != 0) return "slurmd did not start: " + dout;
    for (int i = 0; i < 150; ++i) {
      auto [code, out] = sh({find_program("sinfo"), "-h", "-o", "%t"}, dir_);
      if (code == 0 && out.find("idle") != std::string::npos) return "";
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return "the node did not become idle within 30 s:\n" + read_file(dir_ / "log/slurmctld.log") +
           read_file(dir_ / "log/slurmd.log");
  }

  void stop() {
    if (!started_ && munged_pid_.empty()) return;
    if (started_) {
      sh({find_program("scancel"), "--full", "--user=root", "--signal=KILL"}, dir_);
      for (int i = 0; i < 50; ++i) {
        auto [code, out] = sh({find_program("squeue"), "-h"}, dir_);
        if (code != 0 || out.empty()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }
    for (const fs::path& pid_file : {d_pid_, ctld_pid_, munged_pid_}) {
      if (pid_file.empty()) continue;
      const pid_t pid = static_cast<pid_t>(std::atol(read_file(pid_file).c_str()));
      if (pid <= 1) continue;
      ::kill(pid, SIGTERM);
      for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (::kill(pid, 0) == 0) ::kill(pid, SIGKILL);
    }
    ::unsetenv("SLURM_CONF");
    started_ = false;
    munged_pid_.clear();
  }

  std::string task_state(const std::string& job_task) {
    auto [code, out] = sh({find_program("squeue"), "-h", "-r", "-t", "all", "-o", "%i|%T", "-j",
                           job_task.substr(0, job_task.find('_'))},
                          dir_);
    std::istringstream lines(out);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind(job_task + "|", 0) == 0) return line.substr(job_task.size() + 1);
    }
    return "";
  }

  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_, conf_, ctld_pid_, d_pid_, munged_pid_;
  std::string socket_;
  bool started_ = false;
};

bool wait_until(const std::function<bool()>& ok, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return ok();
}

bool finished(const fs::path& run_dir) {
  return read_file(run_dir / "events.jsonl").find("\"type\":\"finish\"") != std::string::npos;
}

void submit_kill_requeue(const TrainerChoice& t, int runs, double timeout_s) {
  std::vector<std::string> seeds;
  for (int i = 0; i < runs; ++i) seeds.push_back("seed-" + std::to_string(i));
  const fs::path root = scratch(t.real ? "sweep_slurm_real" : "sweep_slurm_fake");
  Cluster cluster(root / "slurm");
  fs::create_directories(cluster.dir());
  if (const std::string why = cluster.start(); !why.empty()) {
    cluster.stop();
    GTEST_SKIP() << "Slurm cannot start here: " << why;
  }
  const fs::path log = root / "log.txt";
  for (const auto& [k, v] : t.env) ::setenv(k.c_str(), v.c_str(), 1);  // sbatch passes them on

  auto plan = [&](const fs::path& dir) {
    std::vector<std::string> args{kBinary,
                                  "sweep",
                                  "plan",
                                  "--methods",
                                  "tqc",
                                  "--seeds",
                                  "0-" + std::to_string(runs - 1),
                                  "--out",
                                  dir.string()};
    for (const auto& s : t.sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    EXPECT_EQ(run(args, {}, log), 0) << read_file(log);
  };
  plan(root / "ref");
  plan(root / "sweep");
  ASSERT_EQ(
      run({kBinary, "sweep", "run", (root / "ref").string(), "--jobs", "2"}, {}, log, timeout_s), 0)
      << read_file(log);

  const fs::path out = root / "submit.txt";
  ASSERT_EQ(
      run({kBinary, "sweep", "submit", (root / "sweep").string(), "--time", "00:10:00"}, {}, out),
      0)
      << read_file(out);
  std::smatch m;
  const std::string submitted = read_file(out);
  ASSERT_TRUE(std::regex_search(submitted, m, std::regex("\njob ([0-9]+)\n"))) << submitted;
  const std::string job = m[1];
  const std::string script = read_file(root / "sweep/slurm/array-0.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-" + std::to_string(runs - 1) + "\n"), std::string::npos)
      << script;
  EXPECT_NE(script.find("#SBATCH --requeue\n"), std::string::npos);

  const fs::path run0 = root / "sweep/runs/tqc/seed-0";
  const std::string task0 = job + "_0";
  // SIGKILL task 0 once it has checkpointed an epoch and is still running.
  ASSERT_TRUE(wait_until(
      [&] { return epoch_rows(run0) >= 2 && cluster.task_state(task0) == "RUNNING"; }, timeout_s))
      << cluster.task_state(task0) << "\n"
      << read_file(root / "sweep/logs/tqc/seed-0.log");
  ASSERT_FALSE(finished(run0)) << "task 0 ended before the kill";
  const fs::path st = root / "status.txt";
  EXPECT_EQ(run({kBinary, "sweep", "status", (root / "sweep").string()}, {}, st), 0);
  EXPECT_NE(read_file(st).find("running  tqc/seed-0"), std::string::npos) << read_file(st);
  auto [kcode, kout] =
      sh({find_program("scancel"), "--signal=KILL", "--full", task0}, cluster.dir());
  ASSERT_EQ(kcode, 0) << kout;
  // Until Slurm has ended the task (COMPLETING still cleans up).
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string state = cluster.task_state(task0);
        return state != "RUNNING" && state != "COMPLETING" && state != "CONFIGURING";
      },
      30));
  const int epochs_at_kill = epoch_rows(run0);
  EXPECT_FALSE(finished(run0));
  EXPECT_EQ(run({kBinary, "sweep", "status", (root / "sweep").string()}, {}, st), 0);
  EXPECT_NE(read_file(st).find("failed   tqc/seed-0  slurm " + cluster.task_state(task0)),
            std::string::npos)
      << read_file(st);

  // Requeue it (as Slurm does after a preemption or a node failure) and let
  // it start at once rather than after the requeue delay.
  bool requeued = false;
  for (int i = 0; i < 20 && !requeued; ++i) {
    requeued = sh({find_program("scontrol"), "requeue", task0}, cluster.dir()).first == 0;
    if (!requeued) std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  ASSERT_TRUE(requeued);
  sh({find_program("scontrol"), "update", "JobId=" + task0, "StartTime=now"}, cluster.dir());

  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& s : seeds) {
          if (!finished(root / "sweep/runs/tqc" / s)) return false;
        }
        return true;
      },
      timeout_s))
      << read_file(root / "sweep/logs/tqc/seed-0.log");

  // The killed run resumed from its checkpoint: nothing before it was redone.
  const std::string events = read_file(run0 / "events.jsonl");
  std::smatch r;
  ASSERT_TRUE(std::regex_search(events, r, std::regex("\"type\":\"resume\",\"epoch\":([0-9]+)")))
      << events;
  const int resumed_at = std::stoi(r[1]);
  EXPECT_GE(resumed_at, 1);
  EXPECT_GE(resumed_at, epochs_at_kill - 1);  // a kill between the row and its checkpoint loses one
  EXPECT_EQ(count_of(events, "\"type\":\"start\""), 1);
  for (const auto& s : seeds) {
    SCOPED_TRACE(s);
    const std::string ev = read_file(root / "sweep/runs/tqc" / s / "events.jsonl");
    EXPECT_EQ(count_of(ev, "\"type\":\"finish\""), 1);
    EXPECT_EQ(read_file(root / "sweep/runs/tqc" / s / "epochs.csv"),
              read_file(root / "ref/runs/tqc" / s / "epochs.csv"));
  }
  EXPECT_EQ(run({kBinary, "sweep", "status", (root / "sweep").string()}, {}, st), 0);
  const std::string n = std::to_string(runs);
  EXPECT_NE(read_file(st).find(n + " runs: " + n + " done, 0 running, 0 pending, 0 failed"),
            std::string::npos)
      << read_file(st);
  EXPECT_EQ(run({kBinary, "sweep", "submit", (root / "sweep").string()}, {}, out), 0);
  EXPECT_NE(read_file(out).find("nothing to submit"), std::string::npos) << read_file(out);
  for (const auto& [k, v] : t.env) ::unsetenv(k.c_str());
  cluster.stop();
  fs::remove_all(root);
}

}  // namespace

TEST(SweepSlurmE2E, FakeTrainerTaskKilledAndRequeuedResumes) {
  // 30 epochs of 300 ms: after the second epoch the task runs about 8 s more, time enough
  // for the status check and the kill on a loaded machine (3 s was not).
  submit_kill_requeue(fake_trainer(kFake, 30, 300), 3, 120);
}

TEST(SweepSlurmE2E, RealTrainerTaskKilledAndRequeuedResumes) {
  std::string settings;
  if (!binary_trains(kBinary, settings)) {
    GTEST_SKIP() << "this build of fragaria cannot train (`fragaria train --list-settings` "
                    "failed: the trainer needs branches sim and rl); the fake_train test covers "
                    "the Slurm backend";
  }
  // Enough epochs that task 0 is still running when it is killed. Each wait allows 8 minutes:
  // on a loaded machine the reference sweep alone (4,000 steps) took 4.5.
  submit_kill_requeue(real_trainer(settings, 40, 50), 2, 480);
}
