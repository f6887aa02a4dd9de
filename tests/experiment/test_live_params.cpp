#include "rl/experiment/live_params.h"

#include "sim/input/input_error.h"
#include "rl/experiment/experiment_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / (name + std::to_string(::getpid()));
  std::ofstream(p) << text;
  return p;
}

TEST(Schedule, ParsesSortsAndSkipsComments) {
  const auto p = write_temp("sched", "# tuning\n300 gfwn.groups=8\n\n100 reward.delta1 = 80\n");
  const auto s = read_schedule(p);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].at_step, 100);
  EXPECT_EQ(s[0].key, "reward.delta1");
  EXPECT_EQ(s[0].value, "80");
  EXPECT_EQ(s[1].at_step, 300);
  EXPECT_EQ(s[1].key, "gfwn.groups");
  fs::remove(p);
}

TEST(Schedule, ErrorsNameFileAndLine) {
  auto message = [](const std::string& text) {
    const auto p = write_temp("bad", text);
    std::string m = "no error";
    try {
      read_schedule(p);
    } catch (const std::invalid_argument& e) {
      m = e.what();
    }
    fs::remove(p);
    return m;
  };
  EXPECT_NE(message("10 reward.delta1=1\nabc reward.delta1=2\n").find(":2: 'abc'"), std::string::npos);
  EXPECT_NE(message("0x10 reward.delta1=1\n").find(":1: '0x10': expected a step count"),
            std::string::npos);
  EXPECT_NE(message("10\n").find("expected STEP KEY=VALUE"), std::string::npos);
  EXPECT_THROW(read_schedule("/nonexistent/schedule.txt"), InputError);
  // Only a regular file is read: a device fails at once.
  try {
    read_schedule("/dev/zero");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/zero: not a regular file (a device, pipe or socket cannot be read as a "
              "schedule)");
  }
}

TEST(ParamQueue, DrainsInOrderAcrossThreads) {
  ParamQueue q;
  std::thread t([&] {
    for (int i = 0; i < 100; ++i) q.push({"reward.delta1", std::to_string(i), 0, "the TUI"});
  });
  t.join();
  const auto all = q.drain();
  ASSERT_EQ(all.size(), 100u);
  EXPECT_EQ(all[42].value, "42");
  EXPECT_TRUE(q.drain().empty());
}

// A schedule is checked in order, each line from the values the lines before it left,
// with the file and line in the message.
TEST(Schedule, CheckedInOrderAgainstTheRunsSettings) {
  ExperimentConfig config;  // drfw-tqc, 256 units
  const auto message = [&](const std::vector<ParamChange>& schedule) {
    try {
      check_schedule(config, schedule);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{"gfwn.groups", "8", 10, "s:1"}, {"reward.delta1", "80", 20, "s:2"}}),
            "accepted");
  EXPECT_EQ(message({{"gfwn.groups", "8", 10, "s:1"}, {"gfwn.groups", "32", 20, "s:2"}}).substr(0, 48),
            "s:2: gfwn.groups = 32: expected K dividing agent");
  config.agent.gfwn.norm_groups = 2;
  EXPECT_EQ(message({{"gfwn.groups", "32", 20, "s:2"}}), "accepted");  // 2 divides 256 / 32
  EXPECT_EQ(message({{"reward.delta1", "-5", 10, "s:3"}}),
            "s:3: reward.delta1 = -5.0: expected 0 to 10000");
  EXPECT_EQ(message({{"agent.hidden_units", "64", 10, "s:4"}})
                .find("s:4: agent.hidden_units = '64': cannot change while a run trains (these "
                      "can: train.threads, reward.delta1, "),
            0u);
  config.train.algo = "sac";
  EXPECT_EQ(message({{"dl2.lambda0", "0.01", 10, "s:5"}}),
            "s:5: dl2.lambda0 = '0.01': does not apply to sac (only when dl2.enabled = true)");
}

}  // namespace
}  // namespace fragaria::rl
