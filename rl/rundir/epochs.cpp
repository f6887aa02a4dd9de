#include "rl/rundir/epochs.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "rl/experiment/run_files.h"

namespace fragaria::rl {
namespace {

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
    cells.push_back(trimmed(line.substr(start, comma == std::string_view::npos
                                                   ? std::string_view::npos
                                                   : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

// Where each EpochRow field sits in the file's header.
struct ColumnMap {
  std::array<std::size_t, kEpochColumns.size()> index{};
};

ColumnMap map_columns(const std::vector<std::string>& header, const std::string& file) {
  ColumnMap map;
  for (std::size_t c = 0; c < kEpochColumns.size(); ++c) {
    std::string_view alias;
    if (kEpochColumns[c] == "collision") alias = kAuthorsCollisionColumn;
    if (kEpochColumns[c] == "timeout") alias = kAuthorsTimeoutColumn;
    std::size_t found = header.size();
    for (std::size_t i = 0; i < header.size() && found == header.size(); ++i) {
      if (header[i] == kEpochColumns[c] || (!alias.empty() && header[i] == alias)) found = i;
    }
    if (found == header.size()) {
      throw std::invalid_argument(file + ":1: missing column '" + std::string(kEpochColumns[c]) +
                                  "'" + (alias.empty() ? "" : " (or '" + std::string(alias) + "')"));
    }
    map.index[c] = found;
  }
  return map;
}

double cell_number(const std::string& cell, const std::string& where) {
  if (cell.empty()) throw std::invalid_argument(where + ": empty cell");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0' || errno == ERANGE) {
    throw std::invalid_argument(where + ": '" + cell + "' is not a number");
  }
  if (!std::isfinite(v)) throw std::invalid_argument(where + ": '" + cell + "' is not finite");
  return v;
}

std::int64_t cell_whole(const std::string& cell, const std::string& where) {
  const double v = cell_number(cell, where);
  if (std::isnan(v) || v != std::floor(v) || std::fabs(v) > 9.0e15) {
    throw std::invalid_argument(where + ": '" + cell + "' is not a whole number");
  }
  return static_cast<std::int64_t>(v);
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
  throw std::invalid_argument("'" + std::string(column) + "' is not an epochs column (" + names +
                              ")");
}

bool has_epochs_file(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / kEpochsFile, ec) ||
         std::filesystem::is_regular_file(dir / kAuthorsEpochsFile, ec);
}

std::filesystem::path find_epochs_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return path;
  if (!std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(path.string() + ": no such run directory");
  }
  for (const std::string_view name : {kEpochsFile, kAuthorsEpochsFile}) {
    if (std::filesystem::exists(path / name, ec)) return path / name;
  }
  throw std::invalid_argument(path.string() + ": not a run directory (no " +
                              std::string(kEpochsFile) + " or " +
                              std::string(kAuthorsEpochsFile) + ")");
}

EpochsLog read_epochs(const std::filesystem::path& file, EpochsReading reading) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::string name = file.string();

  EpochsLog log;
  log.file = file;
  std::vector<std::string> header;
  ColumnMap map;
  std::size_t at = 0;
  int line_no = 0;
  while (at < text.size()) {
    const auto newline = text.find('\n', at);
    const bool complete = newline != std::string::npos;
    std::string_view line(text.data() + at, (complete ? newline : text.size()) - at);
    at = complete ? newline + 1 : text.size();
    ++line_no;
    // A live run's last row may still be being written.
    if (!complete && reading == EpochsReading::kLive) break;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trimmed(line).empty()) continue;
    auto cells = split_cells(line);
    if (header.empty()) {
      header = std::move(cells);
      map = map_columns(header, name);
      continue;
    }
    if (cells.size() != header.size()) {
      throw std::invalid_argument(name + ":" + std::to_string(line_no) + ": " +
                                  std::to_string(cells.size()) + " cells, the header has " +
                                  std::to_string(header.size()));
    }
    const auto where = [&](std::size_t c) {
      return name + ":" + std::to_string(line_no) + ": column '" + header[map.index[c]] + "'";
    };
    const auto cell = [&](std::size_t c) -> const std::string& { return cells[map.index[c]]; };
    EpochRow row;
    row.epoch = cell_whole(cell(0), where(0));
    row.success_count = cell_whole(cell(1), where(1));
    row.reset_count = cell_whole(cell(2), where(2));
    row.success_rate = cell_number(cell(3), where(3));
    row.reward = cell_number(cell(4), where(4));
    row.collision = cell_whole(cell(5), where(5));
    row.timeout = cell_whole(cell(6), where(6));
    row.first_success = cell_whole(cell(7), where(7));
    row.angle_error = cell_number(cell(8), where(8));
    log.rows.push_back(row);
  }
  if (header.empty()) throw std::invalid_argument(name + ": empty file, no header");
  return log;
}

}  // namespace fragaria::rl
