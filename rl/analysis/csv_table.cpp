#include "rl/analysis/csv_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(std::move(cell));
  for (auto& s : cells) {  // trim surrounding blanks
    const auto first = s.find_first_not_of(" \t");
    const auto last = s.find_last_not_of(" \t");
    s = first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  }
  return cells;
}

}  // namespace

int CsvTable::column_index(std::string_view name,
                           std::initializer_list<std::string_view> aliases) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  for (auto alias : aliases) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == alias) return static_cast<int>(i);
    }
  }
  return -1;
}

std::vector<double> CsvTable::numbers(std::string_view name,
                                      std::initializer_list<std::string_view> aliases) const {
  const int col = column_index(name, aliases);
  if (col < 0) {
    throw InputError(path.string() + ": missing column '" + std::string(name) + "'");
  }
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string& cell = rows[r][static_cast<std::size_t>(col)];
    const std::string where = path.string() + ":" + std::to_string(line_numbers[r]) + ": column '" +
                              header[static_cast<std::size_t>(col)] + "'";
    if (cell.empty()) throw InputError(where + ": empty cell");
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(cell.c_str(), &end);
    if (end == cell.c_str() || *end != '\0' || errno == ERANGE) {
      throw InputError(where + ": '" + cell + "' is not a number");
    }
    if (!std::isfinite(v)) throw InputError(where + ": '" + cell + "' is not finite");
    out.push_back(v);
  }
  return out;
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open file");
  CsvTable table;
  table.path = path;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto cells = split_cells(line);
    if (table.header.empty()) {
      table.header = std::move(cells);
      continue;
    }
    if (cells.size() != table.header.size()) {
      throw InputError(path.string() + ":" + std::to_string(line_no) + ": " +
                                  std::to_string(cells.size()) + " cells, the header has " +
                                  std::to_string(table.header.size()));
    }
    table.rows.push_back(std::move(cells));
    table.line_numbers.push_back(line_no);
  }
  if (table.header.empty()) throw InputError(path.string() + ": empty file, no header");
  return table;
}

}  // namespace fragaria::rl
