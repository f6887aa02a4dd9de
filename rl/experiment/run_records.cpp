#include "rl/experiment/run_records.h"

#include <sstream>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/live_params.h"
#include "sim/input/settings.h"
#include "rl/rundir/contacts.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/events.h"

namespace fragaria::rl {

RunLogs RunLogs::create(const std::filesystem::path& dir) {
  RunLogs l;
  l.epochs = AppendLog::create(dir / kEpochsFile, kEpochsHeader);
  l.episodes = AppendLog::create(dir / kEpisodesFile, kEpisodesHeader);
  l.contacts = AppendLog::create(dir / kContactsFile, kContactsHeader);
  l.events = AppendLog::create(dir / kEventsFile, "");
  return l;
}

RunLogs RunLogs::open_at(const std::filesystem::path& dir, const LogLengths& lengths) {
  RunLogs l;
  l.epochs = AppendLog::open_at(dir / kEpochsFile, lengths.epochs);
  l.episodes = AppendLog::open_at(dir / kEpisodesFile, lengths.episodes);
  l.contacts = AppendLog::open_at(dir / kContactsFile, lengths.contacts);
  l.events = AppendLog::open_at(dir / kEventsFile, lengths.events);
  return l;
}

void RunLogs::sync() {
  epochs.sync();
  episodes.sync();
  contacts.sync();
  events.sync();
}
namespace fs = std::filesystem;

namespace {
std::vector<std::pair<std::string, std::string>> live_values(const Settings& s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& key : s.keys())
    if (s.info(key).live) out.emplace_back(key, s.get(key));
  return out;
}
}  // namespace

void RunRecords::create(const fs::path& dir, const Settings& settings) {
  set_base(settings);
  resume(dir, "");
}

void RunRecords::set_base(const Settings& config_toml) { base_ = live_values(config_toml); }

void RunRecords::resume(const fs::path& dir, const std::string& blob) {
  if (blob.empty()) {
    // A checkpoint from before these records: they begin at the resume.
    actions_ = AppendLog::create(dir / kActionsFile, "");
    actions_.write(kActionsMagic);
    terms_ = AppendLog::create(dir / kEpisodeTermsFile, episode_terms_header());
    learner_ = AppendLog::create(dir / kLearnerFile, learner_header());
    return;
  }
  std::istringstream in(blob);
  const auto actions_bytes = read_pod<std::uint64_t>(in);
  const auto terms_bytes = read_pod<std::uint64_t>(in);
  const auto learner_bytes = read_pod<std::uint64_t>(in);
  sums_.updates = read_pod<std::int64_t>(in);
  sums_.critic_loss = read_pod<double>(in);
  sums_.actor_loss = read_pod<double>(in);
  sums_.alpha_loss = read_pod<double>(in);
  sums_.entropy = read_pod<double>(in);
  sums_.dl2_term = read_pod<double>(in);
  sums_.lambda = read_pod<double>(in);
  actions_ = AppendLog::open_at(dir / kActionsFile, actions_bytes);
  terms_ = AppendLog::open_at(dir / kEpisodeTermsFile, terms_bytes);
  learner_ = AppendLog::open_at(dir / kLearnerFile, learner_bytes);
}

std::vector<std::pair<std::string, std::string>> RunRecords::changed_settings(
    const Settings& now) const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [key, value] : base_) {
    std::string v = now.get(key);
    if (v != value) out.emplace_back(key, std::move(v));
  }
  return out;
}

void RunRecords::on_update(double critic_loss, double actor_loss, double alpha_loss,
                           double entropy, double dl2_term, double lambda) {
  ++sums_.updates;
  sums_.critic_loss += critic_loss;
  sums_.actor_loss += actor_loss;
  sums_.alpha_loss += alpha_loss;
  sums_.entropy += entropy;
  sums_.dl2_term += dl2_term;
  sums_.lambda = lambda;
}

void RunRecords::end_episode(const EpisodeRecord& e, const EpisodeActions& actions) {
  actions_.write(encode_episode_actions(actions));
  EpisodeTerms t;
  t.episode = e.episode;
  t.episode_return = e.episode_return;
  t.sums.distance = e.r_dis;
  t.sums.truncation = e.r_tru;
  t.sums.collision = e.r_col;
  t.sums.success = e.r_suc;
  t.factors = e.factors;
  t.touch_steps = e.touch_steps;
  for (const auto& c : actions.changes) t.reward_changed |= c.key.rfind("reward.", 0) == 0;
  terms_.write_line(format_episode_terms_row(t));
}

LearnerRow RunRecords::end_epoch(std::int64_t epoch, std::int64_t updates, double alpha,
                                 double steps_per_s, double updates_per_s) {
  const LearnerRow row = learner_row(sums_, epoch, updates, alpha, steps_per_s, updates_per_s);
  learner_.write_line(format_learner_row(row));
  const double lambda = sums_.lambda;
  sums_ = LearnerSums{};
  sums_.lambda = lambda;  // the weight stays what the last update used until the next one
  return row;
}

std::string RunRecords::checkpoint_blob() const {
  std::ostringstream out;
  write_pod(out, actions_.bytes());
  write_pod(out, terms_.bytes());
  write_pod(out, learner_.bytes());
  write_pod(out, sums_.updates);
  write_pod(out, sums_.critic_loss);
  write_pod(out, sums_.actor_loss);
  write_pod(out, sums_.alpha_loss);
  write_pod(out, sums_.entropy);
  write_pod(out, sums_.dl2_term);
  write_pod(out, sums_.lambda);
  return std::move(out).str();
}

void RunRecords::sync() {
  actions_.sync();
  terms_.sync();
  learner_.sync();
}

}  // namespace fragaria::rl
