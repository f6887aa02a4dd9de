// A run's configuration: the layers (defaults < the scene's task sections < --config <
// --set), the one validator that every way in reaches with the same message, the rules that
// make start, live changes and resume agree, and the reference page docs/settings.md.
#include "rl/experiment/experiment_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/input/input_error.h"
#include "rl/experiment/binary_io.h"
#include "rl/experiment/live_params.h"
#include "rl/experiment/trainer.h"
#include "sim/scene_file.h"
#include "tests/sim/scene_test_util.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;
using sim::testing::TempDir;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string four_toml() { return slurp(fs::path(FRAGARIA_SOURCE_DIR) / "scenes/four.toml"); }

std::string refusal(const ConfigSources& sources) {
  try {
    resolve_config(sources);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ResolveConfig, LayersOverrideInOrder) {
  TempDir dir;
  const fs::path scene = dir.write(
      "s.toml", four_toml() + "\n[reward]\ndelta1 = 7.0\ndelta2 = 8.0\n\n[grasp]\ngrasp_radius_m = 0.05\n");
  ConfigSources sources;
  sources.assignments = {{"train.scene", scene.string(), "--scene"}};
  ExperimentConfig c = resolve_config(sources);
  EXPECT_EQ(c.env.reward.delta1, 7.0);  // the scene over the defaults
  EXPECT_EQ(c.env.reward.delta2, 8.0);
  EXPECT_EQ(c.env.reward.delta3, 20.0);  // the default: the scene does not say
  EXPECT_EQ(c.env.grasp.grasp_radius_m, 0.05);
  sources.config_file = dir.write("c.toml", "[reward]\ndelta2 = 9.0\n");
  c = resolve_config(sources);
  EXPECT_EQ(c.env.reward.delta2, 9.0);  // --config over the scene
  EXPECT_EQ(c.env.reward.delta1, 7.0);
  sources.assignments.push_back({"reward.delta2", "10", "--set"});
  c = resolve_config(sources);
  EXPECT_EQ(c.env.reward.delta2, 10.0);  // --set over --config
  // The scene may be named by any layer: its sections still sit just above the defaults.
  ConfigSources named;
  named.config_file = dir.write("n.toml", "[train]\nscene = \"" + scene.string() + "\"\n");
  named.assignments = {{"reward.delta1", "6", "--set"}};
  c = resolve_config(named);
  EXPECT_EQ(c.env.reward.delta1, 6.0);
  EXPECT_EQ(c.env.reward.delta2, 8.0);
  // The variant's flags follow train.algo.
  EXPECT_TRUE(c.agent.gfwn.enabled);
  named.assignments.push_back({"train.algo", "tqc", "--algo"});
  EXPECT_FALSE(resolve_config(named).agent.gfwn.enabled);
}

// The same bad value, from every way in, refused with the same words after the origin.
TEST(OneValidator, EveryWayInRefusesTheSameValueWithTheSameMessage) {
  TempDir dir;
  const std::string same = "reward.delta1 = -5.0: expected 0 to 10000";
  // --config FILE
  ConfigSources config;
  config.config_file = dir.write("c.toml", "[train]\nepochs = 2\n\n[reward]\ndelta1 = -5\n");
  EXPECT_EQ(refusal(config), config.config_file.string() + ":5: " + same);
  // --set
  ConfigSources set;
  set.assignments = {{"reward.delta1", "-5", "--set"}};
  EXPECT_EQ(refusal(set), "--set: " + same);
  // The scene's [reward]: `scene check` and a run on the scene alike.
  const std::string four = four_toml();
  const fs::path scene = dir.write("s.toml", four + "\n[reward]\ndelta1 = -5.0\n");
  const int line = static_cast<int>(std::count(four.begin(), four.end(), '\n')) + 3;
  const auto problems = sim::scene_file_problems(scene);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].to_string(), scene.string() + ":" + std::to_string(line) + ": " + same);
  ConfigSources on_scene;
  on_scene.assignments = {{"train.scene", scene.string(), "--scene"}};
  EXPECT_NE(refusal(on_scene).find(scene.string() + ":" + std::to_string(line) + ": " + same),
            std::string::npos)
      << refusal(on_scene);
  // A schedule line.
  try {
    check_schedule(ExperimentConfig{}, {{"reward.delta1", "-5", 10, "s.txt:3"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s.txt:3: " + same);
  }
  // The panel's check and a live change while the run trains.
  ExperimentConfig small;
  small.train.steps_per_epoch = 20;
  small.train.epochs = 1;
  small.agent.common.hidden_units = 16;
  small.agent.common.learning_starts = 100;
  small.agent.common.buffer_size = 1000;
  const fs::path run = dir.path() / "run";
  {
    auto trainer = Trainer::create(small, run);
    const auto panel = trainer->check_change("reward.delta1", "-5");
    ASSERT_TRUE(panel);
    EXPECT_EQ(panel->message(), same);
    trainer->param_queue().push({"reward.delta1", "-5", 0, "the TUI"});
    while (trainer->step_once()) {
    }
  }
  EXPECT_NE(slurp(run / "events.jsonl").find("\"message\":\"the TUI at step 0: " + same + "\""),
            std::string::npos)
      << slurp(run / "events.jsonl");
  // Resume: a checkpoint whose configuration holds the value.
  const fs::path ckpt = run / "checkpoint" / "checkpoint.bin";
  BlobFile file = BlobFile::load(ckpt);
  std::string& text = file.blobs["config"];
  const auto at = text.find("delta1 = 100.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "delta1 = -5.0");
  file.save_atomic(ckpt);
  const int config_line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 1;
  try {
    Trainer::resume(run);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), ckpt.string() + ":" + std::to_string(config_line) + ": " + same);
  }
}

// K: the values a run may take live are exactly those it may start (and resume) with.
TEST(OneValidator, StartLiveAndResumeAgreeOnK) {
  const std::string rule =
      "gfwn.groups = 32: expected K dividing agent.hidden_units = 256 and gfwn.norm_groups (0: "
      "K) dividing 256 / K: with norm_groups = 0, K is one of 1, 2, 4, 8, 16; with K = 32, "
      "norm_groups is one of 1, 2, 4, 8";
  ConfigSources start;
  start.assignments = {{"gfwn.groups", "32", "--set"}};
  EXPECT_EQ(refusal(start), "--set: " + rule);
  try {
    check_schedule(ExperimentConfig{}, {{"gfwn.groups", "32", 150, "s.txt:1"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s.txt:1: " + rule);
  }
  try {
    config_from_toml("[gfwn]\ngroups = 32\n", "config.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "config.toml:2: " + rule);
  }
  // What is accepted live is accepted at the start and on resume.
  for (const char* k : {"1", "2", "4", "8", "16"}) {
    EXPECT_NO_THROW(check_schedule(ExperimentConfig{}, {{"gfwn.groups", k, 1, "s"}})) << k;
    EXPECT_EQ(config_from_toml(std::string("[gfwn]\ngroups = ") + k + "\n", "c").agent.gfwn.groups,
              std::stoi(k));
  }
  // norm_groups set apart from K widens the choice the same way everywhere.
  ConfigSources apart;
  apart.assignments = {{"gfwn.groups", "32", "--set"}, {"gfwn.norm_groups", "2", "--set"}};
  EXPECT_EQ(resolve_config(apart).agent.gfwn.groups, 32);
}

TEST(OneValidator, SizesAreBoundedByThisMachinesMemory) {
  ConfigSources huge;
  huge.assignments = {{"agent.hidden_units", "100000000", "--set"}};
  EXPECT_EQ(refusal(huge),
            "--set: agent.hidden_units = 100000000: expected 1 to 4096 (wider layers would not "
            "fit in this machine's memory)");
  ConfigSources deep;
  deep.assignments = {{"agent.hidden_units", "4096", "--set"}, {"agent.hidden_layers", "32", "--set"}};
  const std::string m = refusal(deep);
  // By hand: 31 products of 4096 x 4096 per network dominate; the actor (weights, gradients,
  // Adam's two moments: 4 copies) and two critics with targets (5 copies each) hold
  // 4 x 520.2M + 5 x 1040.6M = 7.28G floats = 27.1 GiB; one update's activations 2.5 GiB
  // (4 x 256 x 4096 x 32 x 5 floats), the buffer 0.1 GiB: about 29.8 GiB.
  EXPECT_EQ(m.find("--set: agent.hidden_units = 4096: expected a run that fits this machine's "
                   "memory: about 29.8 GiB (replay buffer 0.1 GiB, networks 27.1 GiB, one update "
                   "2.5 GiB) of "),
            0u)
      << m;
  EXPECT_NE(m.find("GiB installed"), std::string::npos) << m;
  ConfigSources fits;
  fits.assignments = {{"agent.hidden_units", "1024", "--set"}};
  EXPECT_EQ(refusal(fits), "accepted");
}

TEST(OneValidator, NumbersAreDecimalOrScientific) {
  for (const char* bad : {"0x10", "inf", "nan", "1e", "3,5"}) {
    ConfigSources s;
    s.assignments = {{"agent.learning_rate", bad, "--set"}};
    EXPECT_EQ(refusal(s), std::string("--set: agent.learning_rate = '") + bad +
                              "': expected a number (decimal or scientific notation, e.g. 80 or "
                              "1e-3)")
        << bad;
  }
  ConfigSources ok;
  ok.assignments = {{"agent.learning_rate", "1e-3", "--set"}, {"agent.buffer_size", "1e5", "--set"}};
  const ExperimentConfig c = resolve_config(ok);
  EXPECT_EQ(c.agent.common.learning_rate, 1e-3);
  EXPECT_EQ(c.agent.common.buffer_size, 100000);
}

// docs/settings.md is the generator's output (`fragaria train --list-settings` prints it).
TEST(SettingsReference, TheDocumentMatchesTheDeclarations) {
  const std::string page = settings_reference();
  EXPECT_EQ(slurp(fs::path(FRAGARIA_SOURCE_DIR) / "docs/settings.md"), page)
      << "docs/settings.md is out of date: regenerate it with "
         "`build/app/fragaria train --list-settings > docs/settings.md`";
  EXPECT_NE(page.find("| `gfwn.groups` | `4` | 1 to 4096 |  | yes | tqc+gfwn, drfw-tqc |"),
            std::string::npos);
  EXPECT_NE(page.find("| `tqc.target_entropy` | `-7.0` | -1000 to 1000 |  | yes | tqc, tqc+dl2, "
                      "tqc+gfwn, drfw-tqc when tqc.auto_target_entropy = false |"),
            std::string::npos);
  EXPECT_NE(page.find("| `grasp.grasp_radius_m` | `0.08` | above 0 and at most 1 | m | yes | all |"),
            std::string::npos);
}

}  // namespace
}  // namespace fragaria::rl
