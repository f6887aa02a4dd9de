// The reader shared by the run's own CSV files (episodes.csv, episode_terms.csv,
// learner.csv): a header that must be the columns this build writes, then rows of cells.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl {

struct CsvRows {
  std::filesystem::path file;
  std::vector<std::string_view> columns;
  std::vector<std::vector<std::string>> rows;  // one cell per column
  std::vector<int> lines;                      // the file line of each row

  // The cell of row `row`, column `column`, as a finite number (NaN for an empty cell when
  // `empty_is_nan`), a whole number, or an unsigned 64-bit one. Throw std::invalid_argument
  // naming the file, the line and the column.
  double number(std::size_t row, std::size_t column, bool empty_is_nan = false) const;
  std::int64_t whole(std::size_t row, std::size_t column) const;
  std::uint64_t unsigned64(std::size_t row, std::size_t column) const;
};

// Reads `file`, whose first line must be `columns` joined by commas, each further line one
// cell per column. With `live`, a last line without its newline (still being written) is
// left out. Throws std::invalid_argument naming the file and the line.
CsvRows read_csv_rows(const std::filesystem::path& file, std::span<const std::string_view> columns,
                      bool live);

// The columns joined by commas (the header line).
std::string csv_header(std::span<const std::string_view> columns);

}  // namespace fragaria::rl
