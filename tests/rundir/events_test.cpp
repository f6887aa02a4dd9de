// events.jsonl: the flat-object reader and the live changes a run's log records.
#include "rl/rundir/events.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;

class EventsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fragaria-events-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& text) {
    std::ofstream(dir_ / "events.jsonl", std::ios::binary) << text;
  }
  std::string error_of() {
    try {
      read_live_changes(dir_);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST(FlatJson, FieldsAsText) {
  std::map<std::string, std::string> f;
  ASSERT_TRUE(parse_flat_json(
      R"({"step":4000,"type":"param","key":"reward.delta1","value":80,"note":"a \"b\"\tc","ok":true})",
      f));
  EXPECT_EQ(f["step"], "4000");
  EXPECT_EQ(f["type"], "param");
  EXPECT_EQ(f["value"], "80");
  EXPECT_EQ(f["note"], "a \"b\"\tc");
  EXPECT_EQ(f["ok"], "true");
  f.clear();
  EXPECT_FALSE(parse_flat_json("step 4000", f));
  EXPECT_FALSE(parse_flat_json(R"({"step":4000,"type")", f));
}

TEST_F(EventsFile, NoLogNoChanges) {
  // The authors' seed folders have no events.jsonl.
  EXPECT_TRUE(read_live_changes(dir_).empty());
}

TEST_F(EventsFile, TheParamLinesInOrder) {
  write(R"({"step":0,"type":"start","algo":"drfw-tqc"}
{"step":3960,"type":"checkpoint","epoch":2}
{"step":4000,"type":"param","key":"reward.delta1","value":80,"previous":100,"source":"tui"}
{"step":4000,"type":"error","key":"tqc.lr","value":"-1","message":"no"}
{"step":5940,"type":"param","key":"agent.entropy","value":"auto","previous":"-4","source":"schedule"}
)");
  const auto changes = read_live_changes(dir_);
  ASSERT_EQ(changes.size(), 2u);  // a refused change ("error") is not a change
  EXPECT_EQ(changes[0].step, 4000);
  EXPECT_EQ(changes[0].key, "reward.delta1");
  EXPECT_EQ(changes[0].value, "80");
  EXPECT_EQ(changes[0].previous, "100");
  EXPECT_EQ(changes[0].source, "tui");
  EXPECT_EQ(changes[1].step, 5940);
  EXPECT_EQ(changes[1].value, "auto");
  EXPECT_EQ(changes[1].source, "schedule");
}

TEST_F(EventsFile, AResumeForgetsWhatCameAfterItsCheckpoint) {
  // Changed at 4000 and 6000, stopped at 6500, resumed from the checkpoint at 5940: the
  // run as it is now had the first change only, then a new one at 7000.
  write(R"({"step":4000,"type":"param","key":"reward.delta1","value":80}
{"step":6000,"type":"param","key":"reward.delta2","value":5}
{"step":6500,"type":"stop"}
{"step":5940,"type":"resume","epoch":3}
{"step":7000,"type":"param","key":"reward.delta2","value":6}
)");
  const auto changes = read_live_changes(dir_);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].step, 4000);
  EXPECT_EQ(changes[1].step, 7000);
  EXPECT_EQ(changes[1].value, "6");
}

TEST_F(EventsFile, ALineBeingWrittenIsLeftOut) {
  write(
      "{\"step\":4000,\"type\":\"param\",\"key\":\"reward.delta1\",\"value\":80}\n"
      "{\"step\":5000,\"type\":\"param\",\"key\":\"rew");
  const auto changes = read_live_changes(dir_);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].step, 4000);
}

TEST_F(EventsFile, BadLinesNameFileAndLine) {
  const std::string file = (dir_ / "events.jsonl").string();
  write("{\"step\":0,\"type\":\"start\"}\n\nnot json\n");
  EXPECT_EQ(error_of(), file + ":3: not a flat JSON object: not json");
  write("{\"step\":-5,\"type\":\"param\",\"key\":\"a\",\"value\":1}\n");
  EXPECT_EQ(error_of(), file + ":1: expected a whole \"step\" >= 0, not -5");
  write("{\"type\":\"param\",\"key\":\"a\",\"value\":1}\n");
  EXPECT_EQ(error_of(), file + ":1: expected a whole \"step\" >= 0");
  write("{\"step\":10}\n");
  EXPECT_EQ(error_of(), file + ":1: no \"type\"");
  write("{\"step\":0,\"type\":\"start\"}\n{\"step\":10,\"type\":\"param\",\"value\":1}\n");
  EXPECT_EQ(error_of(), file + ":2: a \"param\" line without \"key\"");
}

}  // namespace
}  // namespace fragaria::rl
