// A stand-in for `fragaria train` with the same contract as far as a sweep can
// see (docs/run-directory.md, app/cmd_train.cpp): `train --config F --out D
// [--transfer-from RUN]` and `train --resume D`; config.toml, epochs.csv (one
// deterministic row per epoch, from the seed), events.jsonl (start, resume,
// transfer, checkpoint, stop, finish, error), checkpoint/checkpoint.bin at
// every epoch end; SIGTERM/SIGINT checkpoint and exit 130; exit 2 on bad
// input, 1 on a failure. It lets the sweep tests drive many short runs (and
// a real Slurm) in seconds, whatever branches the build has.
//   FAKE_TRAIN_EPOCH_MS   wall time of one epoch (default 100)
//   FAKE_TRAIN_FAIL_SEED  the run with this seed fails at the end of epoch 1
//   FAKE_TRAIN_CALLS      a file to which each call appends "start DIR" / "resume DIR"
#include <fcntl.h>
#include <signal.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
  }
  fs::rename(tmp, p);
}

void append(const fs::path& p, const std::string& line) {
  std::ofstream out(p, std::ios::binary | std::ios::app);
  out << line << "\n";
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The numbers of a run's epoch (1-based), from its seed.
std::uint64_t epoch_hash(std::int64_t seed, int epoch) {
  return mix(static_cast<std::uint64_t>(seed) * 1000003u + static_cast<std::uint64_t>(epoch));
}

struct Run {
  fs::path dir;
  std::int64_t seed = 0;
  int epochs = 111;
  std::int64_t steps_per_epoch = 1980;
  int epochs_done = 0;
};

void checkpoint(const Run& r) {
  fs::create_directories(r.dir / "checkpoint");
  append(r.dir / "events.jsonl",
         "{\"step\":" + std::to_string(r.epochs_done * r.steps_per_epoch) +
             ",\"type\":\"checkpoint\",\"epoch\":" + std::to_string(r.epochs_done) + "}");
  const auto size = [&](const char* f) { return std::to_string(fs::file_size(r.dir / f)); };
  write_atomic(r.dir / "checkpoint" / "checkpoint.bin",
               "seed " + std::to_string(r.seed) + "\nepochs " + std::to_string(r.epochs) +
                   "\nsteps_per_epoch " + std::to_string(r.steps_per_epoch) + "\nepochs_done " +
                   std::to_string(r.epochs_done) + "\nepochs_bytes " + size("epochs.csv") +
                   "\nevents_bytes " + size("events.jsonl") + "\n");
}

int usage(const char* why) {
  std::fprintf(stderr, "fragaria: %s\n", why);
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  std::string config, out, resume, transfer;
  if (argc < 2 || std::string(argv[1]) != "train") return usage("expected: train ...");
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--config")
      config = v;
    else if (k == "--out")
      out = v;
    else if (k == "--resume")
      resume = v;
    else if (k == "--transfer-from")
      transfer = v;
    else
      return usage(("unknown option " + k).c_str());
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);

  Run r;
  const char* calls = std::getenv("FAKE_TRAIN_CALLS");
  if (!resume.empty()) {
    r.dir = resume;
    std::istringstream ck(read_text(r.dir / "checkpoint" / "checkpoint.bin"));
    std::string key;
    std::uintmax_t epochs_bytes = 0, events_bytes = 0;
    if (!ck) return usage("no checkpoint");
    while (ck >> key) {
      if (key == "seed")
        ck >> r.seed;
      else if (key == "epochs")
        ck >> r.epochs;
      else if (key == "steps_per_epoch")
        ck >> r.steps_per_epoch;
      else if (key == "epochs_done")
        ck >> r.epochs_done;
      else if (key == "epochs_bytes")
        ck >> epochs_bytes;
      else if (key == "events_bytes")
        ck >> events_bytes;
    }
    fs::resize_file(r.dir / "epochs.csv", epochs_bytes);
    fs::resize_file(r.dir / "events.jsonl", events_bytes);
    append(r.dir / "events.jsonl",
           "{\"step\":" + std::to_string(r.epochs_done * r.steps_per_epoch) +
               ",\"type\":\"resume\",\"epoch\":" + std::to_string(r.epochs_done) + "}");
    if (calls) append(calls, "resume " + fs::absolute(r.dir).string());
  } else {
    if (config.empty() || out.empty()) return usage("--config and --out are required");
    toml::table t;
    try {
      t = toml::parse_file(config);
    } catch (const toml::parse_error& e) {
      return usage(("bad config " + config).c_str());
    }
    r.seed = t["train"]["seed"].value_or<std::int64_t>(0);
    r.epochs = t["train"]["epochs"].value_or(111);
    r.steps_per_epoch = t["train"]["steps_per_epoch"].value_or<std::int64_t>(1980);
    if (fs::exists(out)) return usage(("--out " + out + ": exists").c_str());
    if (!transfer.empty() &&
        read_text(fs::path(transfer) / "events.jsonl").find("\"type\":\"finish\"") ==
            std::string::npos) {
      return usage(("--transfer-from " + transfer + ": not a finished run").c_str());
    }
    r.dir = out;
    fs::create_directories(r.dir);
    write_atomic(r.dir / "config.toml", read_text(config));
    write_atomic(r.dir / "epochs.csv",
                 "epoch,success_count,reset_count,success_rate,reward,collision,timeout,"
                 "first_success,angle_error\n");
    append(r.dir / "events.jsonl",
           "{\"step\":0,\"type\":\"start\",\"seed\":" + std::to_string(r.seed) + "}");
    if (!transfer.empty()) {
      append(r.dir / "events.jsonl",
             "{\"step\":0,\"type\":\"transfer\",\"from\":\"" + transfer + "\"}");
    }
    if (calls) append(calls, "start " + fs::absolute(r.dir).string());
  }
  const char* ms_text = std::getenv("FAKE_TRAIN_EPOCH_MS");
  const int epoch_ms = ms_text ? std::atoi(ms_text) : 100;
  const char* fail_text = std::getenv("FAKE_TRAIN_FAIL_SEED");
  const std::int64_t fail_seed = fail_text ? std::atoll(fail_text) : -1;

  while (r.epochs_done < r.epochs) {
    for (int t = 0; t < epoch_ms; t += 5) {
      if (g_stop.load()) {
        checkpoint(r);
        append(r.dir / "events.jsonl",
               "{\"step\":" + std::to_string(r.epochs_done * r.steps_per_epoch) +
                   ",\"type\":\"stop\",\"message\":\"stopped on request\"}");
        std::printf("stopped; continue with: fragaria train --resume %s\n", r.dir.c_str());
        return 130;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ++r.epochs_done;
    const std::int64_t step = r.epochs_done * r.steps_per_epoch;
    if (r.seed == fail_seed && r.epochs_done == 1) {
      const std::string msg = "step " + std::to_string(step) +
                              ": the critic loss is nan; training stopped, the last good "
                              "checkpoint is kept";
      append(r.dir / "events.jsonl", "{\"step\":" + std::to_string(step) +
                                         ",\"type\":\"error\",\"message\":\"" + msg + "\"}");
      std::fprintf(stderr, "fragaria train: %s\n", msg.c_str());
      return 1;
    }
    const std::uint64_t h = epoch_hash(r.seed, r.epochs_done);
    const int resets = 1 + static_cast<int>(h % 20),
              successes = static_cast<int>((h >> 8) % (resets + 1));
    // collision and timeout are cumulative, as the trainer writes them.
    long long collisions = 0, timeouts = 0;
    for (int e = 1; e <= r.epochs_done; ++e) {
      collisions += static_cast<long long>((epoch_hash(r.seed, e) >> 20) % 50);
      timeouts += static_cast<long long>((epoch_hash(r.seed, e) >> 30) % 9);
    }
    char row[256];
    std::snprintf(row, sizeof row, "%lld,%d,%d,%.6f,%.3f,%lld,%lld,0,%.6f",
                  static_cast<long long>(step), successes, resets,
                  static_cast<double>(successes) / resets, static_cast<double>(h % 100000) / 7.0,
                  collisions, timeouts, static_cast<double>((h >> 40) % 1000) / 1000.0);
    append(r.dir / "epochs.csv", row);
    checkpoint(r);
  }
  append(r.dir / "events.jsonl",
         "{\"step\":" + std::to_string(r.epochs_done * r.steps_per_epoch) +
             ",\"type\":\"finish\",\"epochs\":" + std::to_string(r.epochs_done) + "}");
  std::printf("finished: run directory %s\n", r.dir.c_str());
  return 0;
}
