// The phase team of an update (see workers.h).
#include "rl/nn/workers.h"

#include <chrono>
#include <stdexcept>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace fragaria::rl::nn {

namespace {

// How long a thread polls before it sleeps. Waking a sleeping thread took 100 to 300 us on
// the project's virtual machines (the idle vCPU is descheduled by the host), against the
// 20 to 50 us serial steps between the phases of an update and the few hundred us by which
// the two tasks of a phase can differ; 400 pauses (7 us there) slept at almost every phase
// and made the helper late by 100 to 230 us per phase (docs/performance.md, "Two threads,
// again").
constexpr auto kSpinTime = std::chrono::microseconds(200);

inline void relax() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}

// Polls `done()` for up to kSpinTime; true if it became true.
template <class Done>
bool spin_until(Done done) {
  const auto until = std::chrono::steady_clock::now() + kSpinTime;
  for (;;) {
    for (int s = 0; s < 16; ++s) {
      if (done()) return true;
      relax();
    }
    if (std::chrono::steady_clock::now() >= until) return done();
  }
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
  if (!helpers_active()) {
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
  std::uint32_t done = 0;
  spin_until([&] {
    done = finished_.load(std::memory_order_acquire);
    return done == static_cast<std::uint32_t>(count);
  });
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
    spin_until([&] { return wake_.load(std::memory_order_acquire) != seen; });
    wake_.wait(seen, std::memory_order_acquire);
    seen = wake_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    work();
  }
}

}  // namespace fragaria::rl::nn
