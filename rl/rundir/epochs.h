// epochs.csv, the paper's per-epoch log of one run (docs/run-directory.md), and the
// authors' epoch_stats.csv, the same columns under their spellings: the row, its
// writer and the one reader every other part uses (trainer, TUI, summary, report, plot).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl {

struct EpochRow {
  std::int64_t epoch = 0;          // environment steps so far
  std::int64_t success_count = 0;  // fully successful episodes ended in this epoch
  std::int64_t reset_count = 0;    // episodes ended in this epoch (or, counting resets as the
                                   // authors' logs did, resets that began an episode in it)
  double success_rate = 0.0;       // success_count / reset_count (0 when none ended)
  double reward = 0.0;             // sum of step rewards in this epoch
  std::int64_t collision = 0;      // cumulative collision count (sim::collision_count: steps
                                   // with a penalised contact, or penalised kinds per step)
  std::int64_t timeout = 0;        // cumulative truncated episodes
  std::int64_t first_success = 0;  // step of the first fully successful episode, 0 until then
  double angle_error = 0.0;        // cumulative mean angle error over all picks (rad)
};

inline constexpr std::string_view kEpochsFile = "epochs.csv";
inline constexpr std::string_view kAuthorsEpochsFile = "epoch_stats.csv";

// Our column names, in file order (the fields of EpochRow).
inline constexpr std::array<std::string_view, 9> kEpochColumns = {
    "epoch",     "success_count", "reset_count",   "success_rate", "reward",
    "collision", "timeout",       "first_success", "angle_error"};
// The authors' spellings of `collision` and `timeout`, kept as they wrote them.
inline constexpr std::string_view kAuthorsCollisionColumn = "collsion";
inline constexpr std::string_view kAuthorsTimeoutColumn = "outtime";

inline constexpr const char* kEpochsHeader =
    "epoch,success_count,reset_count,success_rate,reward,collision,timeout,first_success,"
    "angle_error";
std::string format_epoch_row(const EpochRow& row);

// The value in `row` of the column named `column` (ours or the authors' spelling).
// Throws std::invalid_argument for a name that is not an epochs column.
double epoch_value(const EpochRow& row, std::string_view column);

// A finished file is read whole; a live one (a run being trained, watched) may end in a
// row still being written, without its line end, which is left out rather than refused.
enum class EpochsReading { kFinished, kLive };

// The authors' success_rate exceeds 1 where an episode that ended after an epoch boundary
// was counted as a success of the next epoch (up to 1.031 in their released logs). Rates
// above 1 and up to this bound are read as written, with a note; above it, refused.
inline constexpr double kMostSuccessRate = 1.5;
// An error lists at most this many of a file's problems, then how many more there are.
inline constexpr std::size_t kMostListedProblems = 20;

struct EpochsLog {
  std::filesystem::path file;        // the CSV that was read
  std::vector<EpochRow> rows;        // in file order
  std::int64_t steps_per_epoch = 0;  // the step between epoch rows (0 without rows)
  std::vector<std::string> notes;    // what was read as written but is worth saying

  std::size_t epochs() const { return rows.size(); }
};

// Whether `dir` holds an epochs.csv or an epoch_stats.csv.
bool has_epochs_file(const std::filesystem::path& dir);

// The epochs file of a run: `path` itself if it is a file, else `path`/epochs.csv, else
// `path`/epoch_stats.csv (a folder of the authors' logs). Throws std::invalid_argument
// when there is none.
std::filesystem::path find_epochs_file(const std::filesystem::path& path);

// The runs that `path` stands for: itself when it is a file or holds an epochs file, else
// its sub-folders that hold one, sorted by name (a method's folder of seeds). Throws
// std::invalid_argument when there is none.
std::vector<std::filesystem::path> find_runs(const std::filesystem::path& path);

// Reads an epochs.csv or epoch_stats.csv: columns found by name in any order (ours or the
// authors' spellings), cells as RFC 4180 writes them (a cell in double quotes may hold
// commas and doubled quotes; spaces around a cell are not part of it), lines ended by LF
// or CRLF, a UTF-8 byte-order mark before the header skipped (spreadsheets write one).
// Every problem of the file is found (up to kMostListedProblems are listed) and the file
// refused with std::invalid_argument, each problem once, naming the file, the line and
// the column:
//  - a cell that is empty, not a number, NaN or infinite; a count, step or epoch that is
//    not a whole number >= 0; a success_rate below 0 or above kMostSuccessRate; a
//    negative angle_error;
//  - damage that would shift the last epochs: an epoch row missing or duplicated (row n's
//    epoch must be n times the step, the most frequent rise; each row is judged against
//    the rows in sequence before it and the next row, so that one wrong epoch names its
//    own line only and a row refused for its cells is not also an epoch missing), a blank
//    line before the last row, a duplicated column name (or ours beside the authors'
//    spelling), a header line again or a different one in the middle, a row with another
//    number of cells than the header, a quoted cell that holds a line break or is never
//    closed (the lines it joins are one problem);
//  - cumulative columns that go back: collision or timeout lower than on the row before,
//    first_success changed once it is not 0 (the step most rows hold is the run's), or
//    after its row's epoch;
//  - a missing column; a header of one column (one problem saying which separator the file
//    seems to use: ';', tabs); lines that end in CR only (one problem: the file reads as
//    one line);
//  - a last row without its line end in our own epochs.csv, read finished: the trainer
//    ends every row it writes, so it is a row still being written or torn by a killed
//    trainer. In any other file (the authors' epoch_stats.csv, a CSV given by name) such a
//    row is read when it has all its cells and each passes, with a note; read live, it is
//    left out of every file.
// A success_rate above 1 is read as written and noted once in `notes`.
EpochsLog read_epochs(const std::filesystem::path& file, EpochsReading reading);

}  // namespace fragaria::rl
