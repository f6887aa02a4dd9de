// Every way a user names a scene, config or schedule reads it only when it is a regular file
// of at most 8 MiB (sim/input/text_file.h): a device (/dev/zero, which used to be read until
// memory ran out), a folder and an oversize file are each refused with exit code 2 and a
// message naming the file and what it is not, and nothing is written. The TUI's ways in run
// in a pseudo-terminal (script(1)), since the TUI refuses to start without one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kBinary = FRAGARIA_BINARY;

struct Result {
  int code = -1;
  std::string out;
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The command, its output (stdout and stderr) and exit code; killed after 60 s (a file read
// until memory runs out shows as exit code 124 instead of a hang).
Result run(const std::string& args, bool terminal = false) {
  const std::string command = "timeout 60 " + kBinary + " " + args;
  const std::string line =
      terminal ? "timeout 60 script -qec " + quoted(command) + " /dev/null </dev/null 2>&1"
               : command + " </dev/null 2>&1";
  Result r;
  FILE* pipe = popen(line.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (const std::size_t n = fread(buf, 1, sizeof buf, pipe)) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

struct BadFile {
  fs::path path;
  std::string reason;  // after "PATH: ", with KIND for the file's kind
};

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fragaria-input-files-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a-folder.toml");
    // One byte over the limit; sparse, so it costs no disk.
    const fs::path big = dir_ / "big.toml";
    std::ofstream(big) << "# big\n";
    fs::resize_file(big, (8u << 20) + 1);
    bad_ = {{"/dev/zero", "not a regular file (a device, pipe or socket cannot be read as a KIND)"},
            {dir_ / "a-folder.toml", "is a folder, not a KIND"},
            {big, "larger than 8 MiB, the limit for a KIND"}};
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `args` with FILE replaced by each bad file: exit 2, the message, no run directory.
  void expect_refused(const std::string& args, const std::string& kind, bool terminal = false) {
    for (const BadFile& f : bad_) {
      std::string a = args;
      a.replace(a.find("FILE"), 4, f.path.string());
      const Result r = run(a, terminal);
      std::string reason = f.reason;
      reason.replace(reason.find("KIND"), 4, kind);
      EXPECT_EQ(r.code, 2) << a << "\n" << r.out;
      EXPECT_NE(r.out.find(f.path.string() + ": " + reason), std::string::npos) << a << "\n"
                                                                                << r.out;
      EXPECT_FALSE(fs::exists(out())) << a;
    }
  }
  std::string out() const { return (dir_ / "run").string(); }

  fs::path dir_;
  std::vector<BadFile> bad_;
};

TEST_F(InputFiles, SceneCheck) { expect_refused("scene check FILE", "scene file"); }

TEST_F(InputFiles, TrainScene) {
  expect_refused("train --scene FILE --out " + out(), "scene file");
}

TEST_F(InputFiles, TrainConfig) {
  expect_refused("train --config FILE --out " + out(), "config file");
}

TEST_F(InputFiles, TrainSchedule) {
  expect_refused("train --schedule FILE --out " + out(), "schedule");
}

TEST_F(InputFiles, RolloutScene) {
  // CLI11 refuses a folder itself (its own message); the other two reach the reader.
  bad_.erase(bad_.begin() + 1);
  expect_refused("rollout --scene FILE --episodes 1", "scene file");
}

TEST_F(InputFiles, RenderMarkProblems) {
  expect_refused("render --scene FILE --mark-problems --out " + (dir_ / "x.png").string(),
                 "scene file");
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(InputFiles, TuiScene) {
  expect_refused("tui --scene FILE --run " + out(), "scene file", true);
}

TEST_F(InputFiles, TuiConfig) {
  expect_refused("tui --config FILE --run " + out(), "config file", true);
}

TEST_F(InputFiles, SceneEdit) { expect_refused("scene edit FILE", "scene file", true); }

}  // namespace
