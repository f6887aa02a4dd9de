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
// row still being written, without its newline, which is left out rather than refused.
enum class EpochsReading { kFinished, kLive };

struct EpochsLog {
  std::filesystem::path file;  // the CSV that was read
  std::vector<EpochRow> rows;  // in file order
};

// Whether `dir` holds an epochs.csv or an epoch_stats.csv.
bool has_epochs_file(const std::filesystem::path& dir);

// The epochs file of a run: `path` itself if it is a file, else `path`/epochs.csv, else
// `path`/epoch_stats.csv (a folder of the authors' logs). Throws std::invalid_argument
// when there is none.
std::filesystem::path find_epochs_file(const std::filesystem::path& path);

// Reads an epochs.csv or epoch_stats.csv: columns found by name in any order (ours or the
// authors' spellings). Throws std::invalid_argument naming the file, the line and the
// column for a file that cannot be read, a missing column, a row with another number of
// cells than the header, and an empty, non-numeric, NaN or infinite cell, or a count or step
// that is not a whole number.
EpochsLog read_epochs(const std::filesystem::path& file, EpochsReading reading);

}  // namespace fragaria::rl
