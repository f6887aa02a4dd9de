// The phase team: every task runs exactly once per phase, on some thread, and a phase ends
// only when all of its tasks have finished; many short phases in a row (the helper waking
// late, or not at all before the caller has done everything) lose and repeat nothing.
#include "rl/nn/workers.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace fragaria::rl::nn {
namespace {

TEST(Workers, EveryTaskOnceAndThePhaseWaitsForAll) {
  for (int threads : {1, 2, 3}) {
    Workers workers(threads);
    EXPECT_EQ(workers.threads(), threads);
    for (int count : {0, 1, 2, 7, 64}) {
      std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
      workers.run(count, [&](int i) {
        // Uneven task lengths, so that the threads interleave.
        if (i % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
        runs[static_cast<std::size_t>(i)].fetch_add(1);
      });
      // run() returned: every task has finished.
      for (int i = 0; i < count; ++i)
        EXPECT_EQ(runs[static_cast<std::size_t>(i)].load(), 1) << threads << " threads, task " << i;
    }
  }
}

TEST(Workers, TwoThreadsShareTheTasksOfALongPhase) {
  Workers workers(2);
  std::vector<std::thread::id> who(8);
  workers.run(8, [&](int i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    who[static_cast<std::size_t>(i)] = std::this_thread::get_id();
  });
  const std::set<std::thread::id> threads(who.begin(), who.end());
  EXPECT_EQ(threads.size(), 2u);  // 8 tasks of 5 ms: the helper wakes and takes some
  EXPECT_TRUE(threads.count(std::this_thread::get_id()));
}

TEST(Workers, ManyShortPhasesLoseNothing) {
  Workers workers(2);
  std::vector<int> sums(3);
  long total = 0;
  for (int phase = 0; phase < 20000; ++phase) {
    const int count = 1 + phase % 3;
    workers.run(count, [&](int i) { sums[static_cast<std::size_t>(i)] = phase + i; });
    for (int i = 0; i < count; ++i) total += sums[static_cast<std::size_t>(i)] - phase;
  }
  // Phase p adds 0 + 1 + ... + (count - 1): over 20000 phases, 6666 of each count 2 and 3.
  EXPECT_EQ(total, 6667L * 0 + 6667L * 1 + 6666L * 3);
}

TEST(Workers, RejectsNoThreads) {
  EXPECT_THROW(Workers(0), std::invalid_argument);
}

}  // namespace
}  // namespace fragaria::rl::nn
