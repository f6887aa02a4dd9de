// A persistent team of threads for the independent tasks of one phase of an update.
//
// run(count, task) calls task(0) ... task(count - 1), each exactly once, on whichever thread
// claims it first (the calling thread takes part), and returns when all have finished: one
// synchronisation per phase. Tasks are claimed in increasing order. Between phases the helper
// threads poll for 200 us (the gaps inside an update are shorter), then sleep (futex); a
// helper that wakes late finds the tasks already taken and goes back to sleep, so a helper
// descheduled by another process costs the caller at most the task it is running, never a
// whole phase. Results do not depend on which thread ran which task as long as each task
// writes only its own outputs.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <vector>

namespace fragaria::rl::nn {

class Workers {
 public:
  /// threads >= 1: the calling thread and threads - 1 helpers. Throws std::invalid_argument
  /// for threads < 1.
  explicit Workers(int threads = 1);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  int threads() const { return static_cast<int>(helpers_.size()) + 1; }
  /// false: the coming phases run on the calling thread alone and the helpers stay asleep;
  /// true (the default): the helpers take part. The same results either way. Not while a
  /// phase runs.
  void set_helpers_active(bool active) { helpers_active_ = active; }
  bool helpers_active() const { return helpers_active_ && !helpers_.empty(); }

  template <class Task>
  void run(int count, Task&& task) {
    using T = std::remove_reference_t<Task>;
    run_erased(count, &task, [](void* t, int i) { (*static_cast<T*>(t))(i); });
  }

 private:
  using Call = void (*)(void*, int);
  void run_erased(int count, void* task, Call call);
  // Claims and runs tasks of the current phase until none is left.
  void work();
  void helper_loop();

  std::vector<std::thread> helpers_;
  bool helpers_active_ = true;
  // The phase: its task and count (written before `ticket_` is published), the tickets
  // (phase number in the high 32 bits, tasks not yet claimed in the low 32) and the count of
  // finished tasks. `wake_` is what sleeping helpers wait on.
  void* task_ = nullptr;
  Call call_ = nullptr;
  int count_ = 0;
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<std::uint32_t> finished_{0};
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace fragaria::rl::nn
