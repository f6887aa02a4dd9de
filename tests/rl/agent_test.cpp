// The agent interface: variants, determinism, exact save/load, transfer, live changes.
#include "rl/agents/agent.h"

#include "rl/agents/soft_agent.h"
#include "rl/nn/team_choice.h"
#include "tests/rl/control_tasks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fragaria::rl::agents {
namespace {

AgentConfig small(std::string_view variant) {
  AgentConfig c = config_for_variant(variant);
  c.common.hidden_units = 32;
  c.common.batch_size = 16;
  c.common.learning_starts = 10;
  return c;
}

std::unique_ptr<Agent> make(std::string_view variant, const AgentConfig& c, std::uint64_t seed) {
  return make_agent(variant, 3, 2, Eigen::VectorXf::Constant(2, -2.0f),
                    Eigen::VectorXf::Constant(2, 2.0f), c, seed);
}

ReplayBuffer filled_buffer(int n, std::uint64_t seed) {
  ReplayBuffer buffer(1000, 3, 2, seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  for (int i = 0; i < n; ++i) {
    const float o[3] = {normal(rng), normal(rng), normal(rng)};
    const float a[2] = {normal(rng), normal(rng)};
    const float n2[3] = {normal(rng), normal(rng), normal(rng)};
    buffer.add(o, a, normal(rng), n2, i % 7 == 0);
  }
  return buffer;
}

std::string bytes(const Agent& agent) {
  std::ostringstream out;
  agent.save(out);
  return out.str();
}

// Runs k updates and k acts, returning everything observable as text.
std::string run(Agent& agent, const ReplayBuffer& buffer, int k, std::int64_t first_step) {
  std::ostringstream log;
  log.precision(9);
  const float obs[3] = {0.1f, -0.2f, 0.3f};
  float action[2];
  for (int i = 0; i < k; ++i) {
    const UpdateStats s = agent.update(buffer, first_step + i);
    agent.act(obs, action, false);
    log << s.critic_loss << ' ' << s.actor_loss << ' ' << s.alpha << ' ' << s.dl2_term << ' '
        << action[0] << ' ' << action[1] << '\n';
  }
  return log.str();
}

TEST(Variants, NamesFlagsAndUnknown) {
  EXPECT_EQ(variant_names().size(), 6u);
  EXPECT_TRUE(config_for_variant("drfw-tqc").gfwn.enabled);
  EXPECT_TRUE(config_for_variant("drfw-tqc").dl2.enabled);
  EXPECT_TRUE(config_for_variant("tqc+gfwn").gfwn.enabled);
  EXPECT_FALSE(config_for_variant("tqc+gfwn").dl2.enabled);
  EXPECT_TRUE(config_for_variant("tqc+dl2").dl2.enabled);
  EXPECT_FALSE(config_for_variant("tqc").gfwn.enabled);
  // Defaults that the paper ran.
  const AgentConfig c = config_for_variant("tqc");
  EXPECT_EQ(c.common.batch_size, 256);
  EXPECT_EQ(c.common.hidden_layers, 4);
  EXPECT_EQ(c.tqc.n_quantiles, 25);
  EXPECT_EQ(c.gfwn.groups, 4);
  EXPECT_DOUBLE_EQ(c.ddpg.learning_rate, 1e-3);
  try {
    make("td3", small("tqc"), 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drfw-tqc"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("td3"), std::string::npos) << e.what();
  }
  AgentConfig bad = small("tqc");
  bad.common.gamma = 1.5;
  EXPECT_THROW(make("tqc", bad, 1), std::invalid_argument);
}

TEST(Agent, ActionsStayInTheBox) {
  for (const auto& variant : variant_names()) {
    auto agent = make(variant, small(variant), 3);
    const float obs[3] = {5.0f, -5.0f, 1.0f};
    float action[2];
    for (int i = 0; i < 50; ++i) {
      agent->act(obs, action, i % 2 == 0);
      EXPECT_LE(std::abs(action[0]), 2.0f);
      agent->random_action(action);
      EXPECT_LE(std::abs(action[1]), 2.0f);
    }
  }
}

TEST(Agent, SameSeedSameResultsDifferentSeedDifferent) {
  set_num_threads(1);
  for (const auto& variant : variant_names()) {
    ReplayBuffer b1 = filled_buffer(100, 5), b2 = filled_buffer(100, 5), b3 = filled_buffer(100, 5);
    auto a1 = make(variant, small(variant), 7), a2 = make(variant, small(variant), 7),
         a3 = make(variant, small(variant), 8);
    EXPECT_EQ(run(*a1, b1, 5, 100), run(*a2, b2, 5, 100)) << variant;
    EXPECT_TRUE(bytes(*a1) == bytes(*a2)) << variant;
    EXPECT_NE(run(*a1, b1, 5, 105), run(*a3, b3, 5, 100)) << variant;
    EXPECT_EQ(a1->update_count(), 10);
  }
}

TEST(Agent, ResultsDoNotDependOnTheThreadCount) {
  // The paper's batch (256): the parts of every phase are full-sized, and two threads share
  // them; the results must be the same bits as on one thread.
  for (const auto& variant : variant_names()) {
    AgentConfig c = small(variant);
    c.common.batch_size = 256;
    std::string logs[2], states[2];
    for (int threads : {1, 2}) {
      set_num_threads(threads);
      ReplayBuffer buffer = filled_buffer(300, 31);
      auto agent = make(variant, c, 32);
      logs[threads - 1] = run(*agent, buffer, 6, 1000);
      states[threads - 1] = bytes(*agent);
    }
    set_num_threads(1);
    EXPECT_EQ(logs[0], logs[1]) << variant;
    EXPECT_TRUE(states[0] == states[1]) << variant;
  }
}

TEST(Agent, UpdatesThatSwitchBetweenTeamAndOneThreadGiveTheSameResults) {
  // A 2-thread agent chooses per update whether its helper takes part (rl/nn/team_choice.h):
  // over 100 updates at least one probe window (updates 65 to 80) runs in the other mode, so
  // the run mixes both. The same bits as an agent on one thread, and as a fixed team.
  for (const std::string variant : {"drfw-tqc", "sac"}) {
    AgentConfig c = small(variant);
    c.common.batch_size = 64;
    std::string logs[3], states[3];
    for (int how = 0; how < 3; ++how) {  // one thread, adaptive team, fixed team
      set_num_threads(how == 0 ? 1 : 2);
      ReplayBuffer buffer = filled_buffer(300, 31);
      auto agent = make(variant, c, 32);
      agent->set_adaptive_threads(how != 2);
      logs[how] = run(*agent, buffer, 100, 1000);
      states[how] = bytes(*agent);
      if (how == 1) EXPECT_GE(agent->solo_updates(), nn::TeamChoice::kWindow) << variant;
      if (how != 1) EXPECT_EQ(agent->solo_updates(), 0) << variant;
    }
    set_num_threads(1);
    EXPECT_EQ(logs[0], logs[1]) << variant;
    EXPECT_EQ(logs[0], logs[2]) << variant;
    EXPECT_TRUE(states[0] == states[1]) << variant;
    EXPECT_TRUE(states[0] == states[2]) << variant;
  }
}

TEST(Agent, SaveLoadContinuesBitIdentically) {
  set_num_threads(1);
  for (const auto& variant : variant_names()) {
    AgentConfig c = small(variant);
    c.ddpg.noise = "ou";
    ReplayBuffer buffer = filled_buffer(200, 9);
    auto original = make(variant, c, 11);
    run(*original, buffer, 4, 200);
    std::stringstream agent_file, buffer_file;
    original->save(agent_file);
    buffer.save(buffer_file);
    const std::string expected = run(*original, buffer, 6, 204);

    auto restored = make(variant, c, 999);  // another seed: everything must come from the file
    ReplayBuffer restored_buffer(1000, 3, 2, 12345);
    restored->load(agent_file);
    restored_buffer.load(buffer_file);
    EXPECT_EQ(run(*restored, restored_buffer, 6, 204), expected) << variant;
    EXPECT_TRUE(bytes(*restored) == bytes(*original)) << variant;
  }
}

TEST(Agent, LoadRejectsOtherVariantsShapesAndDamageAndLeavesAgentUntouched) {
  auto tqc = make("tqc", small("tqc"), 1);
  auto sac = make("sac", small("sac"), 1);
  const std::string before = bytes(*sac);
  std::stringstream file(bytes(*tqc));
  EXPECT_THROW(sac->load(file), std::invalid_argument);
  EXPECT_TRUE(bytes(*sac) == before);

  AgentConfig wide = small("tqc");
  wide.common.hidden_units = 64;
  auto wide_tqc = make("tqc", wide, 1);
  std::stringstream file2(bytes(*wide_tqc));
  try {
    tqc->load(file2);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shape"), std::string::npos) << e.what();
  }
  std::string truncated = bytes(*tqc);
  truncated.resize(truncated.size() / 2);
  std::stringstream file3(truncated);
  EXPECT_THROW(tqc->load(file3), std::invalid_argument);
  std::stringstream garbage("not an agent");
  EXPECT_THROW(tqc->load(garbage), std::invalid_argument);
}

TEST(Agent, LiveKChangeRebuildsOnlyGfwnAndSaveLoadContinuesBitIdentically) {
  set_num_threads(1);
  AgentConfig c = small("drfw-tqc");
  ReplayBuffer buffer = filled_buffer(100, 13);
  ReplayBuffer twin_buffer = buffer;  // the buffer's generator is part of the state
  auto agent = make("drfw-tqc", c, 14);
  auto twin = make("drfw-tqc", c, 14);
  run(*agent, buffer, 3, 100);
  run(*twin, twin_buffer, 3, 100);
  auto& soft = dynamic_cast<SoftAgentBase&>(*agent);
  auto snapshot = [](const std::vector<nn::ParamView>& ps) {
    std::map<std::string, nn::Matrix> out;
    for (const auto& p : ps) out[p.name] = *p.value;
    return out;
  };
  const auto actor_before = snapshot(soft.actor_parameters());
  const auto critic_before = snapshot(soft.critic_parameters());
  std::map<std::string, nn::Matrix> moments_before;
  for (std::size_t i = 0; i < soft.actor_optimizer().params().size(); ++i)
    moments_before[soft.actor_optimizer().params()[i].name] = soft.actor_optimizer().exp_avg(i);

  AgentConfig k2 = c;
  k2.gfwn.groups = 2;  // 32 units: groups of 16, GroupNorm with 2 groups (norm_groups 0 = K)
  EXPECT_EQ(agent->apply_live(k2).note, "GFWN layer re-initialised (K 4 -> 2)");
  EXPECT_EQ(agent->config().gfwn.groups, 2);
  EXPECT_EQ(soft.actor_parameters().size(), actor_before.size());
  const auto actor_after = snapshot(soft.actor_parameters());
  int kept = 0, rebuilt = 0;
  for (const auto& [name, value] : actor_after) {
    if (name.rfind("gfwn.", 0) == 0) {
      ++rebuilt;
      if (name == "gfwn.branches.weight") {
        EXPECT_EQ(value.rows(), 32);  // 2 x 16 channels
        EXPECT_NE(value.rows(), actor_before.at(name).rows());
      }
      continue;
    }
    ++kept;
    EXPECT_EQ(value, actor_before.at(name)) << name;
  }
  EXPECT_EQ(rebuilt, 5);
  EXPECT_GT(kept, 4);
  EXPECT_EQ(snapshot(soft.critic_parameters()), critic_before);
  const auto& opt = soft.actor_optimizer();
  for (std::size_t i = 0; i < opt.params().size(); ++i) {
    const std::string& name = opt.params()[i].name;
    if (name.rfind("gfwn.", 0) == 0) {
      EXPECT_EQ(opt.step_count(i), 0) << name;
    } else {
      EXPECT_EQ(opt.step_count(i), 3) << name;
      EXPECT_EQ(opt.exp_avg(i), moments_before.at(name)) << name;
    }
  }
  // The re-initialisation comes from the agent's own generators: the same change on a twin
  // gives the same agent.
  EXPECT_EQ(twin->apply_live(k2).note, "GFWN layer re-initialised (K 4 -> 2)");
  EXPECT_EQ(agent->apply_live(k2).note, "");  // nothing differs any more
  EXPECT_TRUE(bytes(*twin) == bytes(*agent));

  // Resume as the trainer does: an agent built from the saved configuration (K = 2) with
  // another seed, then loaded, continues bit-identically. So does one built with K = 4.
  run(*agent, buffer, 2, 103);
  ReplayBuffer resumed_buffer = buffer, k4_buffer = buffer;
  std::stringstream file(bytes(*agent));
  auto resumed = make("drfw-tqc", agent->config(), 15);
  resumed->load(file);
  EXPECT_EQ(resumed->config().gfwn.groups, 2);
  EXPECT_TRUE(bytes(*resumed) == bytes(*agent));
  std::stringstream file4(bytes(*agent));
  auto from_k4 = make("drfw-tqc", c, 16);
  from_k4->load(file4);
  EXPECT_EQ(from_k4->config().gfwn.groups, 2);
  const std::string expected = run(*agent, buffer, 4, 105);
  EXPECT_EQ(run(*resumed, resumed_buffer, 4, 105), expected);
  EXPECT_EQ(run(*from_k4, k4_buffer, 4, 105), expected);
  EXPECT_TRUE(bytes(*resumed) == bytes(*agent));
  EXPECT_TRUE(agent->parameters_finite());
}

TEST(Agent, LiveNormGroupsChangeKeepsTheWeights) {
  set_num_threads(1);
  AgentConfig c = small("tqc+gfwn");  // K = 4: groups of 8 channels, GroupNorm with 4 groups
  ReplayBuffer buffer = filled_buffer(100, 13);
  AgentConfig two = c;
  two.gfwn.norm_groups = 2;
  // Changed before the first update, the agent is the one built with the value.
  auto built = make("tqc+gfwn", two, 3), changed = make("tqc+gfwn", c, 3);
  const LiveEffect effect = changed->apply_live(two);
  EXPECT_NE(effect.note.find("weights kept"), std::string::npos) << effect.note;
  ReplayBuffer b1 = buffer, b2 = buffer, b3 = buffer;
  const std::string expected = run(*built, b1, 3, 100);
  EXPECT_EQ(run(*changed, b2, 3, 100), expected);
  EXPECT_TRUE(bytes(*changed) == bytes(*built));
  auto plain = make("tqc+gfwn", c, 3);
  EXPECT_NE(run(*plain, b3, 3, 100), expected);
}

TEST(Agent, LiveChangesOfOtherSettingsAreIgnoredOrRefused) {
  set_num_threads(1);
  ReplayBuffer buffer = filled_buffer(100, 21);
  const AgentConfig c = small("drfw-tqc");
  auto agent = make("drfw-tqc", c, 4), reference = make("drfw-tqc", c, 4);
  // The trainer's settings and other algorithms' sections: taken over, no effect.
  AgentConfig ignored = c;
  ignored.common.buffer_size = 77;
  ignored.common.train_freq = 3;
  ignored.ddpg.learning_rate = 0.5;
  ignored.sac.target_entropy = 3.0;
  EXPECT_EQ(agent->apply_live(ignored).note, "");
  EXPECT_EQ(agent->config().common.buffer_size, 77);
  ReplayBuffer copy = buffer;
  EXPECT_EQ(run(*agent, buffer, 3, 100), run(*reference, copy, 3, 100));
  // Settings a running agent cannot take: an internal fault, not bad input.
  for (auto change : std::vector<std::function<void(AgentConfig&)>>{
           [](AgentConfig& x) { x.common.hidden_units = 64; },
           [](AgentConfig& x) { x.common.batch_size = 8; },
           [](AgentConfig& x) { x.common.gamma = 0.9; },
           [](AgentConfig& x) { x.tqc.n_quantiles = 5; },
           [](AgentConfig& x) { x.gfwn.groups = 3; },                          // 32 % 3 != 0
           [](AgentConfig& x) { x.gfwn.groups = 8; },                          // 4 % 8 != 0
           [](AgentConfig& x) { x.gfwn.groups = 2; x.gfwn.norm_groups = 3; }}) {  // 16 % 3
    AgentConfig bad = c;
    change(bad);
    const std::string before = bytes(*agent);
    try {
      agent->apply_live(bad);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      ADD_FAILURE() << "bad input, not an internal fault: " << e.what();
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("apply_live"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(bytes(*agent) == before);
  }
  // Without GFWN, K is only stored.
  auto tqc = make("tqc", small("tqc"), 4);
  AgentConfig k8 = small("tqc");
  k8.gfwn.groups = 8;
  EXPECT_EQ(tqc->apply_live(k8).note, "");
  EXPECT_EQ(tqc->config().gfwn.groups, 8);
}

// Each live setting takes effect: an agent changed live before its first update is the agent
// built with the new value (and differs from one without the change).
struct LiveCase {
  std::string name, variant;
  std::function<void(AgentConfig&)> change;
};

void PrintTo(const LiveCase& c, std::ostream* out) { *out << c.name; }

class LiveSetting : public ::testing::TestWithParam<LiveCase> {};

TEST_P(LiveSetting, TakesEffectAsIfBuiltWithIt) {
  set_num_threads(1);
  const LiveCase& param = GetParam();
  AgentConfig base = small(param.variant);
  base.ddpg.noise = "gaussian";
  AgentConfig changed = base;
  param.change(changed);
  ReplayBuffer buffer = filled_buffer(100, 22);
  auto built = make(param.variant, changed, 5);
  auto live = make(param.variant, base, 5);
  auto unchanged = make(param.variant, base, 5);
  EXPECT_EQ(live->apply_live(changed).note, "");
  ReplayBuffer b1 = buffer, b2 = buffer, b3 = buffer;
  const std::string expected = run(*built, b1, 4, 30000);
  EXPECT_EQ(run(*live, b2, 4, 30000), expected);
  EXPECT_TRUE(bytes(*live) == bytes(*built));
  EXPECT_NE(run(*unchanged, b3, 4, 30000), expected) << "the setting had no effect";
  // And it survives save/load into an agent built from the changed configuration.
  std::stringstream file(bytes(*live));
  auto resumed = make(param.variant, live->config(), 6);
  resumed->load(file);
  ReplayBuffer b4 = b2;
  EXPECT_EQ(run(*resumed, b4, 3, 30004), run(*live, b2, 3, 30004));
}

INSTANTIATE_TEST_SUITE_P(
    Agent, LiveSetting,
    ::testing::Values(
        LiveCase{"tqc_learning_rate", "tqc", [](AgentConfig& c) { c.common.learning_rate = 1e-2; }},
        LiveCase{"sac_learning_rate", "sac", [](AgentConfig& c) { c.common.learning_rate = 1e-2; }},
        LiveCase{"ddpg_learning_rate", "ddpg", [](AgentConfig& c) { c.ddpg.learning_rate = 1e-2; }},
        LiveCase{"tqc_tau", "tqc", [](AgentConfig& c) { c.common.tau = 0.3; }},
        LiveCase{"sac_tau", "sac", [](AgentConfig& c) { c.common.tau = 0.3; }},
        LiveCase{"ddpg_tau", "ddpg", [](AgentConfig& c) { c.common.tau = 0.3; }},
        LiveCase{"tqc_target_entropy", "drfw-tqc",
                 [](AgentConfig& c) {
                   c.tqc.auto_target_entropy = false;
                   c.tqc.target_entropy = 1.5;
                 }},
        LiveCase{"sac_target_entropy", "sac",
                 [](AgentConfig& c) {
                   c.sac.auto_target_entropy = false;
                   c.sac.target_entropy = 1.5;
                 }},
        LiveCase{"dl2_lambda0", "tqc+dl2", [](AgentConfig& c) { c.dl2.lambda0 = 0.5; }},
        LiveCase{"dl2_horizon_steps", "drfw-tqc",
                 [](AgentConfig& c) { c.dl2.horizon_steps = 40000; }},
        LiveCase{"ddpg_noise_sigma", "ddpg", [](AgentConfig& c) { c.ddpg.noise_sigma = 0.4; }}),
    [](const ::testing::TestParamInfo<LiveCase>& info) { return info.param.name; });

TEST(Agent, TransferCopiesNetworksAndAlpha) {
  set_num_threads(1);
  ReplayBuffer buffer = filled_buffer(100, 16);
  auto source = make("drfw-tqc", small("drfw-tqc"), 17);
  run(*source, buffer, 5, 100);
  auto target = make("drfw-tqc", small("drfw-tqc"), 18);
  target->load_networks_from(*source);
  EXPECT_DOUBLE_EQ(target->alpha(), source->alpha());
  const float obs[3] = {0.3f, 0.1f, -0.5f};
  float a1[2], a2[2];
  source->act(obs, a1, true);
  target->act(obs, a2, true);
  EXPECT_EQ(a1[0], a2[0]);
  EXPECT_EQ(a1[1], a2[1]);
  auto sac = make("sac", small("sac"), 1);
  EXPECT_THROW(sac->load_networks_from(*source), std::invalid_argument);
}

TEST(Agent, Dl2Schedule) {
  set_num_threads(1);
  ReplayBuffer buffer = filled_buffer(100, 19);
  auto agent = make("tqc+dl2", small("tqc+dl2"), 20);
  UpdateStats s = agent->update(buffer, 25000);
  EXPECT_DOUBLE_EQ(s.lambda, 0.75e-3);
  EXPECT_GT(s.dl2_term, 0.0);
  AgentConfig c = small("tqc+dl2");
  c.dl2.lambda0 = 2e-3;
  c.dl2.horizon_steps = 50000;
  agent->apply_live(c);
  s = agent->update(buffer, 25000);
  EXPECT_DOUBLE_EQ(s.lambda, 1e-3);
  s = agent->update(buffer, 60000);
  EXPECT_DOUBLE_EQ(s.lambda, 0.0);
  auto plain = make("tqc", small("tqc"), 20);
  EXPECT_EQ(plain->update(buffer, 0).lambda, 0.0);
}

TEST(Agent, TqcFlopCountMatchesTheIssueFigure) {
  // The paper's networks: observation 10, action 7, 4 x 256, batch 256.
  auto agent = make_agent("drfw-tqc", 10, 7, Eigen::VectorXf::Constant(7, -0.5f),
                          Eigen::VectorXf::Constant(7, 0.5f), config_for_variant("drfw-tqc"), 1);
  const double gflop = 2.0 * static_cast<double>(agent->macs_per_update()) / 1e9;
  // 4 actor passes + 6 critic passes of 256 samples: 1.756 GFLOP (PyTorch also computes the
  // critics' weight gradients in the actor step, 1.97). See docs/performance.md.
  EXPECT_GT(gflop, 1.75);
  EXPECT_LT(gflop, 1.76);
}

// The actor's gradient slot 1, as gradient_slot lists it, is what add_gradient_slots adds: an
// optimiser step in two parts with it added gives the parameters of add-then-step, bit for
// bit (with GFWN, whose slots hold five gradients each, and without).
TEST(GaussianActor, GradientSlotListsWhatAddGradientSlotsAdds) {
  for (bool gfwn_on : {false, true}) {
    OffPolicyParams common;
    common.hidden_units = 32;
    common.hidden_layers = 3;
    GfwnParams gfwn;
    gfwn.enabled = gfwn_on;
    std::mt19937_64 rng(4);
    GaussianActor actor(5, 3, common, gfwn, rng);
    actor.set_gradient_slots(2);
    std::mt19937 noise(9);
    std::normal_distribution<float> normal;
    auto random = [&](int rows, int cols) {
      return Matrix(Matrix::NullaryExpr(rows, cols, [&] { return normal(noise); }));
    };
    const Matrix obs = random(40, 5), grad_mean = random(40, 3), grad_log_std = random(40, 3);
    actor.forward(obs);
    actor.prepare_backward();
    actor.backward_rows(grad_mean, grad_log_std, {0, 17}, 0);
    actor.backward_rows(grad_mean, grad_log_std, {17, 40}, 1);
    GaussianActor reference = actor;
    std::vector<ParamView> params = actor.params(), reference_params = reference.params();
    const std::vector<std::vector<Matrix*>> added{actor.gradient_slot(1)};
    ASSERT_EQ(added[0].size(), params.size());
    nn::Adam adam(1e-2), reference_adam(1e-2);
    adam.bind(params);
    reference_adam.bind(reference_params);
    reference.add_gradient_slots();
    reference_adam.step();
    adam.begin_step();
    adam.step_part(1, 2, added);
    adam.step_part(0, 2, added);
    for (std::size_t i = 0; i < params.size(); ++i) {
      EXPECT_EQ(*params[i].grad, *reference_params[i].grad) << params[i].name;
      EXPECT_EQ(*params[i].value, *reference_params[i].value) << params[i].name;
    }
  }
}

// pick() and gather() in parts, in any order, give sample()'s batch and leave the generator
// where sample() leaves it.
TEST(ReplayBuffer, PickAndGatherInPartsIsSample) {
  ReplayBuffer a(50, 2, 1, 8), b(50, 2, 1, 8);
  for (int i = 0; i < 30; ++i) {
    const float o[2] = {static_cast<float>(i), -1.0f * i}, act = 0.5f * i, n[2] = {1.0f + i, 2.0f};
    a.add(o, {&act, 1}, 0.25f * i, n, i % 7 == 0);
    b.add(o, {&act, 1}, 0.25f * i, n, i % 7 == 0);
  }
  Batch expected, got;
  a.sample(20, expected);
  std::vector<std::size_t> picked;
  b.pick(20, picked, got);
  b.gather(picked, 13, 20, got);
  b.gather(picked, 0, 13, got);
  EXPECT_EQ(got.obs, expected.obs);
  EXPECT_EQ(got.actions, expected.actions);
  EXPECT_EQ(got.next_obs, expected.next_obs);
  EXPECT_EQ(got.rewards, expected.rewards);
  EXPECT_EQ(got.terminated, expected.terminated);
  a.sample(5, expected);
  b.sample(5, got);
  EXPECT_EQ(got.obs, expected.obs);
}

// The noise in two steps is fill_standard_normal's, for an odd count (the last pair's sine
// unused) and an even one, and the generator ends in the same state.
TEST(StandardNormal, DrawsThenValuesAreTheFill) {
  for (int cols : {3, 4}) {
    std::mt19937_64 one(21), two(21);
    Matrix expected(7, cols), got(7, cols);
    fill_standard_normal(expected, one);
    std::vector<std::uint64_t> draws;
    draw_standard_normal(got.size(), two, draws);
    EXPECT_EQ(draws.size(), static_cast<std::size_t>(got.size() + 1) / 2 * 2);
    standard_normal_from(draws.data(), got);
    EXPECT_EQ(got, expected);
    EXPECT_EQ(one(), two());
    // Standard normal values: mean about 0, spread about 1, over many.
    Matrix many(1000, 1);
    fill_standard_normal(many, one);
    EXPECT_NEAR(many.mean(), 0.0, 0.1);
    EXPECT_NEAR(std::sqrt(many.array().square().mean()), 1.0, 0.1);
  }
}

TEST(ReplayBuffer, RingSampleSaveLoad) {
  ReplayBuffer buffer(4, 1, 1, 3);
  for (int i = 0; i < 6; ++i) {
    const float o = static_cast<float>(i), a = 10.0f + i, n = 100.0f + i;
    buffer.add({&o, 1}, {&a, 1}, static_cast<float>(-i), {&n, 1}, i == 5);
  }
  EXPECT_EQ(buffer.size(), 4u);
  Batch batch;
  buffer.sample(64, batch);
  std::set<int> seen;
  for (int b = 0; b < 64; ++b) {
    const int i = static_cast<int>(batch.obs(b, 0));
    seen.insert(i);
    EXPECT_GE(i, 2);  // 0 and 1 were overwritten
    EXPECT_EQ(batch.actions(b, 0), 10.0f + i);
    EXPECT_EQ(batch.next_obs(b, 0), 100.0f + i);
    EXPECT_EQ(batch.rewards(b, 0), -i);
    EXPECT_EQ(batch.terminated(b, 0), i == 5 ? 1.0f : 0.0f);
  }
  EXPECT_EQ(seen.size(), 4u);
  std::stringstream file;
  buffer.save(file);
  Batch expected;
  buffer.sample(16, expected);
  ReplayBuffer copy(4, 1, 1, 77);
  copy.load(file);
  Batch got;
  copy.sample(16, got);
  EXPECT_EQ(got.obs, expected.obs);
  ReplayBuffer other_dims(4, 2, 1);
  std::stringstream file2;
  buffer.save(file2);
  EXPECT_THROW(other_dims.load(file2), std::invalid_argument);
  // A larger buffer takes the transitions (the transfer strategy) and appends after them.
  std::stringstream file3;
  buffer.save(file3);
  ReplayBuffer larger(10, 1, 1);
  larger.load(file3);
  EXPECT_EQ(larger.size(), 4u);
}

}  // namespace
}  // namespace fragaria::rl::agents
