// The proof that the task is solvable: the scripted DLS-IK picker, acting only through
// the action interface, clears scenes/four.toml in at least 18 of 20 seeded resets.
#include "sim/scripted_policy.h"

#include <gtest/gtest.h>

#include <string>

#include "sim/scene_file.h"

namespace fragaria::sim {
namespace {

TEST(ScriptedPolicy, PicksEveryTargetOfFourInEighteenOfTwenty) {
  const SceneSpec spec = load_scene(std::string(FRAGARIA_SOURCE_DIR) + "/scenes/four.toml");
  PickingEnv env(spec, EnvParams{});
  ScriptedPolicy policy(env);
  int successes = 0;
  std::vector<float> action(env.action_size());
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::vector<float> obs = env.reset(seed);
    const StepResult* r = nullptr;
    do {
      policy.act(obs, action);
      r = &env.step(action);
      obs = r->observation;
    } while (!r->terminated && !r->truncated);
    EXPECT_LE(r->step_index, 500);
    if (r->success) {
      ++successes;
      EXPECT_EQ(r->picked_total, 4);
      EXPECT_TRUE(r->final_grasp_correct);
    }
  }
  EXPECT_GE(successes, 18);
}

}  // namespace
}  // namespace fragaria::sim
