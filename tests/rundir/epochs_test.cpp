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
  // Our trainer ends every row it writes: epochs.csv's last row without its line end is a
  // row still being written (or torn by a killed trainer), whole or not.
  const auto file =
      write("epochs.csv", std::string(kEpochsHeader) + "\n1980,1,4,0.25,10,0,0,0,0\n3960,1,4,0.2");
  EXPECT_EQ(read_epochs(file, EpochsReading::kLive).rows.size(), 1u);
  EXPECT_EQ(error_of(file), file.string() +
                                ":3: the last row has no line end: a row still being written "
                                "(is the run finished?)");
  fs::create_directories(dir_ / "ours");
  const auto whole =
      write("ours/epochs.csv", std::string(kEpochsHeader) + "\n1980,1,4,0.25,10,0,0,0,0");
  EXPECT_EQ(read_epochs(whole, EpochsReading::kLive).rows.size(), 0u);
  EXPECT_EQ(error_of(whole), whole.string() +
                                 ":2: the last row has no line end: a row still being written "
                                 "(is the run finished?)");
}

TEST_F(EpochsFile, AnotherFilesLastRowWithoutItsLineEndIsReadWhenWhole) {
  // The authors' epoch_stats.csv, or a CSV given by name: an editor or a script may leave
  // the last line end out. A row with all its cells, each a number, is read, with a note.
  const std::string rows =
      "epoch,success_count,reset_count,success_rate,reward,collsion,outtime,"
      "first_success,angle_error\r\n"
      "1980,2,7,0.2857142857,-5120.25,31,4,0,0.3\r\n"
      "3960,8,8,1.0,812.5,40,5,2301,0.25";
  for (const char* name : {"epoch_stats.csv", "given.csv"}) {
    SCOPED_TRACE(name);
    const auto file = write(name, rows);
    const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
    ASSERT_EQ(log.rows.size(), 2u);
    EXPECT_EQ(log.rows[1].epoch, 3960);
    EXPECT_EQ(log.rows[1].angle_error, 0.25);
    ASSERT_EQ(log.notes.size(), 1u);
    EXPECT_EQ(log.notes[0], file.string() +
                                ":3: the last row has no line end, read as it is (all its cells "
                                "are there and each is a number)");
    // Live, it is still left for the next reading.
    const EpochsLog live = read_epochs(file, EpochsReading::kLive);
    EXPECT_EQ(live.rows.size(), 1u);
    EXPECT_TRUE(live.notes.empty());
  }
  // Cut short (to "3960,8,8,1.0,812.5"), or a cell that is not a number: refused.
  auto file = write("epoch_stats.csv", rows.substr(0, rows.size() - 15));
  EXPECT_EQ(error_of(file), file.string() +
                                ":3: the last row has no line end and 5 cells, the header has 9: "
                                "a row cut short (is the run finished?)");
  file = write("epoch_stats.csv", rows.substr(0, rows.size() - 4) + "0.2x");
  EXPECT_EQ(error_of(file), file.string() + ":3: column 'angle_error': '0.2x' is not a number");
}

TEST_F(EpochsFile, QuotedCellsAsRfc4180WritesThem) {
  // Quoted names and numbers, and a column of text whose cells hold commas and doubled
  // quotes (a spreadsheet's or pandas' export).
  const auto file = write("epoch_stats.csv",
                          "\"epoch\",\"success_count\",\"reset_count\",\"success_rate\",\"reward\","
                          "\"collsion\",\"outtime\",\"first_success\",\"angle_error\",\"comment\"\n"
                          "\"1980\",\"2\",\"7\",\"0.2857142857\",\"-5120.25\",\"31\",\"4\",\"0\","
                          "\"0.3\",\"slow, then \"\"fast\"\"\"\n"
                          "3960, \"8\" ,8,1.0,812.5,40,5,2301,0.25,\"a, b, c\"\n");
  const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0].epoch, 1980);
  EXPECT_EQ(log.rows[0].reward, -5120.25);
  EXPECT_EQ(log.rows[0].collision, 31);
  EXPECT_EQ(log.rows[1].success_count, 8);
  EXPECT_EQ(log.rows[1].first_success, 2301);
  EXPECT_TRUE(log.notes.empty());
}

TEST_F(EpochsFile, QuotesThatCannotBeReadAreOneProblem) {
  // Six rows with a comment column; the damage is in one row's comment or reward.
  std::string text = replace_line(authors_rows(6), 1,
                                  "epoch,success_count,reset_count,success_rate,reward,collsion,"
                                  "outtime,first_success,angle_error,comment");
  for (int line = 2; line <= 7; ++line) {
    const int e = line - 1;
    text = replace_line(text, line,
                        std::to_string(1980 * e) + ",5,8,0.625,1200.5," + std::to_string(3 * e) +
                            "," + std::to_string(e) + ",611,0.2,ok");
  }
  // A line break inside a quoted cell: lines 3 and 4 are one record, refused once, and the
  // rows after it are in sequence.
  std::string across = replace_line(text, 3, "3960,5,8,0.625,1200.5,6,2,611,0.2,\"two");
  across = replace_line(across, 4, "lines\"");
  auto file = write("epoch_stats.csv", across);
  EXPECT_EQ(error_of(file), file.string() +
                                ":3: column 'comment': a quoted cell runs on to line 4 (a line "
                                "break inside a cell is not read)");
  file =
      write("epoch_stats.csv", replace_line(text, 5, "7920,5,8,0.625,1200.5,12,4,611,0.2,\"open"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":5: column 'comment': a quote opened here is never closed (it "
                                "runs to the end of the file)");
  file =
      write("epoch_stats.csv", replace_line(text, 4, "5940,5,8,0.625,\"1200\".5,9,3,611,0.2,ok"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":4: column 'reward': text after the closing quote (a quote "
                                "inside a cell is written \"\")");
  file = write("epoch_stats.csv", replace_line(text, 1, "epoch,\"success_count"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: column 2: a quote opened here is never closed (it runs to "
                                "the end of the file)");
}

TEST_F(EpochsFile, AByteOrderMarkIsNotPartOfTheHeader) {
  const auto file = write("epoch_stats.csv", "\xEF\xBB\xBF" + authors_rows(3));
  const EpochsLog log = read_epochs(file, EpochsReading::kFinished);
  ASSERT_EQ(log.rows.size(), 3u);
  EXPECT_EQ(log.rows[2].epoch, 5940);
}

TEST_F(EpochsFile, OtherSeparatorsAndOldMacLineEndsAreOneProblem) {
  const auto with = [](std::string text, char from, const std::string& to) {
    std::string out;
    for (const char c : text) out += c == from ? to : std::string(1, c);
    return out;
  };
  auto file = write("epoch_stats.csv", with(authors_rows(12), ',', ";"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: the header line has one column; the file seems separated "
                                "by ';' (an epochs file is comma-separated)");
  // Quoted names too (a spreadsheet's export).
  file = write("epoch_stats.csv", "\"epoch\";\"success_count\";\"reset_count\"\n1980;1;4\n");
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: the header line has one column; the file seems separated "
                                "by ';' (an epochs file is comma-separated)");
  file = write("epoch_stats.csv", with(authors_rows(12), ',', "\t"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: the header line has one column; the file seems separated "
                                "by tabs (an epochs file is comma-separated)");
  file = write("epoch_stats.csv", "epoch\n1980\n3960\n");
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: the header line has one column, 'epoch' (an epochs file has "
                                "9, comma-separated: epoch,success_count,reset_count,"
                                "success_rate,reward,collision,timeout,first_success,"
                                "angle_error)");
  file = write("epoch_stats.csv", with(authors_rows(12), '\n', "\r"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":1: lines end in CR only (old Mac line ends), so the file reads "
                                "as one line: write it with LF or CRLF line ends");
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
}

TEST_F(EpochsFile, OneWrongEpochNamesItsOwnLineOnly) {
  // Each row is judged against the sequence 1980, 3960, ...: the row after a wrong epoch
  // is in it again and not named.
  const std::string text = authors_rows(12);
  auto file = write("off.csv", replace_line(text, 5, "8000,5,8,0.625,1200.5,12,4,611,0.2"));
  EXPECT_EQ(
      error_of(file),
      file.string() + ":5: column 'epoch': 8000: expected 7920 (epoch rows every 1980 steps)");
  // In step but far ahead, or the epoch before again: the next row goes on from line 4.
  file = write("ahead.csv", replace_line(text, 5, "17820,5,8,0.625,1200.5,12,4,611,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":5: column 'epoch': 17820: expected 7920 (epoch rows every "
                                "1980 steps)");
  file = write("again.csv", replace_line(text, 5, "5940,5,8,0.625,1200.5,12,4,611,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":5: column 'epoch': 5940: expected 7920 (epoch rows every "
                                "1980 steps)");
  // An epoch that is not a number, a row short of a cell or with one too many: that row's
  // problem only, not an epoch row missing after it.
  file = write("text.csv", replace_line(text, 5, "79z0,5,8,0.625,1200.5,12,4,611,0.2"));
  EXPECT_EQ(error_of(file), file.string() + ":5: column 'epoch': '79z0' is not a number");
  file = write("short.csv", replace_line(text, 5, "7920,5,8,0.625,1200.5,12,4,611"));
  EXPECT_EQ(error_of(file), file.string() + ":5: 8 cells, the header has 9");
  file = write("long.csv", replace_line(text, 5, "7920,5,8,0.625,1200.5,12,4,611,0.2,0.2"));
  EXPECT_EQ(error_of(file), file.string() + ":5: 10 cells, the header has 9");
  // Two logs joined without the second header: named once, where the second begins (not
  // again for its counts, which start over).
  std::string joined = authors_rows(6);
  joined += authors_rows(6).substr(joined.find('\n') + 1);
  file = write("joined.csv", joined);
  EXPECT_EQ(error_of(file), file.string() +
                                ":8: column 'epoch': 1980: expected 13860 (epoch rows every "
                                "1980 steps)");
}

TEST_F(EpochsFile, CumulativeColumnsNeverFall) {
  // authors_rows: collsion 3 e, outtime e, first_success 611 from the first row.
  const std::string text = authors_rows(12);
  auto file = write("fall.csv", replace_line(text, 6, "9900,5,8,0.625,1200.5,15,1,611,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":6: column 'outtime': 1 after 4 on line 5: a cumulative count "
                                "cannot fall");
  // Too high once: the row after it is named, with both values.
  file = write("spike.csv", replace_line(text, 6, "9900,5,8,0.625,1200.5,999,5,611,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":7: column 'collsion': 18 after 999 on line 6: a cumulative "
                                "count cannot fall");
  // The same count again (an epoch without a collision) is not a fall.
  EXPECT_EQ(
      read_epochs(write("same.csv", replace_line(text, 6, "9900,5,8,0.625,1200.5,12,4,611,0.2")),
                  EpochsReading::kFinished)
          .rows[4]
          .collision,
      12);
  // Our names are checked the same way.
  file = write("epochs.csv", std::string(kEpochsHeader) +
                                 "\n1980,1,4,0.25,10,5,1,0,0\n3960,1,4,0.25,10,4,1,0,0\n");
  EXPECT_EQ(error_of(file), file.string() +
                                ":3: column 'collision': 4 after 5 on line 2: a cumulative count "
                                "cannot fall");
}

TEST_F(EpochsFile, TheFirstSuccessKeepsItsStep) {
  const std::string text = authors_rows(12);
  auto file = write("changed.csv", replace_line(text, 8, "13860,5,8,0.625,1200.5,21,7,612,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":8: column 'first_success': 612 after 611 on line 7: the first "
                                "success's step, once written, cannot change");
  file = write("zero.csv", replace_line(text, 8, "13860,5,8,0.625,1200.5,21,7,0,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":8: column 'first_success': 0 after 611 on line 7: the first "
                                "success's step, once written, cannot change");
  // The step most rows hold is the run's: a wrong first row is the one named.
  file = write("first.csv", replace_line(text, 2, "1980,5,8,0.625,1200.5,3,1,600,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":2: column 'first_success': 600, then 611 from line 3: the first "
                                "success's step, once written, cannot change");
  // 0 until the first success, then its step, which is not after the row's epoch.
  std::string later = text;
  for (int line = 2; line <= 13; ++line) {
    const int e = line - 1;
    later = replace_line(later, line,
                         std::to_string(1980 * e) + ",5,8,0.625,1200.5," + std::to_string(3 * e) +
                             "," + std::to_string(e) + "," + (e < 4 ? "0" : "7000") + ",0.2");
  }
  const EpochsLog log = read_epochs(write("later.csv", later), EpochsReading::kFinished);
  EXPECT_EQ(log.rows[2].first_success, 0);
  EXPECT_EQ(log.rows[3].first_success, 7000);  // in the epoch ending at step 7920
  file = write("early.csv", replace_line(later, 4, "5940,5,8,0.625,1200.5,9,3,7000,0.2"));
  EXPECT_EQ(error_of(file), file.string() +
                                ":4: column 'first_success': 7000: after this row's epoch, 5940 "
                                "(the first success cannot come after the steps so far)");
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
  // A name in another letter case is named, not matched.
  file =
      write("case.csv", replace_line(text, 1,
                                     "Epoch,success_count,reset_count,success_rate,reward,COLLSION,"
                                     "outtime,first_success,angle_error"));
  EXPECT_EQ(error_of(file),
            file.string() + ": 2 problems, the file is refused:\n  " + file.string() +
                ":1: missing column 'epoch' (the header has 'Epoch': column names are lower "
                "case)\n  " +
                file.string() +
                ":1: missing column 'collision' (or 'collsion') (the header has 'COLLSION': "
                "column names are lower case)");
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
