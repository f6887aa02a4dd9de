#include "rl/experiment/live_params.h"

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
  EXPECT_NE(message("10 train.epochs=3\n").find("cannot be changed"), std::string::npos);
  EXPECT_NE(message("10\n").find("expected STEP KEY=VALUE"), std::string::npos);
  EXPECT_THROW(read_schedule("/nonexistent/schedule.txt"), std::invalid_argument);
}

TEST(ParamQueue, DrainsInOrderAcrossThreads) {
  ParamQueue q;
  std::thread t([&] {
    for (int i = 0; i < 100; ++i) q.push({"reward.delta1", std::to_string(i), 0});
  });
  t.join();
  const auto all = q.drain();
  ASSERT_EQ(all.size(), 100u);
  EXPECT_EQ(all[42].value, "42");
  EXPECT_TRUE(q.drain().empty());
}

TEST(LiveKeys, OnlyTunableKeys) {
  EXPECT_TRUE(is_live_key("reward.delta3"));
  EXPECT_TRUE(is_live_key("gfwn.groups"));
  EXPECT_TRUE(is_live_key("dl2.horizon_steps"));
  EXPECT_TRUE(is_live_key("dl2.lambda0"));
  EXPECT_TRUE(is_live_key("agent.learning_rate"));
  EXPECT_FALSE(is_live_key("train.seed"));
  EXPECT_FALSE(is_live_key("tqc.quantiles"));
}

}  // namespace
}  // namespace fragaria::rl
