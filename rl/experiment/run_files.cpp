#include "rl/experiment/run_files.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const fs::path& path, std::string_view what) {
  throw std::runtime_error(path.string() + ": " + std::string(what) + ": " + std::strerror(errno));
}

void fsync_directory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}
}  // namespace

void write_file_atomic(const fs::path& path, std::string_view content) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(tmp, "cannot create");
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(tmp, "cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail(tmp, "cannot flush");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    fail(path, "cannot rename into place");
  }
  fsync_directory(path.parent_path());
}

AppendLog::~AppendLog() {
  if (file_) std::fclose(file_);
}

AppendLog& AppendLog::operator=(AppendLog&& other) noexcept {
  if (this != &other) {
    if (file_) std::fclose(file_);
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
    bytes_ = other.bytes_;
  }
  return *this;
}

AppendLog AppendLog::create(const fs::path& path, std::string_view header) {
  AppendLog log;
  log.path_ = path;
  log.file_ = std::fopen(path.c_str(), "wb");
  if (!log.file_) fail(path, "cannot create");
  if (!header.empty()) log.write_line(header);
  return log;
}

AppendLog AppendLog::open_at(const fs::path& path, std::uint64_t bytes) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(path.string() + ": missing log file of the run");
  if (size < bytes) {
    throw InputError(path.string() + ": shorter (" + std::to_string(size) +
                                " bytes) than its checkpoint records (" + std::to_string(bytes) +
                                ")");
  }
  fs::resize_file(path, bytes);
  AppendLog log;
  log.path_ = path;
  log.file_ = std::fopen(path.c_str(), "ab");
  if (!log.file_) fail(path, "cannot open");
  log.bytes_ = bytes;
  return log;
}

void AppendLog::write_line(std::string_view line) {
  if (!file_) throw std::logic_error("AppendLog: not open");
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
      std::fputc('\n', file_) == EOF || std::fflush(file_) != 0) {
    fail(path_, "cannot append");
  }
  bytes_ += line.size() + 1;
}

void AppendLog::write(std::string_view bytes) {
  if (!file_) throw std::logic_error("AppendLog: not open");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() ||
      std::fflush(file_) != 0) {
    fail(path_, "cannot append");
  }
  bytes_ += bytes.size();
}

void AppendLog::sync() {
  if (file_) {
    std::fflush(file_);
    ::fsync(::fileno(file_));
  }
}

std::string format_number(double v) {
  if (std::isnan(v)) return "\"nan\"";
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, result.ptr);
}

void check_output_directory(const fs::path& dir, bool allow_existing, std::uint64_t needed_bytes) {
  std::error_code ec;
  const std::string name = dir.string();
  if (fs::exists(dir, ec) && !allow_existing) {
    throw InputError(name +
                                ": already exists (choose another --out, or --resume it)");
  }
  const bool existed = fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw InputError(name + ": cannot create directory: " + ec.message());
  // A refused directory that this check created is removed again.
  auto refuse = [&](const std::string& why) {
    if (!existed) fs::remove_all(dir, ec);
    throw InputError(name + ": " + why);
  };
  const fs::path probe = dir / ".write-test";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    refuse(std::string("cannot write there: ") + std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  struct statvfs st{};
  if (::statvfs(dir.c_str(), &st) == 0) {
    const std::uint64_t free_bytes = static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
    if (free_bytes < needed_bytes) {
      refuse("only " + std::to_string(free_bytes >> 20) + " MiB free, the run needs about " +
             std::to_string(needed_bytes >> 20) + " MiB");
    }
  }
}

}  // namespace fragaria::rl
