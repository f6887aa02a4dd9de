// actions.bin: records read back as written, a record cut short at the end left out, a
// damaged one an error naming the byte where it starts.
#include "rl/rundir/actions.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;

EpisodeActions record(std::int64_t episode, int steps) {
  EpisodeActions r;
  r.episode = episode;
  r.seed = 18446744073709551557ull;  // the largest 64-bit prime: no float or double holds it
  r.start_step = 40 * episode;
  r.action_size = 7;
  r.start_settings = {{"reward.delta1", "80.0"}};
  r.changes = {{3, "grasp.grasp_radius_m", "0.1"}};
  for (int i = 0; i < steps * 7; ++i) r.actions.push_back(0.001f * static_cast<float>(i) - 0.2f);
  return r;
}

class ActionsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = fs::temp_directory_path() / ("fragaria-actions-" + std::to_string(::getpid()));
    std::ofstream out(file_, std::ios::binary);
    out << kActionsMagic << encode_episode_actions(record(0, 5)) << encode_episode_actions(record(1, 9));
  }
  void TearDown() override { fs::remove(file_); }
  fs::path file_;
};

TEST_F(ActionsFile, RecordsReadBackAsWritten) {
  const auto all = read_episode_actions(file_);
  ASSERT_EQ(all.size(), 2u);
  const EpisodeActions want = record(1, 9);
  const auto found = find_episode_actions(file_, 1);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->seed, want.seed);
  EXPECT_EQ(found->start_step, 40);
  EXPECT_EQ(found->steps(), 9);
  EXPECT_EQ(found->actions, want.actions);  // float for float
  EXPECT_EQ(found->start_settings, want.start_settings);
  ASSERT_EQ(found->changes.size(), 1u);
  EXPECT_EQ(found->changes[0].episode_step, 3);
  EXPECT_EQ(found->changes[0].key, "grasp.grasp_radius_m");
  EXPECT_FALSE(find_episode_actions(file_, 2).has_value());
}

TEST_F(ActionsFile, ARecordCutShortAtTheEndIsLeftOut) {
  const auto size = fs::file_size(file_);
  fs::resize_file(file_, size - 5);  // the last record's checksum is incomplete
  EXPECT_EQ(read_episode_actions(file_).size(), 1u);
}

TEST_F(ActionsFile, ADamagedRecordNamesItsByte) {
  std::fstream f(file_, std::ios::in | std::ios::out | std::ios::binary);
  const std::size_t first = kActionsMagic.size() + encode_episode_actions(record(0, 5)).size();
  f.seekp(static_cast<std::streamoff>(first + 60));
  f.put('\x7f');
  f.close();
  try {
    read_episode_actions(file_);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("byte " + std::to_string(first) + ": damaged record"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(file_, std::ios::binary) << "FRAGBLOB";
  EXPECT_THROW(read_episode_actions(file_), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::rl
