// The phase team of an update (see workers.h).
#include "rl/nn/workers.h"

#include <stdexcept>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace fragaria::rl::nn {

namespace {

// A few microseconds of polling before sleeping: the serial steps between the phases of an
// update are about that long, and a futex wake-up costs more.
constexpr int kSpins = 400;

inline void relax() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}

constexpr std::uint64_t kLow = 0xFFFFFFFFull;

}  // namespace

Workers::Workers(int threads) {
  if (threads < 1)
    throw std::invalid_argument("threads = " + std::to_string(threads) + ": expected at least 1");
  for (int i = 1; i < threads; ++i) helpers_.emplace_back([this] { helper_loop(); });
}

Workers::~Workers() {
  stop_.store(true, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_all();
  for (auto& t : helpers_) t.join();
}

void Workers::run_erased(int count, void* task, Call call) {
  if (count <= 0) return;
  if (helpers_.empty()) {
    for (int i = 0; i < count; ++i) call(task, i);
    return;
  }
  task_ = task;
  call_ = call;
  count_ = count;
  finished_.store(0, std::memory_order_relaxed);
  const std::uint64_t phase = (ticket_.load(std::memory_order_relaxed) >> 32) + 1;
  ticket_.store((phase << 32) | static_cast<std::uint64_t>(count), std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_all();
  work();
  // Wait for the tasks that helpers are still running.
  std::uint32_t done = finished_.load(std::memory_order_acquire);
  for (int s = 0; s < kSpins && done != static_cast<std::uint32_t>(count); ++s) {
    relax();
    done = finished_.load(std::memory_order_acquire);
  }
  while (done != static_cast<std::uint32_t>(count)) {
    finished_.wait(done, std::memory_order_acquire);
    done = finished_.load(std::memory_order_acquire);
  }
}

void Workers::work() {
  std::uint64_t t = ticket_.load(std::memory_order_acquire);
  while ((t & kLow) != 0) {
    if (!ticket_.compare_exchange_weak(t, t - 1, std::memory_order_acq_rel,
                                       std::memory_order_acquire))
      continue;
    // The claim succeeded, so this phase cannot end before the task is counted: its task,
    // call and count stay valid until then.
    const int count = count_;
    call_(task_, count - static_cast<int>(t & kLow));
    if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 ==
        static_cast<std::uint32_t>(count))
      finished_.notify_one();
    t = ticket_.load(std::memory_order_acquire);
  }
}

void Workers::helper_loop() {
  // 0, the value at construction: a phase that began before this thread ran is not missed.
  std::uint32_t seen = 0;
  for (;;) {
    for (int s = 0; s < kSpins && wake_.load(std::memory_order_acquire) == seen; ++s) relax();
    wake_.wait(seen, std::memory_order_acquire);
    seen = wake_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    work();
  }
}

}  // namespace fragaria::rl::nn
