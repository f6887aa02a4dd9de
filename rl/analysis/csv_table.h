// A CSV file read whole: header and raw cells, with numeric access by column
// name. Errors name the file, the line and the column.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl {

struct CsvTable {
  std::filesystem::path path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // raw cells, one vector per data row
  std::vector<int> line_numbers;               // the file line of each row (1 = header)

  // Index of a column, or -1. `aliases` are other accepted spellings.
  int column_index(std::string_view name, std::initializer_list<std::string_view> aliases = {}) const;
  bool has(std::string_view name, std::initializer_list<std::string_view> aliases = {}) const {
    return column_index(name, aliases) >= 0;
  }
  // The finite numbers of one column. Throws std::invalid_argument naming the
  // file, the line (1 = header) and the column when the column is missing or a
  // cell is empty, not a number, NaN or infinite.
  std::vector<double> numbers(std::string_view name,
                              std::initializer_list<std::string_view> aliases = {}) const;
};

// Reads a comma-separated file with a header line. Throws std::invalid_argument
// when the file is missing or unreadable, has no header, or a row has a
// different number of cells than the header.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace fragaria::rl
