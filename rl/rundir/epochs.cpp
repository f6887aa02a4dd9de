#include "rl/rundir/epochs.h"

#include "sim/input/input_error.h"

#include <algorithm>
#include <cctype>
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
      // A name in other letter case is said, not guessed at: the names are lower case.
      const auto lower = [](std::string t) {
        for (char& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return t;
      };
      std::string cased;
      for (const auto& name : header)
        if (lower(name) == ours || (!theirs.empty() && lower(name) == theirs)) cased = name;
      problems.add(1, "missing column '" + ours + "'" +
                          (theirs.empty() ? "" : " (or '" + theirs + "')") +
                          (cased.empty() ? ""
                                         : " (the header has '" + cased +
                                               "': column names are lower case)"));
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

// The lines of a file: their numbers, text without the line end (LF or CRLF), and whether
// a line end follows.
struct Line {
  int number;
  std::string_view text;
  bool ended;
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  for (std::size_t at = 0; at < text.size();) {
    const auto newline = text.find('\n', at);
    const bool ended = newline != std::string_view::npos;
    std::string_view line = text.substr(at, (ended ? newline : text.size()) - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({static_cast<int>(lines.size()) + 1, line, ended});
    at = ended ? newline + 1 : text.size();
  }
  return lines;
}

// Whether the first line ends in a carriage return alone (old Mac text files): read by LF,
// such a file is one long line.
bool ends_in_cr_only(std::string_view text) {
  const auto end = text.find_first_of("\r\n");
  return end != std::string_view::npos && text[end] == '\r' && end + 1 < text.size() &&
         text[end + 1] != '\n';
}

// The cells of one line as RFC 4180 writes them: separated by commas; a cell in double
// quotes may hold commas and doubled quotes (""), which stand for one. Spaces around a
// cell are not part of it.
struct LineCells {
  std::vector<std::string> cells;
  bool open = false;                            // the last cell's quotes run past the line end
  std::size_t after_quote = std::string::npos;  // the first cell with text after its quotes
};

LineCells split_cells(std::string_view line) {
  LineCells out;
  const auto skip_blanks = [&](std::size_t p) {
    while (p < line.size() && (line[p] == ' ' || line[p] == '\t')) ++p;
    return p;
  };
  for (std::size_t at = 0;;) {
    std::size_t p = skip_blanks(at);
    if (p < line.size() && line[p] == '"') {
      std::string cell;
      for (++p;; ++p) {
        if (p >= line.size()) {
          out.open = true;
          out.cells.push_back(std::move(cell));
          return out;
        }
        if (line[p] != '"') {
          cell += line[p];
        } else if (p + 1 < line.size() && line[p + 1] == '"') {
          cell += '"';
          ++p;
        } else {
          break;
        }
      }
      p = skip_blanks(p + 1);
      if (p < line.size() && line[p] != ',') {
        if (out.after_quote == std::string::npos) out.after_quote = out.cells.size();
        p = std::min(line.find(',', p), line.size());
      }
      out.cells.push_back(std::move(cell));
    } else {
      p = std::min(line.find(',', at), line.size());
      out.cells.push_back(trimmed(line.substr(at, p - at)));
    }
    if (p >= line.size()) return out;
    at = p + 1;
  }
}

// One CSV record: a line, or the lines that a quoted cell holding a line break joins.
struct Record {
  int line = 0;   // its first line
  int lines = 1;  // how many lines it holds
  std::vector<std::string> cells;
  bool ended = true;  // a line end follows it
  bool blank = false;
  // Quotes that cannot be read: in which cell, and what is wrong (empty when none).
  std::size_t damaged_cell = 0;
  std::string damage;
};

std::vector<Record> split_records(const std::vector<Line>& lines) {
  std::vector<Record> records;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    LineCells cells = split_cells(lines[i].text);
    Record r;
    r.line = lines[i].number;
    r.blank = trimmed(lines[i].text).empty();
    if (cells.open) {
      // The quotes stay open until a line leaves them closed; the lines between are this
      // record's, not rows of their own.
      bool open = true;
      std::size_t last = i;
      while (open && last + 1 < lines.size()) {
        ++last;
        for (const char c : lines[last].text) open = c == '"' ? !open : open;
      }
      r.lines = static_cast<int>(last - i) + 1;
      r.damaged_cell = cells.cells.size() - 1;
      r.damage = open ? "a quote opened here is never closed (it runs to the end of the file)"
                      : "a quoted cell runs on to line " + std::to_string(lines[last].number) +
                            " (a line break inside a cell is not read)";
      i = last;
    } else if (cells.after_quote != std::string::npos) {
      r.damaged_cell = cells.after_quote;
      r.damage = "text after the closing quote (a quote inside a cell is written \"\")";
    }
    r.ended = lines[i].ended;
    r.cells = std::move(cells.cells);
    records.push_back(std::move(r));
  }
  return records;
}

// The separator a header line without a comma seems to use instead (';', a tab or '|',
// the most frequent), or 0.
char other_separator(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return 0;
  char separator = 0;
  std::size_t most = 0;
  for (const char c : {';', '\t', '|'}) {
    const auto n = static_cast<std::size_t>(std::count(line.begin(), line.end(), c));
    if (n > most) {
      separator = c;
      most = n;
    }
  }
  return separator;
}

// What to say of a header line read as one column: the separator the file seems to use
// instead of commas, or else the columns it should have.
std::string one_column_header(std::string_view line) {
  if (const char separator = other_separator(line); separator != 0) {
    return std::string("the header line has one column; the file seems separated by ") +
           (separator == '\t' ? "tabs" : "'" + std::string(1, separator) + "'") +
           " (an epochs file is comma-separated)";
  }
  std::string names;
  for (const auto name : kEpochColumns) names += (names.empty() ? "" : ",") + std::string(name);
  std::string shown = trimmed(line);
  if (shown.size() > 40) shown = shown.substr(0, 40) + "...";
  return "the header line has one column, '" + shown + "' (an epochs file has " +
         std::to_string(kEpochColumns.size()) + ", comma-separated: " + names + ")";
}

// A data row as read: the line and each field's value when its cell passed its checks.
struct ReadRow {
  int line = 0;
  std::array<std::optional<double>, kEpochColumns.size()> value;
};

constexpr std::size_t kEpoch = 0, kCollision = 5, kTimeout = 6, kFirstSuccess = 7;

// Whether epoch `e` can follow epoch `from` when `unknown` rows between them have no epoch
// that can be read (each may or may not hold an epoch of its own).
bool follows(std::int64_t from, std::int64_t e, std::int64_t step, std::size_t unknown) {
  const std::int64_t rise = e - from;
  return rise > 0 && rise % step == 0 && rise / step <= static_cast<std::int64_t>(unknown) + 1;
}

// The epoch column against the sequence step, 2 step, 3 step, ... : a missing or repeated
// row would shift the last epochs that the metrics average. Each row is judged against the
// rows in sequence before it, and the next row tells a single wrong value (the next row
// goes on from the one before) from a gap, a repeat or a shift (the next row goes on from
// this one), so that one problem is named once. Which rows' epochs are wrong, by row.
std::vector<bool> check_epochs(const std::vector<ReadRow>& rows, std::int64_t step,
                               const std::string& column, Problems& problems) {
  std::vector<bool> wrong(rows.size(), false);
  if (step <= 0) return wrong;
  const auto epoch_of = [&](std::size_t i) {
    return static_cast<std::int64_t>(*rows[i].value[kEpoch]);
  };
  const std::string every = " (epoch rows every " + std::to_string(step) + " steps)";
  std::int64_t last = 0;    // the last epoch in sequence, 0 before the first row
  int last_line = 0;        // its line, 0 before the first row
  std::size_t unknown = 0;  // rows since then without an epoch in sequence
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].value[kEpoch]) {
      ++unknown;
      continue;
    }
    const std::int64_t e = epoch_of(i);
    if (follows(last, e, step, unknown)) {
      last = e;
      last_line = rows[i].line;
      unknown = 0;
      continue;
    }
    wrong[i] = true;
    std::size_t next = i + 1, between = 0;
    while (next < rows.size() && !rows[next].value[kEpoch]) ++next, ++between;
    const bool has_next = next < rows.size();
    const bool next_from_here = has_next && follows(e, epoch_of(next), step, between);
    const bool next_from_last =
        has_next && follows(last, epoch_of(next), step, unknown + 1 + between);
    const bool single_wrong_value = next_from_last && !next_from_here;
    const std::int64_t rise = e - last;
    const std::string at = "column '" + column + "': " + std::to_string(e) + ": ";
    const int line = rows[i].line;
    if (!single_wrong_value && rise == 0 && last_line > 0) {
      problems.add(line, at + "the same epoch as line " + std::to_string(last_line) +
                             ", a duplicated epoch row");
      continue;
    }
    if (!single_wrong_value && rise > 0 && rise % step == 0) {
      const std::int64_t missing = rise / step - 1 - static_cast<std::int64_t>(unknown);
      problems.add(line, at + std::to_string(missing) + " epoch row" + (missing == 1 ? "" : "s") +
                             " missing " +
                             (last_line == 0 ? "at the start" : "after " + std::to_string(last)) +
                             every);
      last = e;
      last_line = line;
      unknown = 0;
      continue;
    }
    problems.add(line, at + "expected " +
                           std::to_string(last + step * static_cast<std::int64_t>(unknown + 1)) +
                           every);
    // An epoch in step with the grid that the next row goes on from: the sequence shifts
    // here (two logs joined), named once. Off the grid, a wrong value of this row alone.
    if (e % step == 0 && next_from_here && !next_from_last) {
      last = e;
      last_line = line;
      unknown = 0;
    } else {
      ++unknown;
    }
  }
  return wrong;
}

// The cumulative columns: collision and timeout counts never fall from one row to the
// next; first_success, once set, keeps its step, which is not after the row's epoch.
void check_cumulative(const std::vector<ReadRow>& rows, const std::vector<bool>& wrong_epoch,
                      const std::array<std::string, kEpochColumns.size()>& names,
                      Problems& problems) {
  const auto whole = [](double v) { return std::to_string(static_cast<std::int64_t>(v)); };
  for (const std::size_t c : {kCollision, kTimeout}) {
    const ReadRow* before = nullptr;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const ReadRow& row = rows[i];
      if (!row.value[c]) continue;
      // A row out of the epoch sequence (two logs joined) is named for its epoch alone.
      if (before != nullptr && !wrong_epoch[i] && *row.value[c] < *before->value[c]) {
        problems.add(row.line, "column '" + names[c] + "': " + whole(*row.value[c]) + " after " +
                                   whole(*before->value[c]) + " on line " +
                                   std::to_string(before->line) +
                                   ": a cumulative count cannot fall");
      }
      before = &row;
    }
  }
  // The first success's step: the non-zero value most rows hold (the earliest on a tie), so
  // that one wrong row is the one named.
  std::map<double, std::size_t> held;
  std::optional<double> step;
  for (const ReadRow& row : rows) {
    const auto& v = row.value[kFirstSuccess];
    if (!v || *v == 0.0) continue;
    const std::size_t n = ++held[*v];
    if (!step || n > held[*step]) step = *v;
  }
  if (!step) return;
  const std::string at = "column '" + names[kFirstSuccess] + "': ";
  const std::string stays = ": the first success's step, once written, cannot change";
  int first_line = 0;
  for (const ReadRow& row : rows) {
    if (row.value[kFirstSuccess] == step) {
      first_line = row.line;
      break;
    }
  }
  const ReadRow* set = nullptr;  // the last row before holding the step
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ReadRow& row = rows[i];
    const auto& v = row.value[kFirstSuccess];
    if (!v) continue;
    if (*v == *step) {
      set = &row;
      const auto& epoch = row.value[kEpoch];
      if (epoch && !wrong_epoch[i] && *v > *epoch) {
        problems.add(row.line, at + whole(*v) + ": after this row's epoch, " + whole(*epoch) +
                                   " (the first success cannot come after the steps so far)");
      }
    } else if (set != nullptr) {
      problems.add(row.line, at + whole(*v) + " after " + whole(*step) + " on line " +
                                 std::to_string(set->line) + stays);
    } else if (*v != 0.0) {
      problems.add(row.line, at + whole(*v) + ", then " + whole(*step) + " from line " +
                                 std::to_string(first_line) + stays);
    }
  }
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
  const std::string content = buffer.str();
  std::string_view text(content);
  // A byte-order mark (spreadsheets write one) is not part of the header.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);

  Problems problems(file.string());
  if (ends_in_cr_only(text)) {
    problems.add(1,
                 "lines end in CR only (old Mac line ends), so the file reads as one line: "
                 "write it with LF or CRLF line ends");
    problems.refuse();
  }
  std::vector<Line> lines = split_lines(text);
  // A live run's last line without its newline is a row being written, left for the next
  // reading.
  if (!lines.empty() && !lines.back().ended && reading == EpochsReading::kLive) lines.pop_back();
  // Blank lines after the last row are an ending, not damage.
  while (!lines.empty() && trimmed(lines.back().text).empty()) lines.pop_back();
  if (lines.empty()) throw InputError(file.string() + ": empty file, no header");
  const std::vector<Record> records = split_records(lines);

  EpochsLog log;
  log.file = file;
  const Record& head = records.front();
  // A file separated by something else is one problem, whether its names are quoted or not.
  if (head.blank) {
    problems.add(1, "a blank line where the header belongs");
  } else if (head.cells.size() == 1 || other_separator(lines.front().text) != 0) {
    problems.add(1, one_column_header(lines.front().text));
  } else if (!head.damage.empty()) {
    problems.add(1, "column " + std::to_string(head.damaged_cell + 1) + ": " + head.damage);
  }
  if (problems.any()) problems.refuse();
  const std::vector<std::string>& header = head.cells;
  std::array<std::size_t, kEpochColumns.size()> index{};
  if (!map_columns(header, problems, index)) problems.refuse();
  std::array<std::string, kEpochColumns.size()> names;
  for (std::size_t c = 0; c < kEpochColumns.size(); ++c) names[c] = header[index[c]];
  const auto column_of = [&](std::size_t cell) {
    return cell < header.size() ? "column '" + header[cell] + "'"
                                : "column " + std::to_string(cell + 1);
  };
  // Our trainer ends every row it writes: a finished epochs.csv whose last row has no line
  // end holds a row torn by a killed trainer. Another file's last row may simply lack it.
  const bool ours = file.filename() == kEpochsFile;

  std::vector<ReadRow> read;  // every data row, in order, with the values that are good
  std::size_t rates_above_one = 0;
  double largest_rate = 0.0;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const Record& record = records[i];
    const int line = record.line;
    if (record.blank) {
      problems.add(line,
                   "a blank line before the last row (a file cut or joined: the "
                   "last epochs would shift)");
      continue;
    }
    if (!record.ended && ours) {
      problems.add(line,
                   "the last row has no line end: a row still being written "
                   "(is the run finished?)");
      continue;
    }
    if (!record.damage.empty()) {
      problems.add(line, column_of(record.damaged_cell) + ": " + record.damage);
      // Each of its lines may have been a row: none of them is missing.
      for (int n = 0; n < record.lines; ++n) read.push_back({line + n, {}});
      continue;
    }
    const std::vector<std::string>& cells = record.cells;
    if (std::find_if(cells.begin(), cells.end(), is_column_name) != cells.end()) {
      if (cells == header) {
        problems.add(line, "the header again (two logs joined in one file?)");
      } else {
        std::size_t c = 0;
        while (c < cells.size() && c < header.size() && cells[c] == header[c]) ++c;
        problems.add(line, "the header changes in the middle of the file (column " +
                               std::to_string(c + 1) + ": '" +
                               (c < header.size() ? header[c] : "") + "' on line 1, '" +
                               (c < cells.size() ? cells[c] : "") + "' here)");
      }
      continue;
    }
    if (cells.size() != header.size()) {
      const std::string count =
          std::to_string(cells.size()) + " cells, the header has " + std::to_string(header.size());
      problems.add(line, record.ended ? count
                                      : "the last row has no line end and " + count +
                                            ": a row cut short (is the run finished?)");
      read.push_back({line, {}});
      continue;
    }
    ReadRow row{line, {}};
    bool row_ok = true;
    for (std::size_t c = 0; c < kEpochColumns.size(); ++c) {
      const std::string& cell = cells[index[c]];
      const auto number = cell_number(cell, line, names[c], problems);
      if (!number) {
        row_ok = false;
        continue;
      }
      const double v = *number;
      const std::string where = "column '" + names[c] + "': " + cell + ": ";
      const std::string_view column = kEpochColumns[c];
      const bool whole = column != "success_rate" && column != "reward" && column != "angle_error";
      if (whole && (v != std::floor(v) || v < 0 || v > 9.0e15)) {
        problems.add(line, where + "expected a whole number >= 0");
        row_ok = false;
        continue;
      }
      if (column == "success_rate" && !(v >= 0.0 && v <= kMostSuccessRate)) {
        problems.add(line, where + "expected a rate in [0, " + text_of(kMostSuccessRate) +
                               "] (above 1 only as the authors' logs count it)");
        row_ok = false;
      } else if (column == "angle_error" && v < 0.0) {
        problems.add(line, where + "expected an angle >= 0 (rad)");
        row_ok = false;
      }
      row.value[c] = v;
    }
    read.push_back(row);
    if (!row_ok) continue;
    if (!record.ended) {
      log.notes.push_back(file.string() + ":" + std::to_string(line) +
                          ": the last row has no line end, read as it is (all its cells are "
                          "there and each is a number)");
    }
    const auto& v = row.value;
    EpochRow r;
    r.epoch = static_cast<std::int64_t>(*v[0]);
    r.success_count = static_cast<std::int64_t>(*v[1]);
    r.reset_count = static_cast<std::int64_t>(*v[2]);
    r.success_rate = *v[3];
    r.reward = *v[4];
    r.collision = static_cast<std::int64_t>(*v[5]);
    r.timeout = static_cast<std::int64_t>(*v[6]);
    r.first_success = static_cast<std::int64_t>(*v[7]);
    r.angle_error = *v[8];
    if (r.success_rate > 1.0) {
      ++rates_above_one;
      largest_rate = std::max(largest_rate, r.success_rate);
    }
    log.rows.push_back(r);
  }

  std::vector<std::int64_t> epochs;
  for (const ReadRow& row : read) {
    if (row.value[kEpoch]) epochs.push_back(static_cast<std::int64_t>(*row.value[kEpoch]));
  }
  log.steps_per_epoch = infer_steps_per_epoch(epochs);
  const std::vector<bool> wrong_epoch =
      check_epochs(read, log.steps_per_epoch, names[kEpoch], problems);
  check_cumulative(read, wrong_epoch, names, problems);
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
