// The lock of a run directory: the one process that writes a run (a trainer, started or
// resumed, from `train`, the TUI or a sweep) holds it for as long as it runs, so that a
// second one is refused before it reads or writes anything. An flock(2) on the run's
// .lock file, which holds the holder's process id; the kernel lets go of it when the
// process ends, however it ends, so a killed trainer leaves no stale lock.
#pragma once

#include <filesystem>

#include "rl/rundir/layout.h"

namespace fragaria::rl {

class RunLock {
 public:
  RunLock() = default;
  // Takes the lock of `run_dir` (which must exist). Throws
  // InputError "DIR: is being written by process PID (...)" when another process holds it,
  // std::runtime_error when the lock file cannot be made.
  static RunLock acquire(const std::filesystem::path& run_dir);
  ~RunLock();
  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// The process id written in `run_dir`'s lock file while a process holds it; 0 when no
// process holds it (the file absent or its lock free).
long run_lock_holder(const std::filesystem::path& run_dir);

}  // namespace fragaria::rl
