// Forks (Trainer::fork, `train --fork`): a fork continues exactly as its parent would have
// (epochs.csv and episodes.csv byte for byte) when it changes nothing, differs and logs the
// change when it changes a setting, records where it began (read_fork), starts from a kept
// epoch checkpoint, and refuses an epoch with no checkpoint or a setting that cannot change
// live, writing nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "rl/experiment/checkpoints.h"
#include "rl/experiment/experiment_config.h"
#include "rl/experiment/trainer.h"
#include "rl/rundir/events.h"
#include "sim/input/input_error.h"
#include "tests/experiment/run_test_util.h"

namespace fragaria::rl {
namespace {
namespace fs = std::filesystem;
using test::scratch;
using test::slurp;

ExperimentConfig small_config(int steps_per_epoch, int epochs, int keep = 0) {
  ExperimentConfig c;
  c.train.scene = "scenes/four.toml";
  c.train.algo = "drfw-tqc";
  c.train.seed = 11;
  c.train.steps_per_epoch = steps_per_epoch;
  c.train.epochs = epochs;
  c.train.keep_checkpoints = keep;
  c.agent.common.hidden_units = 32;
  c.agent.common.batch_size = 16;
  c.agent.common.learning_starts = 40;
  c.agent.common.buffer_size = 5000;
  return c;
}

void run_to_end(Trainer& t) {
  while (t.step_once()) {
  }
}

std::string refusal(const ForkOptions& fork, const fs::path& out) {
  try {
    Trainer::fork(fork, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// The parent runs 4 epochs of 90 steps keeping the newest 2 epoch checkpoints; a fork at
// epoch 3 that changes nothing ends with the parent's very logs; one with delta1 = 80 logs
// the change at step 270 and its epochs after the fork differ.
TEST(Fork, ContinuesAsTheParentWouldAndDiffersWithAChange) {
  const fs::path parent = scratch("fork", "parent"), same = scratch("fork", "same"),
                 changed = scratch("fork", "changed");
  {
    auto t = Trainer::create(small_config(90, 4, 2), parent);
    run_to_end(*t);
    ASSERT_TRUE(t->failure().empty()) << t->failure();
  }
  // The newest two epochs' checkpoints are kept beside the latest (epoch 4's).
  const auto kept = kept_checkpoints(parent);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept.begin()->first, 3);
  EXPECT_EQ(kept.rbegin()->first, 4);
  EXPECT_EQ(kept.begin()->second.filename(), "epoch-000003.bin");

  ForkOptions f;
  f.parent = parent;
  f.at_epoch = 3;
  {
    auto t = Trainer::fork(f, same);
    EXPECT_EQ(t->step(), 270);
    run_to_end(*t);
    ASSERT_TRUE(t->failure().empty()) << t->failure();
  }
  const std::string epochs = slurp(parent / "epochs.csv");
  EXPECT_EQ(std::count(epochs.begin(), epochs.end(), '\n'), 5);  // header + 4 epochs
  EXPECT_EQ(slurp(same / "epochs.csv"), epochs);
  EXPECT_EQ(slurp(same / "episodes.csv"), slurp(parent / "episodes.csv"));
  EXPECT_EQ(slurp(same / "config.toml"), slurp(parent / "config.toml"));
  const auto point = read_fork(same);
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->parent, fs::absolute(parent).lexically_normal().string());
  EXPECT_EQ(point->step, 270);
  EXPECT_EQ(point->epoch, 3);
  EXPECT_EQ(fs::path(point->checkpoint).filename(), "epoch-000003.bin");
  EXPECT_FALSE(read_fork(parent).has_value());
  EXPECT_TRUE(read_live_changes(same).empty());

  f.settings = {{"reward.delta1", "80"}};
  {
    auto t = Trainer::fork(f, changed);
    EXPECT_EQ(t->setting("reward.delta1"), "80.0");
    run_to_end(*t);
  }
  const auto changes = read_live_changes(changed);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].step, 270);
  EXPECT_EQ(changes[0].key, "reward.delta1");
  EXPECT_EQ(changes[0].value, "80.0");
  EXPECT_EQ(changes[0].previous, "100.0");
  EXPECT_EQ(changes[0].source, "fork");
  const std::string forked = slurp(changed / "epochs.csv");
  // The first three epochs are the parent's; the fourth was trained under delta1 = 80.
  const auto third_row_end = [](const std::string& s) {
    std::size_t at = 0;
    for (int line = 0; line < 4; ++line) at = s.find('\n', at) + 1;
    return at;
  };
  EXPECT_EQ(forked.substr(0, third_row_end(forked)), epochs.substr(0, third_row_end(epochs)));
  EXPECT_NE(forked, epochs);
  fs::remove_all(parent);
  fs::remove_all(same);
  fs::remove_all(changed);
}

// A fork of a stopped run's latest checkpoint (mid-epoch) continues as its resume would.
TEST(Fork, FromTheLatestCheckpointEqualsTheParentsResume) {
  const fs::path parent = scratch("fork", "stopped"), fork = scratch("fork", "latest");
  {
    auto t = Trainer::create(small_config(80, 2), parent);
    while (t->step() < 80 + 33) t->step_once();
    t->checkpoint();  // as a stop does
  }
  ForkOptions f;
  f.parent = parent;
  {
    auto t = Trainer::fork(f, fork);
    EXPECT_EQ(t->step(), 113);
    run_to_end(*t);
  }
  {
    auto t = Trainer::resume(parent);
    EXPECT_EQ(t->step(), 113);
    run_to_end(*t);
  }
  EXPECT_EQ(slurp(fork / "epochs.csv"), slurp(parent / "epochs.csv"));
  EXPECT_EQ(slurp(fork / "episodes.csv"), slurp(parent / "episodes.csv"));
  EXPECT_EQ(slurp(fork / "actions.bin"), slurp(parent / "actions.bin"));
  // The fork checkpointed at once: it resumes from its own fork step.
  EXPECT_TRUE(fs::exists(latest_checkpoint(fork)));
  fs::remove_all(parent);
  fs::remove_all(fork);
}

TEST(Fork, RefusesWhatCannotForkAndWritesNothing) {
  const fs::path parent = scratch("fork", "refused_parent"), out = scratch("fork", "refused");
  {
    auto t = Trainer::create(small_config(60, 2), parent);
    run_to_end(*t);
  }
  ForkOptions f;
  f.parent = parent;
  f.at_epoch = 1;  // only the latest (epoch 2) is kept
  EXPECT_EQ(refusal(f, out),
            parent.string() + ": --at 1: no checkpoint of epoch 1 (it has the latest, at step "
            "120 (2 epochs done); train.keep_checkpoints = N keeps the newest N epochs' "
            "checkpoints)");
  EXPECT_FALSE(fs::exists(out));
  f.at_epoch = 2;  // the latest is that epoch's end
  f.settings = {{"train.epochs", "5"}};
  EXPECT_EQ(refusal(f, out).substr(0, 58),
            "--set train.epochs=5: train.epochs = '5': cannot change wh");
  f.settings = {{"reward.delta1", "abc"}};
  EXPECT_NE(refusal(f, out).find("reward.delta1 = 'abc': expected a number"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  f.settings.clear();  // the latest checkpoint is the last epoch's: nothing to train
  EXPECT_NE(refusal(f, out).find("a fork of it would have nothing to train"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  f.parent = parent / "nope";
  EXPECT_EQ(refusal(f, out), (parent / "nope").string() + ": no such run directory");
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(parent);
}

}  // namespace
}  // namespace fragaria::rl
