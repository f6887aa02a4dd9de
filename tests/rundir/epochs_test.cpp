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
  const auto file =
      write("epochs.csv", std::string(kEpochsHeader) + "\n" + format_epoch_row(a) + "\n");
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
  const auto file =
      write("epochs.csv", std::string(kEpochsHeader) + "\n1980,1,4,0.25,10,0,0,0,0\n3960,1,4,0.2");
  EXPECT_EQ(read_epochs(file, EpochsReading::kLive).rows.size(), 1u);
  EXPECT_EQ(error_of(file), file.string() +
                                ":3: the last row has no line end: a row still being written "
                                "(is the run finished?)");
  // A whole last row without its newline is still unfinished for a report.
  const auto whole = write("whole.csv", std::string(kEpochsHeader) + "\n1980,1,4,0.25,10,0,0,0,0");
  EXPECT_EQ(read_epochs(whole, EpochsReading::kLive).rows.size(), 0u);
  EXPECT_NE(error_of(whole).find("whole.csv:2: the last row has no line end"), std::string::npos);
}

// Rows of the authors' format, `epochs` of them every 1980 steps.
std::string authors_rows(int epochs) {
  std::string text =
      "epoch,success_count,reset_count,success_rate,reward,collsion,outtime,first_success,"
      "angle_error\n";
  for (int e = 1; e <= epochs; ++e) {
    text += std::to_string(1980 * e) + ",5,8,0.625,1200.5," + std::to_string(3 * e) + "," +
            std::to_string(e) + ",611,0.2\n";
  }
  return text;
}

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::string out;
  int n = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const auto end = text.find('\n', at);
    ++n;
    out += (n == line ? with : text.substr(at, end - at)) + "\n";
    at = end + 1;
  }
  return out;
}

TEST_F(EpochsFile, RatesAboveOneAreTheAuthorsAndNotedOnce) {
  std::string text = authors_rows(12);
  text = replace_line(text, 4, "5940,128,127,1.007874016,1200.5,9,3,611,0.2");
  text = replace_line(text, 9, "15840,33,32,1.03125,1200.5,24,8,611,0.2");
  const auto file = write("epoch_stats.csv", text);
  const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
  ASSERT_EQ(log.rows.size(), 12u);
  EXPECT_EQ(log.rows[2].success_rate, 1.007874016);
  EXPECT_EQ(log.steps_per_epoch, 1980);
  ASSERT_EQ(log.notes.size(), 1u);
  EXPECT_EQ(log.notes[0], file.string() +
                              ": success_rate above 1 in 2 of 12 rows (largest 1.03125), read as "
                              "written: the authors' logs count an episode that ends after an "
                              "epoch boundary in the next epoch");
  // Above the sane bound, or negative: refused.
  const auto high = write("high.csv", replace_line(text, 6, "9900,3,2,1.5000001,1.5,15,5,611,0.2"));
  EXPECT_EQ(error_of(high), high.string() +
                                ":6: column 'success_rate': 1.5000001: expected a rate in [0, "
                                "1.5] (above 1 only as the authors' logs count it)");
  const auto edge = write("edge.csv", replace_line(text, 6, "9900,3,2,1.5,1.5,15,5,611,0.2"));
  EXPECT_EQ(read_epochs(edge, EpochsReading::kFinished).notes.size(), 1u);
}

TEST_F(EpochsFile, EveryBadRowIsListedUpToALimit) {
  std::string text = authors_rows(12);
  text = replace_line(text, 3, "3960,5,8,-0.01,1200.5,6,2,611,0.2");
  text = replace_line(text, 5, "7920,5,8,0.625,nan,12,4,611,0.2");
  text = replace_line(text, 7, "11880,5,8,0.625,1200.5,18,6,611,-0.1");
  text = replace_line(text, 8, "13860,5,8,0.625,1200.5,21,7,6l1,0.2");
  const auto file = write("epoch_stats.csv", text);
  const std::string f = file.string();
  EXPECT_EQ(error_of(file),
            f +
                ": 4 problems, the file is refused:\n"
                "  " +
                f +
                ":3: column 'success_rate': -0.01: expected a rate in [0, 1.5] (above 1 "
                "only as the authors' logs count it)\n"
                "  " +
                f +
                ":5: column 'reward': 'nan' is not finite\n"
                "  " +
                f +
                ":7: column 'angle_error': -0.1: expected an angle >= 0 (rad)\n"
                "  " +
                f + ":8: column 'first_success': '6l1' is not a number");
  // Past the limit, the rest is counted.
  std::string many = authors_rows(30);
  for (int line = 2; line <= 31; ++line)
    many = replace_line(many, line, std::to_string(1980 * (line - 1)) + ",5,8,0.625,x,1,1,0,0");
  const std::string message = error_of(write("many.csv", many));
  EXPECT_NE(message.find("many.csv: 30 problems, the file is refused:"), std::string::npos);
  EXPECT_NE(message.find("many.csv:21: column 'reward': 'x' is not a number\n  ... and 10 more"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find("many.csv:22:"), std::string::npos);
}

TEST_F(EpochsFile, AMissingOrDuplicatedEpochRowIsRefused) {
  const std::string text = authors_rows(12);
  // Line 6 (epoch 9900) left out.
  std::string missing = replace_line(text, 6, "DROP");
  missing.erase(missing.find("DROP\n"), 5);
  auto file = write("missing.csv", missing);
  EXPECT_EQ(error_of(file), file.string() +
                                ":6: column 'epoch': 11880: 1 epoch row missing after 7920 "
                                "(epoch rows every 1980 steps)");
  // Line 4 again after itself.
  std::string twice = replace_line(text, 4,
                                   "5940,5,8,0.625,1200.5,9,3,611,0.2\n"
                                   "5940,5,8,0.625,1200.5,9,3,611,0.2");
  file = write("twice.csv", twice);
  EXPECT_EQ(error_of(file), file.string() +
                                ":5: column 'epoch': 5940: the same epoch as line 4, a "
                                "duplicated epoch row");
  // The first two rows missing; an epoch off the step.
  std::string late = text;
  late.erase(late.find("1980,"), late.find("5940,") - late.find("1980,"));
  file = write("late.csv", late);
  EXPECT_EQ(error_of(file), file.string() +
                                ":2: column 'epoch': 5940: 2 epoch rows missing at the start "
                                "(epoch rows every 1980 steps)");
  file = write("off.csv", replace_line(text, 5, "8000,5,8,0.625,1200.5,12,4,611,0.2"));
  EXPECT_EQ(error_of(file), file.string() + ": 2 problems, the file is refused:\n  " +
                                file.string() +
                                ":5: column 'epoch': 8000: expected 7920 (epoch rows every "
                                "1980 steps)\n  " +
                                file.string() +
                                ":6: column 'epoch': 9900: expected 9980 (epoch rows every "
                                "1980 steps)");
}

TEST_F(EpochsFile, BlankLinesHeadersAndColumnsThatShiftTheEpochs) {
  const std::string text = authors_rows(12);
  // Mid-file blank: refused; blank lines after the last row: an ending.
  std::string blank = text;
  blank.insert(blank.find("13860,"), "\n");
  auto file = write("blank.csv", blank + "\n\n");
  EXPECT_EQ(error_of(file), file.string() +
                                ":8: a blank line before the last row (a file cut or joined: the "
                                "last epochs would shift)");
  EXPECT_EQ(read_epochs(write("end.csv", text + "\n\n"), EpochsReading::kFinished).rows.size(),
            12u);
  file = write("lead.csv", "\n" + text);
  EXPECT_EQ(error_of(file), file.string() + ":1: a blank line where the header belongs");

  const std::string header = text.substr(0, text.find('\n'));
  std::string again = text;
  again.insert(again.find("11880,"), header + "\n");
  file = write("again.csv", again);
  EXPECT_NE(error_of(file).find("again.csv:7: the header again (two logs joined in one file?)"),
            std::string::npos)
      << error_of(file);
  std::string changed = text;
  changed.insert(changed.find("11880,"),
                 "epoch,success_count,reset_count,success_rate,reward,collision,timeout,"
                 "first_success,angle_error\n");
  file = write("changed.csv", changed);
  EXPECT_NE(error_of(file).find("changed.csv:7: the header changes in the middle of the file "
                                "(column 6: 'collsion' on line 1, 'collision' here)"),
            std::string::npos)
      << error_of(file);

  file =
      write("dup.csv", replace_line(text, 1,
                                    "epoch,success_count,reset_count,success_rate,reward,collsion,"
                                    "outtime,first_success,reward,angle_error"));
  EXPECT_EQ(error_of(file), file.string() + ":1: column 'reward' twice (columns 5 and 9)");
  file =
      write("both.csv", replace_line(text, 1,
                                     "epoch,success_count,reset_count,success_rate,reward,collsion,"
                                     "outtime,first_success,angle_error,collision"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: columns 'collision' and 'collsion' are the same column, "
                                "given twice");
}

TEST_F(EpochsFile, BadCellsNameFileLineAndColumn) {
  const std::string header = std::string(kEpochsHeader) + "\n";
  auto file = write("epochs.csv", header + "1980,1,4,0.25,nan,0,0,0,0\n");
  EXPECT_EQ(error_of(file), file.string() + ":2: column 'reward': 'nan' is not finite");
  file = write("epochs.csv", header + "1980,1,4,0.25,1,0,0.5,0,0\n");
  EXPECT_EQ(error_of(file),
            file.string() + ":2: column 'timeout': 0.5: expected a whole number >= 0");
  file = write("epochs.csv", header + "1980,-1,4,0.25,1,0,0,0,0\n");
  EXPECT_EQ(error_of(file),
            file.string() + ":2: column 'success_count': -1: expected a whole number >= 0");
  file = write("epochs.csv", header + "1980,1,4,,1,0,0,0,0\n");
  EXPECT_EQ(error_of(file), file.string() + ":2: column 'success_rate': empty cell");
  file = write("epochs.csv", header + "1980,1,4,0.25,1,0,0,0\n");
  EXPECT_EQ(error_of(file), file.string() + ":2: 8 cells, the header has 9");
  file = write("epochs.csv",
               "epoch,success_count,reset_count,success_rate,reward,timeout,"
               "first_success,angle_error\n");
  EXPECT_EQ(error_of(file), file.string() + ":1: missing column 'collision' (or 'collsion')");
  file = write("epochs.csv", "");
  EXPECT_EQ(error_of(file), file.string() + ": empty file, no header");
  EXPECT_NE(error_of(dir_ / "missing.csv").find("cannot open"), std::string::npos);
}

TEST_F(EpochsFile, RunsOfAFolder) {
  fs::create_directories(dir_ / "TQC" / "seed_2");
  fs::create_directories(dir_ / "TQC" / "seed_1");
  fs::create_directories(dir_ / "TQC" / "notes");
  std::ofstream(dir_ / "TQC" / "seed_2" / "epoch_stats.csv") << authors_rows(1);
  std::ofstream(dir_ / "TQC" / "seed_1" / "epochs.csv") << authors_rows(1);
  const auto runs = find_runs(dir_ / "TQC");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0], dir_ / "TQC" / "seed_1");
  EXPECT_EQ(find_runs(dir_ / "TQC" / "seed_2"), std::vector<fs::path>{dir_ / "TQC" / "seed_2"});
  EXPECT_THROW(find_runs(dir_ / "TQC" / "notes"), std::invalid_argument);
  EXPECT_THROW(find_runs(dir_ / "nowhere"), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::rl
