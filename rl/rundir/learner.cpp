#include "rl/rundir/learner.h"

#include <cmath>
#include <stdexcept>

#include "rl/experiment/run_files.h"
#include "rl/rundir/number_csv.h"

namespace fragaria::rl {

LearnerRow learner_row(const LearnerSums& s, std::int64_t epoch, std::int64_t updates,
                       double alpha, double steps_per_s, double updates_per_s) {
  LearnerRow r;
  r.epoch = epoch;
  r.updates = updates;
  r.epoch_updates = s.updates;
  const double n = static_cast<double>(s.updates);
  const auto mean = [&](double sum) { return s.updates > 0 ? sum / n : std::nan(""); };
  r.critic_loss = mean(s.critic_loss);
  r.actor_loss = mean(s.actor_loss);
  r.alpha_loss = mean(s.alpha_loss);
  r.entropy = mean(s.entropy);
  r.dl2_term = mean(s.dl2_term);
  r.alpha = alpha;
  r.lambda = s.lambda;
  r.steps_per_s = steps_per_s;
  r.updates_per_s = updates_per_s;
  return r;
}

std::string learner_header() { return csv_header(kLearnerColumns); }

std::string format_learner_row(const LearnerRow& r) {
  const auto num = [](double v) { return std::isnan(v) ? std::string() : format_number(v); };
  return std::to_string(r.epoch) + "," + std::to_string(r.updates) + "," +
         std::to_string(r.epoch_updates) + "," + num(r.critic_loss) + "," + num(r.actor_loss) +
         "," + num(r.alpha_loss) + "," + num(r.entropy) + "," + num(r.dl2_term) + "," +
         num(r.alpha) + "," + num(r.lambda) + "," + num(r.steps_per_s) + "," +
         num(r.updates_per_s);
}

double learner_value(const LearnerRow& r, std::string_view column) {
  const double values[] = {static_cast<double>(r.epoch),
                           static_cast<double>(r.updates),
                           static_cast<double>(r.epoch_updates),
                           r.critic_loss,
                           r.actor_loss,
                           r.alpha_loss,
                           r.entropy,
                           r.dl2_term,
                           r.alpha,
                           r.lambda,
                           r.steps_per_s,
                           r.updates_per_s};
  for (std::size_t c = 0; c < kLearnerColumns.size(); ++c)
    if (kLearnerColumns[c] == column) return values[c];
  throw std::invalid_argument("'" + std::string(column) + "' is not a learner.csv column (" +
                              learner_header() + ")");
}

std::vector<LearnerRow> read_learner(const std::filesystem::path& file) {
  const CsvRows t = read_csv_rows(file, kLearnerColumns, true);
  std::vector<LearnerRow> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    LearnerRow r;
    r.epoch = t.whole(i, 0);
    r.updates = t.whole(i, 1);
    r.epoch_updates = t.whole(i, 2);
    r.critic_loss = t.number(i, 3, true);
    r.actor_loss = t.number(i, 4, true);
    r.alpha_loss = t.number(i, 5, true);
    r.entropy = t.number(i, 6, true);
    r.dl2_term = t.number(i, 7, true);
    r.alpha = t.number(i, 8);
    r.lambda = t.number(i, 9);
    r.steps_per_s = t.number(i, 10);
    r.updates_per_s = t.number(i, 11);
    out.push_back(r);
  }
  return out;
}

}  // namespace fragaria::rl
