#include "rl/rundir/epochs.h"

#include "sim/input/input_error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "rl/experiment/run_files.h"

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split_cells(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(trimmed(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string_view authors_spelling(std::size_t column) {
  if (kEpochColumns[column] == "collision") return kAuthorsCollisionColumn;
  if (kEpochColumns[column] == "timeout") return kAuthorsTimeoutColumn;
  return {};
}

bool is_column_name(std::string_view cell) {
  for (std::size_t c = 0; c < kEpochColumns.size(); ++c) {
    if (cell == kEpochColumns[c] || (!authors_spelling(c).empty() && cell == authors_spelling(c)))
      return true;
  }
  return false;
}

std::string text_of(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The problems of one file, each "file:line: what", listed by line.
class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(int line, const std::string& what) { found_.emplace_back(line, what); }
  bool any() const { return !found_.empty(); }
  // One problem is its own message; several are listed under a heading, up to a limit.
  [[noreturn]] void refuse() {
    std::stable_sort(found_.begin(), found_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const auto text = [&](std::size_t i) {
      return file_ + ":" + std::to_string(found_[i].first) + ": " + found_[i].second;
    };
    if (found_.size() == 1) throw InputError(text(0));
    std::string message =
        file_ + ": " + std::to_string(found_.size()) + " problems, the file is refused:";
    const std::size_t listed = std::min(found_.size(), kMostListedProblems);
    for (std::size_t i = 0; i < listed; ++i) message += "\n  " + text(i);
    if (found_.size() > listed)
      message += "\n  ... and " + std::to_string(found_.size() - listed) + " more";
    throw InputError(message);
  }

 private:
  std::string file_;
  std::vector<std::pair<int, std::string>> found_;
};

// Where each EpochRow field sits in the header; false (with problems added) when the header
// cannot be read by name.
bool map_columns(const std::vector<std::string>& header, Problems& problems,
                 std::array<std::size_t, kEpochColumns.size()>& index) {
  bool ok = true;
  std::map<std::string, std::size_t> first_at;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const auto [at, inserted] = first_at.emplace(header[i], i);
    if (!inserted) {
      problems.add(1, "column '" + header[i] + "' twice (columns " +
                          std::to_string(at->second + 1) + " and " + std::to_string(i + 1) + ")");
      ok = false;
    }
  }
  for (std::size_t c = 0; c < kEpochColumns.size(); ++c) {
    const std::string ours(kEpochColumns[c]);
    const std::string theirs(authors_spelling(c));
    const bool has_ours = first_at.count(ours) > 0;
    const bool has_theirs = !theirs.empty() && first_at.count(theirs) > 0;
    if (has_ours && has_theirs) {
      problems.add(1,
                   "columns '" + ours + "' and '" + theirs + "' are the same column, given twice");
      ok = false;
    } else if (!has_ours && !has_theirs) {
      problems.add(
          1, "missing column '" + ours + "'" + (theirs.empty() ? "" : " (or '" + theirs + "')"));
      ok = false;
    } else {
      index[c] = first_at.at(has_ours ? ours : theirs);
    }
  }
  return ok;
}

// A cell's number, or nothing with a problem added.
std::optional<double> cell_number(const std::string& cell, int line, const std::string& column,
                                  Problems& problems) {
  const std::string where = "column '" + column + "': ";
  if (cell.empty()) {
    problems.add(line, where + "empty cell");
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0' || errno == ERANGE) {
    problems.add(line, where + "'" + cell + "' is not a number");
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    problems.add(line, where + "'" + cell + "' is not finite");
    return std::nullopt;
  }
  return v;
}

// The step between epoch rows: the most frequent rise from one row to the next (the first
// row rising from step 0), the smaller on a tie, so that one damaged row does not hide
// the run's own step.
std::int64_t infer_steps_per_epoch(const std::vector<std::int64_t>& epochs) {
  std::map<std::int64_t, int> rises;
  std::int64_t previous = 0;
  for (const std::int64_t e : epochs) {
    if (e > previous) ++rises[e - previous];
    previous = e;
  }
  std::int64_t best = 0;
  int most = 0;
  for (const auto& [rise, count] : rises) {
    if (count > most) {
      best = rise;
      most = count;
    }
  }
  return best;
}

}  // namespace

std::string format_epoch_row(const EpochRow& r) {
  std::string s;
  s += std::to_string(r.epoch) + ",";
  s += std::to_string(r.success_count) + ",";
  s += std::to_string(r.reset_count) + ",";
  s += format_number(r.success_rate) + ",";
  s += format_number(r.reward) + ",";
  s += std::to_string(r.collision) + ",";
  s += std::to_string(r.timeout) + ",";
  s += std::to_string(r.first_success) + ",";
  s += format_number(r.angle_error);
  return s;
}

double epoch_value(const EpochRow& row, std::string_view column) {
  if (column == "epoch") return static_cast<double>(row.epoch);
  if (column == "success_count") return static_cast<double>(row.success_count);
  if (column == "reset_count") return static_cast<double>(row.reset_count);
  if (column == "success_rate") return row.success_rate;
  if (column == "reward") return row.reward;
  if (column == "collision" || column == kAuthorsCollisionColumn)
    return static_cast<double>(row.collision);
  if (column == "timeout" || column == kAuthorsTimeoutColumn)
    return static_cast<double>(row.timeout);
  if (column == "first_success") return static_cast<double>(row.first_success);
  if (column == "angle_error") return row.angle_error;
  std::string names;
  for (const auto name : kEpochColumns) names += (names.empty() ? "" : ", ") + std::string(name);
  throw InputError("'" + std::string(column) + "' is not an epochs column (" + names +
                              ")");
}

bool has_epochs_file(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / kEpochsFile, ec) ||
         fs::is_regular_file(dir / kAuthorsEpochsFile, ec);
}

fs::path find_epochs_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path;
  if (!fs::is_directory(path, ec)) {
    throw InputError(path.string() + ": no such run directory");
  }
  for (const std::string_view name : {kEpochsFile, kAuthorsEpochsFile}) {
    if (fs::is_regular_file(path / name, ec)) return path / name;
  }
  throw InputError(path.string() + ": not a run directory (no " +
                              std::string(kEpochsFile) + " or " + std::string(kAuthorsEpochsFile) +
                              ")");
}

std::vector<fs::path> find_runs(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) || has_epochs_file(path)) return {path};
  if (!fs::is_directory(path, ec)) {
    throw InputError(path.string() + ": no such run directory");
  }
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(path, ec)) {
    if (entry.is_directory(ec) && has_epochs_file(entry.path())) runs.push_back(entry.path());
  }
  if (runs.empty()) {
    throw InputError(path.string() + ": not a run directory (no " +
                                std::string(kEpochsFile) + " or " +
                                std::string(kAuthorsEpochsFile) + ") and no run folders with one");
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

EpochsLog read_epochs(const fs::path& file, EpochsReading reading) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  // Lines with their numbers; a live run's last line without its newline is a row being
  // written, left for the next reading.
  struct Line {
    int number;
    std::string_view text;
    bool ended;
  };
  std::vector<Line> lines;
  for (std::size_t at = 0; at < text.size();) {
    const auto newline = text.find('\n', at);
    const bool ended = newline != std::string::npos;
    std::string_view line(text.data() + at, (ended ? newline : text.size()) - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({static_cast<int>(lines.size()) + 1, line, ended});
    at = ended ? newline + 1 : text.size();
  }
  if (!lines.empty() && !lines.back().ended && reading == EpochsReading::kLive) lines.pop_back();
  // Blank lines after the last row are an ending, not damage.
  while (!lines.empty() && trimmed(lines.back().text).empty()) lines.pop_back();
  if (lines.empty()) throw InputError(file.string() + ": empty file, no header");

  EpochsLog log;
  log.file = file;
  Problems problems(file.string());
  if (trimmed(lines.front().text).empty()) {
    problems.add(1, "a blank line where the header belongs");
    problems.refuse();
  }
  const std::vector<std::string> header = split_cells(lines.front().text);
  std::array<std::size_t, kEpochColumns.size()> index{};
  if (!map_columns(header, problems, index)) problems.refuse();
  const auto name_of = [&](std::size_t c) { return header[index[c]]; };

  // The epoch of every row whose epoch cell is good, for the sequence check.
  std::vector<std::int64_t> epochs;
  std::vector<int> epoch_lines;
  std::size_t rates_above_one = 0;
  double largest_rate = 0.0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const Line& line = lines[i];
    if (trimmed(line.text).empty()) {
      problems.add(line.number,
                   "a blank line before the last row (a file cut or joined: the "
                   "last epochs would shift)");
      continue;
    }
    if (!line.ended) {
      problems.add(line.number,
                   "the last row has no line end: a row still being written "
                   "(is the run finished?)");
      continue;
    }
    const std::vector<std::string> cells = split_cells(line.text);
    const auto named = std::find_if(cells.begin(), cells.end(), is_column_name);
    if (named != cells.end()) {
      if (cells == header) {
        problems.add(line.number, "the header again (two logs joined in one file?)");
      } else {
        std::size_t c = 0;
        while (c < cells.size() && c < header.size() && cells[c] == header[c]) ++c;
        problems.add(line.number, "the header changes in the middle of the file (column " +
                                      std::to_string(c + 1) + ": '" +
                                      (c < header.size() ? header[c] : "") + "' on line 1, '" +
                                      (c < cells.size() ? cells[c] : "") + "' here)");
      }
      continue;
    }
    if (cells.size() != header.size()) {
      problems.add(line.number, std::to_string(cells.size()) + " cells, the header has " +
                                    std::to_string(header.size()));
      continue;
    }
    bool row_ok = true;
    std::array<double, kEpochColumns.size()> v{};
    std::array<bool, kEpochColumns.size()> cell_number_ok{};
    for (std::size_t c = 0; c < kEpochColumns.size(); ++c) {
      const auto number = cell_number(cells[index[c]], line.number, name_of(c), problems);
      if (!number) {
        row_ok = false;
        continue;
      }
      v[c] = *number;
      const std::string where = "column '" + name_of(c) + "': " + cells[index[c]] + ": ";
      const std::string_view column = kEpochColumns[c];
      const bool whole = column != "success_rate" && column != "reward" && column != "angle_error";
      cell_number_ok[c] = true;
      if (whole && (v[c] != std::floor(v[c]) || v[c] < 0 || v[c] > 9.0e15)) {
        problems.add(line.number, where + "expected a whole number >= 0");
        row_ok = false;
        cell_number_ok[c] = false;
      } else if (column == "success_rate" && !(v[c] >= 0.0 && v[c] <= kMostSuccessRate)) {
        problems.add(line.number, where + "expected a rate in [0, " + text_of(kMostSuccessRate) +
                                      "] (above 1 only as the authors' logs count it)");
        row_ok = false;
      } else if (column == "angle_error" && v[c] < 0.0) {
        problems.add(line.number, where + "expected an angle >= 0 (rad)");
        row_ok = false;
      }
    }
    const bool epoch_ok = cell_number_ok[0];
    if (epoch_ok) {
      epochs.push_back(static_cast<std::int64_t>(v[0]));
      epoch_lines.push_back(line.number);
    }
    if (!row_ok) continue;
    EpochRow row;
    row.epoch = static_cast<std::int64_t>(v[0]);
    row.success_count = static_cast<std::int64_t>(v[1]);
    row.reset_count = static_cast<std::int64_t>(v[2]);
    row.success_rate = v[3];
    row.reward = v[4];
    row.collision = static_cast<std::int64_t>(v[5]);
    row.timeout = static_cast<std::int64_t>(v[6]);
    row.first_success = static_cast<std::int64_t>(v[7]);
    row.angle_error = v[8];
    if (row.success_rate > 1.0) {
      ++rates_above_one;
      largest_rate = std::max(largest_rate, row.success_rate);
    }
    log.rows.push_back(row);
  }

  // Every row one epoch after the one before: a missing or repeated row would shift the
  // last epochs that the metrics average.
  const std::int64_t step = infer_steps_per_epoch(epochs);
  log.steps_per_epoch = step;
  const std::string every = " (epoch rows every " + std::to_string(step) + " steps)";
  for (std::size_t i = 0; i < epochs.size() && step > 0; ++i) {
    const std::int64_t before = i == 0 ? 0 : epochs[i - 1];
    const std::int64_t rise = epochs[i] - before;
    if (rise == step) continue;
    const std::string at = "column '" + name_of(0) + "': " + std::to_string(epochs[i]) + ": ";
    if (i > 0 && rise == 0) {
      problems.add(epoch_lines[i], at + "the same epoch as line " +
                                       std::to_string(epoch_lines[i - 1]) +
                                       ", a duplicated epoch row");
    } else if (rise > 0 && rise % step == 0) {
      const std::int64_t missing = rise / step - 1;
      problems.add(epoch_lines[i], at + std::to_string(missing) + " epoch row" +
                                       (missing == 1 ? "" : "s") + " missing " +
                                       (i == 0 ? "at the start" : "after " + std::to_string(before)) +
                                       every);
    } else {
      problems.add(epoch_lines[i], at + "expected " + std::to_string(before + step) + every);
    }
  }
  if (problems.any()) problems.refuse();
  if (rates_above_one > 0) {
    log.notes.push_back(file.string() + ": success_rate above 1 in " +
                        std::to_string(rates_above_one) + " of " + std::to_string(log.rows.size()) +
                        " rows (largest " + text_of(largest_rate) +
                        "), read as written: the authors' logs count an episode that ends after "
                        "an epoch boundary in the next epoch");
  }
  return log;
}

}  // namespace fragaria::rl
