// The run directory's lock: one writer at a time, the second refused naming the first.
#include "rl/rundir/run_lock.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "sim/input/input_error.h"

namespace fragaria::rl {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("fragaria-lock-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string refusal(const fs::path& dir) {
  try {
    RunLock::acquire(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "acquired";
}

TEST(RunLock, ASecondHolderIsRefusedUntilTheFirstLetsGo) {
  const fs::path dir = scratch();
  EXPECT_EQ(run_lock_holder(dir), 0);
  {
    const RunLock lock = RunLock::acquire(dir);
    EXPECT_TRUE(lock.held());
    EXPECT_EQ(run_lock_holder(dir), ::getpid());
    EXPECT_EQ(refusal(dir), dir.string() + ": is being written by process " +
                                std::to_string(::getpid()) + ", which holds its lock " +
                                (dir / ".lock").string() +
                                "; wait for it to end, or stop it, before training this run");
  }
  EXPECT_EQ(run_lock_holder(dir), 0);  // released with its holder
  EXPECT_EQ(refusal(dir), "acquired");
  fs::remove_all(dir);
}

TEST(RunLock, AnotherProcessIsRefusedAndTheLockEndsWithItsHolder) {
  const fs::path dir = scratch();
  int ready[2], done[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(done), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const RunLock lock = RunLock::acquire(dir);
    char c = 1;
    (void)!::write(ready[1], &c, 1);
    (void)!::read(done[0], &c, 1);  // hold it until the parent has tried
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_EQ(run_lock_holder(dir), child);
  EXPECT_NE(refusal(dir).find("is being written by process " + std::to_string(child)),
            std::string::npos);
  (void)!::write(done[1], &c, 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  // The holder ended (here by exiting; a killed one the same): the run can be taken again.
  EXPECT_EQ(run_lock_holder(dir), 0);
  EXPECT_EQ(refusal(dir), "acquired");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
