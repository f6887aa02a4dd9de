// Every live setting, changed by a schedule at a step before a checkpoint and changed back
// at a step after it, then the run killed and resumed from that checkpoint: the run's files
// are byte for byte those of the same run uninterrupted (the resume's own event aside).
// One parameterised test over every setting the declarations mark live, so a new live
// setting is tested the moment it is declared.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/input/number_text.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/trainer.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string without_resume_lines(const std::string& events) {
  std::istringstream in(events);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("\"type\":\"resume\"") == std::string::npos) out += line + "\n";
  }
  return out;
}

std::vector<std::string> live_keys() {
  std::vector<std::string> out;
  for (const auto& s : describe_settings(ExperimentConfig{})) {
    if (s.live) out.push_back(s.key);
  }
  return out;
}

// Small and fast, with episodes that end inside epochs and a checkpoint each epoch.
ExperimentConfig small() {
  ExperimentConfig c;
  c.train.seed = 11;
  c.train.steps_per_epoch = 40;
  c.train.epochs = 3;
  c.env.max_steps = 30;
  c.agent.common.hidden_units = 32;
  c.agent.common.batch_size = 16;
  c.agent.common.learning_starts = 20;
  c.agent.common.buffer_size = 1000;
  return c;
}

// A run for which `key` applies: the first variant that uses it, with the switch it depends
// on (delta3_on_finger_level for theta_error_weight, auto_target_entropy off for the
// target) turned the way it needs.
ExperimentConfig config_for(const std::string& key) {
  for (const auto& variant : agents::variant_names()) {
    BoundConfig b(small());
    b.config.train.algo = variant;
    finish_config(b);
    const input::SettingInfo& info = b.settings.info(key);
    if (!info.applies_if.empty() && !b.settings.info(info.applies_if).set_by_variant) {
      b.settings.set(info.applies_if, info.applies_if_value ? "true" : "false", "test");
    }
    if (b.settings.not_applicable(key).empty()) return b.config;
  }
  ADD_FAILURE() << key << " applies to no variant";
  return small();
}

// A value other than the current one that a live change accepts.
std::string other_value(const ExperimentConfig& config, const std::string& key) {
  BoundConfig b(config);
  finish_config(b);
  const std::string now = b.settings.get(key);
  std::vector<std::string> candidates;
  for (const auto& s : b.settings.states()) {
    if (s.key == key) candidates = s.choices;
  }
  if (const auto v = input::parse_real(now)) {
    for (double f : {0.5, 2.0, 0.1}) candidates.push_back(input::format_real(*v * f));
    candidates.push_back(input::format_real(*v + 1));
  }
  for (const auto& c : candidates) {
    const auto a = input::parse_real(c), n = input::parse_real(now);
    const bool same = c == now || (a && n && *a == *n);  // "250" is "250.0"
    if (!same && !b.settings.live_problem(key, c, "test")) {
      return c;
    }
  }
  ADD_FAILURE() << key << ": no other value accepted";
  return now;
}

class LiveSettingResume : public ::testing::TestWithParam<std::string> {};

TEST_P(LiveSettingResume, ChangedKilledAndResumedIsByteForByteTheUninterruptedRun) {
  const std::string key = GetParam();
  const ExperimentConfig config = config_for(key);
  BoundConfig start(config);
  finish_config(start);
  const std::string before = start.settings.get(key);
  const std::string changed = other_value(config, key);
  start.settings.set(key, changed, "test");
  const std::string changed_now = start.settings.get(key);  // as the trainer prints it
  // Changed at step 50 (before the checkpoint at 80, so the checkpoint records it), changed
  // back at step 90 (after it: the resumed run applies it again from the schedule).
  const std::vector<ParamChange> schedule{{key, changed, 50, "schedule:1"},
                                          {key, before, 90, "schedule:2"}};
  const fs::path base = fs::temp_directory_path() /
                        ("fragaria-live-" + std::to_string(::getpid()) + "-" + key);
  const fs::path straight = base / "straight", killed = base / "killed";
  fs::remove_all(base);
  {
    auto t = Trainer::create(config, straight, {}, schedule);
    while (t->step_once()) {
    }
    ASSERT_TRUE(t->failure().empty()) << t->failure();
  }
  {
    auto t = Trainer::create(config, killed, {}, schedule);
    while (t->step() < 95) ASSERT_TRUE(t->step_once());
    EXPECT_EQ(t->setting(key), before);  // changed back at 90
  }  // killed: no checkpoint after the one at step 80
  {
    auto t = Trainer::resume(killed, schedule);
    EXPECT_EQ(t->step(), 80);
    EXPECT_EQ(t->setting(key), changed_now);  // the checkpoint's value, not config.toml's
    while (t->step_once()) {
    }
    ASSERT_TRUE(t->failure().empty()) << t->failure();
  }
  for (const char* file : {"config.toml", "epochs.csv", "episodes.csv", "contacts.csv"}) {
    EXPECT_EQ(slurp(killed / file), slurp(straight / file)) << file;
  }
  const std::string events = slurp(straight / "events.jsonl");
  EXPECT_EQ(without_resume_lines(slurp(killed / "events.jsonl")), events);
  EXPECT_NE(events.find("{\"step\":50,\"type\":\"param\",\"key\":\"" + key + "\""),
            std::string::npos)
      << events;
  EXPECT_NE(events.find("{\"step\":90,\"type\":\"param\",\"key\":\"" + key + "\""),
            std::string::npos)
      << events;
  fs::remove_all(base);
}

INSTANTIATE_TEST_SUITE_P(EveryLiveSetting, LiveSettingResume, ::testing::ValuesIn(live_keys()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

// A live K re-initialises the GFWN layer and says so in its event; the run tuned live to K = 8
// resumes (the checkpoint's configuration holds K = 8).
TEST(LiveK, ReinitialisesTheLayerSaysSoAndResumes) {
  ExperimentConfig c = small();
  c.agent.common.hidden_units = 256;  // K = 8 fits: 256 / 8 = 32, which 8 divides
  c.train.epochs = 2;
  const fs::path dir = fs::temp_directory_path() / ("fragaria-live-k-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    auto t = Trainer::create(c, dir, {}, {{"gfwn.groups", "8", 30, "schedule:1"}});
    while (t->step() < 60) ASSERT_TRUE(t->step_once());
  }
  const std::string events = slurp(dir / "events.jsonl");
  EXPECT_NE(events.find(R"x({"step":30,"type":"param","key":"gfwn.groups","value":8,"previous":4,"source":"schedule","note":"GFWN layer re-initialised (K 4 -> 8)"})x"),
            std::string::npos)
      << events;
  auto t = Trainer::resume(dir);
  EXPECT_EQ(t->setting("gfwn.groups"), "8");
  EXPECT_EQ(t->step(), 40);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fragaria::rl
