// The files of a run directory: whole files written atomically, logs appended
// line by line, and the means to cut a log back to a checkpointed length so a
// resumed run continues exactly where the checkpoint left it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fragaria::rl {

// Writes `content` to `path` via a temporary file in the same folder, flushed
// and fsync'ed, then renamed over `path`. Throws std::runtime_error.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// An append-only text log (CSV or JSON lines). Each line is written whole and
// flushed. `bytes()` is what a checkpoint records; `open_at(path, bytes)` cuts a
// log back to that length on resume.
class AppendLog {
 public:
  AppendLog() = default;
  ~AppendLog();
  AppendLog(const AppendLog&) = delete;
  AppendLog& operator=(const AppendLog&) = delete;
  AppendLog(AppendLog&& other) noexcept { *this = std::move(other); }
  AppendLog& operator=(AppendLog&& other) noexcept;

  // Creates (or empties) the file and writes `header` (with a newline) if not empty.
  static AppendLog create(const std::filesystem::path& path, std::string_view header);
  // Opens an existing log and truncates it to `bytes`.
  static AppendLog open_at(const std::filesystem::path& path, std::uint64_t bytes);

  void write_line(std::string_view line);
  void write(std::string_view bytes);  // as they are (a binary record), flushed
  void sync();  // fsync: the lines so far survive a crash
  std::uint64_t bytes() const { return bytes_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  std::uint64_t bytes_ = 0;
};

// Shortest decimal text that reads back to the same double ("nan"/"inf" as strings).
std::string format_number(double v);

// Checks before a run starts that `dir` can hold it: refuses a directory that
// exists (unless `allow_existing`), cannot be created or written, or whose
// file system has less free space than `needed_bytes`. Throws
// std::invalid_argument naming the directory and the reason.
void check_output_directory(const std::filesystem::path& dir, bool allow_existing,
                            std::uint64_t needed_bytes);

}  // namespace fragaria::rl
