#include "rl/rundir/number_csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fragaria::rl {

std::string csv_header(std::span<const std::string_view> columns) {
  std::string s;
  for (const auto c : columns) (s.empty() ? s : s += ",") += c;
  return s;
}

namespace {
std::string where(const CsvRows& t, std::size_t row, std::size_t column) {
  return t.file.string() + ":" + std::to_string(t.lines[row]) + ": column '" +
         std::string(t.columns[column]) + "'";
}
}  // namespace

double CsvRows::number(std::size_t row, std::size_t column, bool empty_is_nan) const {
  const std::string& cell = rows[row][column];
  if (cell.empty()) {
    if (empty_is_nan) return std::nan("");
    throw std::invalid_argument(where(*this, row, column) + ": empty cell");
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(where(*this, row, column) + ": '" + cell +
                                "' is not a finite number");
  return v;
}

std::int64_t CsvRows::whole(std::size_t row, std::size_t column) const {
  const std::string& cell = rows[row][column];
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || ec != std::errc() || end != cell.data() + cell.size())
    throw std::invalid_argument(where(*this, row, column) + ": '" + cell +
                                "' is not a whole number");
  return v;
}

std::uint64_t CsvRows::unsigned64(std::size_t row, std::size_t column) const {
  const std::string& cell = rows[row][column];
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || ec != std::errc() || end != cell.data() + cell.size())
    throw std::invalid_argument(where(*this, row, column) + ": '" + cell +
                                "' is not an unsigned whole number");
  return v;
}

CsvRows read_csv_rows(const std::filesystem::path& file, std::span<const std::string_view> columns,
                      bool live) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::string header = csv_header(columns);
  CsvRows out;
  out.file = file;
  out.columns.assign(columns.begin(), columns.end());
  std::size_t at = 0;
  int line_no = 0;
  while (at < text.size()) {
    const auto newline = text.find('\n', at);
    const bool complete = newline != std::string::npos;
    std::string line = text.substr(at, (complete ? newline : text.size()) - at);
    at = complete ? newline + 1 : text.size();
    ++line_no;
    if (!complete && live) break;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string here = file.string() + ":" + std::to_string(line_no);
    if (line_no == 1) {
      if (line != header)
        throw std::invalid_argument(here + ": the header is not this build's (" + header + ")");
      continue;
    }
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos
                                                                    : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (cells.size() != columns.size())
      throw std::invalid_argument(here + ": " + std::to_string(cells.size()) +
                                  " cells, the header has " + std::to_string(columns.size()));
    out.rows.push_back(std::move(cells));
    out.lines.push_back(line_no);
  }
  if (line_no == 0) throw std::invalid_argument(file.string() + ": empty file, no header");
  return out;
}

}  // namespace fragaria::rl
