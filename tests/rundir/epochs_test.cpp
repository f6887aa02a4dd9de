// epochs.csv and the authors' epoch_stats.csv: the row writer and the one reader.
#include "rl/rundir/epochs.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;

class EpochsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fragaria-epochs-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  std::string error_of(const fs::path& file, EpochsReading reading = EpochsReading::kFinished) {
    try {
      read_epochs(file, reading);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(EpochsFile, WrittenRowsReadBack) {
  EpochRow a;
  a.epoch = 1980;
  a.success_count = 3;
  a.reset_count = 7;
  a.success_rate = 3.0 / 7.0;
  a.reward = -1234.5;
  a.collision = 12;
  a.timeout = 2;
  a.first_success = 611;
  a.angle_error = 0.1875;
  EXPECT_EQ(format_epoch_row(a), "1980,3,7,0.42857142857142855,-1234.5,12,2,611,0.1875");
  const auto file = write("epochs.csv", std::string(kEpochsHeader) + "\n" + format_epoch_row(a) + "\n");
  const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
  ASSERT_EQ(log.rows.size(), 1u);
  EXPECT_EQ(log.rows[0].epoch, 1980);
  EXPECT_EQ(log.rows[0].success_rate, 3.0 / 7.0);  // shortest text reads back exactly
  EXPECT_EQ(log.rows[0].reward, -1234.5);
  EXPECT_EQ(log.rows[0].first_success, 611);
  EXPECT_EQ(find_epochs_file(dir_), file);
}

TEST_F(EpochsFile, TheAuthorsSpellingsInTheirOrder) {
  // Columns by name, whatever their order; collsion and outtime are collision and timeout.
  const auto file = write("epoch_stats.csv",
                          "epoch,success_count,reset_count,success_rate,reward,collsion,outtime,"
                          "first_success,angle_error\r\n"
                          "1980,2,7,0.2857142857,-5120.25,31,4,0,0.3\r\n"
                          "3960.0,8,8,1.0,812.5,40,5,2301,0.25\r\n");
  EXPECT_EQ(find_epochs_file(dir_), file);
  const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].collision, 31);
  EXPECT_EQ(log.rows[0].timeout, 4);
  EXPECT_EQ(log.rows[1].epoch, 3960);  // a whole number written as a float
  EXPECT_EQ(log.rows[1].first_success, 2301);
  EXPECT_EQ(epoch_value(log.rows[1], "outtime"), 5.0);
  EXPECT_EQ(epoch_value(log.rows[1], "collision"), 40.0);
  EXPECT_THROW(epoch_value(log.rows[1], "steps"), std::invalid_argument);
}

TEST_F(EpochsFile, ARowBeingWrittenIsLeftOutWhenLiveOnly) {
  const auto file = write("epochs.csv", std::string(kEpochsHeader) +
                                            "\n1980,1,4,0.25,10,0,0,0,0\n3960,1,4,0.2");
  EXPECT_EQ(read_epochs(file, EpochsReading::kLive).rows.size(), 1u);
  EXPECT_EQ(error_of(file), file.string() + ":3: 4 cells, the header has 9");
}

TEST_F(EpochsFile, BadCellsNameFileLineAndColumn) {
  const std::string header = std::string(kEpochsHeader) + "\n";
  auto file = write("epochs.csv", header + "1980,1,4,0.25,nan,0,0,0,0\n");
  EXPECT_EQ(error_of(file), file.string() + ":2: column 'reward': 'nan' is not finite");
  file = write("epochs.csv", header + "1980,1,4,0.25,1,0,0.5,0,0\n");
  EXPECT_EQ(error_of(file), file.string() + ":2: column 'timeout': '0.5' is not a whole number");
  file = write("epochs.csv", header + "1980,1,4,,1,0,0,0,0\n");
  EXPECT_EQ(error_of(file), file.string() + ":2: column 'success_rate': empty cell");
  file = write("epochs.csv", "epoch,success_count,reset_count,success_rate,reward,timeout,"
                             "first_success,angle_error\n");
  EXPECT_EQ(error_of(file), file.string() + ":1: missing column 'collision' (or 'collsion')");
  file = write("epochs.csv", "");
  EXPECT_EQ(error_of(file), file.string() + ": empty file, no header");
  EXPECT_NE(error_of(dir_ / "missing.csv").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace fragaria::rl
