// learner.csv: per epoch, the learner's figures (docs/run-directory.md), beside the paper's
// epochs.csv: the losses, the entropy and the DL2 term averaged over the epoch's gradient
// updates, alpha and lambda at its end, the updates so far and the epoch's rates.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl {

inline constexpr std::string_view kLearnerFile = "learner.csv";

struct LearnerRow {
  std::int64_t epoch = 0;          // environment steps so far (as epochs.csv's epoch)
  std::int64_t updates = 0;        // gradient updates so far
  std::int64_t epoch_updates = 0;  // ... in this epoch
  // Means over this epoch's updates; NaN (an empty cell) when it had none.
  double critic_loss = 0, actor_loss = 0, alpha_loss = 0, entropy = 0, dl2_term = 0;
  double alpha = 0;   // the entropy coefficient at the epoch's end (DDPG: 0)
  double lambda = 0;  // the DL2 weight of the last update (0 without DL2)
  double steps_per_s = 0, updates_per_s = 0;  // over the epoch (wall clock)
};

inline constexpr std::array<std::string_view, 12> kLearnerColumns = {
    "epoch",     "updates", "epoch_updates", "critic_loss", "actor_loss",  "alpha_loss",
    "entropy",   "dl2_term", "alpha",        "lambda",      "steps_per_s", "updates_per_s"};

// What an epoch's updates add up to; learner_row turns them into means.
struct LearnerSums {
  std::int64_t updates = 0;
  double critic_loss = 0, actor_loss = 0, alpha_loss = 0, entropy = 0, dl2_term = 0;
  double lambda = 0;  // the last update's
};
LearnerRow learner_row(const LearnerSums& sums, std::int64_t epoch, std::int64_t updates,
                       double alpha, double steps_per_s, double updates_per_s);

std::string learner_header();
std::string format_learner_row(const LearnerRow& row);

// The value of column `column` of `row`; throws std::invalid_argument for another name.
double learner_value(const LearnerRow& row, std::string_view column);

// Reads learner.csv (a live run's row still being written is left out). Throws
// std::invalid_argument naming the file, line and column.
std::vector<LearnerRow> read_learner(const std::filesystem::path& file);

}  // namespace fragaria::rl
