#include "rl/rundir/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace fs = std::filesystem;

namespace {

long read_pid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  return n > 0 ? std::strtol(buf, nullptr, 10) : 0;
}

}  // namespace

RunLock RunLock::acquire(const fs::path& run_dir) {
  const fs::path file = run_dir / kLockFile;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error(file.string() + ": cannot open the run's lock: " +
                             std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const long holder = read_pid(fd);
    ::close(fd);
    if (err == EWOULDBLOCK) {
      throw InputError(run_dir.string() + ": is being written by process " +
                       (holder > 0 ? std::to_string(holder) : std::string("(unknown)")) +
                       ", which holds its lock " + file.string() +
                       "; wait for it to end, or stop it, before training this run");
    }
    throw std::runtime_error(file.string() + ": cannot lock: " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(file.string() + ": cannot write the run's lock: " +
                             std::strerror(err));
  }
  RunLock lock;
  lock.fd_ = fd;
  return lock;
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

RunLock::RunLock(RunLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

RunLock& RunLock::operator=(RunLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

long run_lock_holder(const fs::path& run_dir) {
  const fs::path file = run_dir / kLockFile;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long holder = 0;
  if (::flock(fd, LOCK_SH | LOCK_NB) == 0) {
    ::flock(fd, LOCK_UN);
  } else {
    holder = read_pid(fd);
  }
  ::close(fd);
  return holder;
}

}  // namespace fragaria::rl
