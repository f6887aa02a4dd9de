#include "rl/experiment/trainer_state.h"

#include <sstream>

#include "rl/experiment/binary_io.h"
#include "rl/experiment/replay.h"
#include "sim/picking_env.h"

namespace fragaria::rl {
namespace {

constexpr std::uint32_t kStateVersion = 1;

void check_version(std::istream& in) {
  if (read_pod<std::uint32_t>(in) != kStateVersion)
    throw InputError("unsupported trainer state version");
}

}  // namespace

void EpisodeInProgress::begin(std::uint64_t reset_seed, std::int64_t step, std::string config,
                              std::span<const float> first_obs) {
  seed = reset_seed;
  start_step = step;
  actions.clear();
  changes.clear();
  start_config = std::move(config);
  sums = EpisodeRecord{};
  angle_sum = 0;
  picks = 0;
  touching.clear();
  obs.assign(first_obs.begin(), first_obs.end());
}

void EpisodeInProgress::add_step(std::span<const float> action, const sim::StepResult& r) {
  actions.insert(actions.end(), action.begin(), action.end());
  add_step_sums(sums, r);
  for (double a : r.pick_angle_errors_rad) {
    angle_sum += a;
    ++picks;
  }
}

std::string encode_trainer_state(const TrainerState& s) {
  std::ostringstream out;
  write_pod(out, kStateVersion);
  write_pod(out, s.step);
  write_pod(out, s.epochs_done);
  write_pod(out, s.episode);
  const EpisodeInProgress& e = s.now;
  write_pod(out, e.seed);
  write_pod(out, e.start_step);
  write_vector(out, e.actions);
  write_pod<std::uint64_t>(out, e.changes.size());
  for (const auto& c : e.changes) {
    write_pod(out, c.episode_step);
    write_string(out, c.key);
    write_string(out, c.value);
  }
  write_string(out, e.start_config);
  write_pod(out, e.sums.episode_return);
  write_pod(out, e.sums.r_dis);
  write_pod(out, e.sums.r_tru);
  write_pod(out, e.sums.r_col);
  write_pod(out, e.sums.r_suc);
  write_pod(out, e.angle_sum);
  write_pod(out, e.picks);
  write_vector(out, e.obs);
  write_pod<std::uint64_t>(out, e.touching.size());
  for (const auto& t : e.touching) {
    write_pod(out, t.first);
    write_pod(out, t.second);
  }
  s.metrics.save(out);
  std::ostringstream rng;
  rng << s.episode_seeds;
  write_string(out, rng.str());
  write_pod<std::uint64_t>(out, s.schedule_next);
  write_pod(out, s.logs.epochs);
  write_pod(out, s.logs.episodes);
  write_pod(out, s.logs.contacts);
  write_pod(out, s.logs.events);
  return std::move(out).str();
}

TrainerState decode_trainer_state(std::string_view blob, bool count_resets) {
  std::istringstream in{std::string(blob)};
  check_version(in);
  TrainerState s;
  s.metrics = EpochMetrics(count_resets);
  s.step = read_pod<std::int64_t>(in);
  s.epochs_done = read_pod<int>(in);
  s.episode = read_pod<std::int64_t>(in);
  EpisodeInProgress& e = s.now;
  e.seed = read_pod<std::uint64_t>(in);
  e.start_step = read_pod<std::int64_t>(in);
  e.actions = read_vector<float>(in);
  e.changes.resize(read_pod<std::uint64_t>(in));
  for (auto& c : e.changes) {
    c.episode_step = read_pod<int>(in);
    c.key = read_string(in);
    c.value = read_string(in);
  }
  e.start_config = read_string(in);
  e.sums.episode_return = read_pod<double>(in);
  e.sums.r_dis = read_pod<double>(in);
  e.sums.r_tru = read_pod<double>(in);
  e.sums.r_col = read_pod<double>(in);
  e.sums.r_suc = read_pod<double>(in);
  e.angle_sum = read_pod<double>(in);
  e.picks = read_pod<int>(in);
  e.obs = read_vector<float>(in);
  e.touching.resize(read_pod<std::uint64_t>(in));
  for (auto& t : e.touching) {
    t.first = read_pod<int>(in);
    t.second = read_pod<int>(in);
  }
  s.metrics.load(in);
  std::istringstream rng(read_string(in));
  rng >> s.episode_seeds;
  if (!rng) throw InputError("damaged generator state");
  s.schedule_next = read_pod<std::uint64_t>(in);
  s.logs.epochs = read_pod<std::uint64_t>(in);
  s.logs.episodes = read_pod<std::uint64_t>(in);
  s.logs.contacts = read_pod<std::uint64_t>(in);
  s.logs.events = read_pod<std::uint64_t>(in);
  return s;
}

CheckpointPoint decode_checkpoint_point(std::string_view blob) {
  std::istringstream in{std::string(blob)};
  check_version(in);
  CheckpointPoint p;
  p.step = read_pod<std::int64_t>(in);
  p.epochs = read_pod<int>(in);
  return p;
}

}  // namespace fragaria::rl
