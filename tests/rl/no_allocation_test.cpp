// "No allocation inside an update after the first one": every malloc of this process is
// counted (glibc lets the executable interpose malloc), and updates and single-observation
// actions after the first must not call it, on one thread and on two (the helper thread is
// made at the first update).
#include "rl/agents/agent.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}

namespace fragaria::rl::agents {
namespace {

TEST(NoAllocation, UpdatesAndActionsAfterTheFirst) {
  for (int threads : {1, 2})
  for (const auto& variant : variant_names()) {
    set_num_threads(threads);
    AgentConfig c = config_for_variant(variant);  // the paper's networks and batch
    c.ddpg.noise = "ou";
    auto agent = make_agent(variant, 10, 7, Eigen::VectorXf::Constant(7, -0.5f),
                            Eigen::VectorXf::Constant(7, 0.5f), c, 1);
    ReplayBuffer buffer(1000, 10, 7, 2);
    float obs[10] = {}, action[7] = {}, next[10] = {};
    for (int i = 0; i < 300; ++i) {
      obs[i % 10] = 0.01f * i;
      buffer.add(obs, action, -1.0f, next, false);
    }
    agent->update(buffer, 300);
    agent->act(obs, action, false);
    agent->act(obs, action, true);
    const long before = g_allocations.load();
    for (int i = 0; i < 3; ++i) {
      agent->update(buffer, 301 + i);
      agent->act(obs, action, false);
      agent->act(obs, action, true);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << variant << ", " << threads << " threads";
  }
}

}  // namespace
}  // namespace fragaria::rl::agents
