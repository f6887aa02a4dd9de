#include "rl/rundir/episodes.h"

#include <array>
#include <cmath>
#include <unordered_map>

#include "rl/experiment/run_files.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/number_csv.h"

namespace fragaria::rl {
namespace {
constexpr std::array<std::string_view, 18> kColumns = {
    "episode",  "seed",     "start_step", "steps",    "return",        "picks",
    "targets",  "success",  "terminated", "truncated", "ee_x",         "ee_y",
    "ee_z",     "target_x", "target_y",   "target_z", "grasp_correct", "angle_error"};
}  // namespace

const char* const kEpisodesHeader =
    "episode,seed,start_step,steps,return,picks,targets,success,terminated,truncated,ee_x,ee_y,"
    "ee_z,target_x,target_y,target_z,grasp_correct,angle_error";

std::string format_episode_row(const EpisodeRecord& e) {
  std::string s;
  auto add = [&](const std::string& v) {
    if (!s.empty()) s += ",";
    s += v;
  };
  add(std::to_string(e.episode));
  add(std::to_string(e.seed));
  add(std::to_string(e.start_step));
  add(std::to_string(e.steps));
  add(format_number(e.episode_return));
  add(std::to_string(e.picks));
  add(std::to_string(e.targets));
  add(e.success ? "1" : "0");
  add(e.terminated ? "1" : "0");
  add(e.truncated ? "1" : "0");
  for (double v : e.ee) add(format_number(v));
  for (double v : e.target) add(format_number(v));
  add(e.grasp_correct ? "1" : "0");
  add(std::isnan(e.mean_angle_error) ? "" : format_number(e.mean_angle_error));
  return s;
}

std::vector<EpisodeRecord> read_episodes(const std::filesystem::path& file) {
  const CsvRows t = read_csv_rows(file, kColumns, true);
  std::vector<EpisodeRecord> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EpisodeRecord e;
    const auto flag = [&](std::size_t c) { return t.whole(i, c) != 0; };
    e.episode = t.whole(i, 0);
    e.seed = t.unsigned64(i, 1);
    e.start_step = t.whole(i, 2);
    e.steps = static_cast<int>(t.whole(i, 3));
    e.episode_return = t.number(i, 4);
    e.picks = static_cast<int>(t.whole(i, 5));
    e.targets = static_cast<int>(t.whole(i, 6));
    e.success = flag(7);
    e.terminated = flag(8);
    e.truncated = flag(9);
    for (int k = 0; k < 3; ++k) {
      e.ee[k] = t.number(i, 10 + k);
      e.target[k] = t.number(i, 13 + k);
    }
    e.grasp_correct = flag(16);
    e.mean_angle_error = t.number(i, 17, true);
    out.push_back(e);
  }
  return out;
}

RecentEpisodes read_recent_episodes(const std::filesystem::path& run_dir, std::size_t count) {
  RecentEpisodes out;
  std::error_code ec;
  if (count == 0 || !std::filesystem::exists(run_dir / kEpisodesFile, ec)) return out;
  std::vector<EpisodeRecord> all = read_episodes(run_dir / kEpisodesFile);
  const std::size_t first = all.size() > count ? all.size() - count : 0;
  out.episodes.assign(all.begin() + static_cast<std::ptrdiff_t>(first), all.end());
  if (out.episodes.empty() || !std::filesystem::exists(run_dir / kEpisodeTermsFile, ec))
    return out;
  std::unordered_map<std::int64_t, EpisodeTerms> terms;
  for (const EpisodeTerms& t : read_episode_terms(run_dir / kEpisodeTermsFile)) {
    if (t.episode >= out.episodes.front().episode) terms[t.episode] = t;
  }
  out.with_terms = true;
  for (EpisodeRecord& e : out.episodes) {
    const auto it = terms.find(e.episode);
    if (it == terms.end()) {
      out.with_terms = false;
      continue;
    }
    e.r_dis = it->second.sums.distance;
    e.r_tru = it->second.sums.truncation;
    e.r_col = it->second.sums.collision;
    e.r_suc = it->second.sums.success;
    e.factors = it->second.factors;
    e.touch_steps = it->second.touch_steps;
  }
  return out;
}

}  // namespace fragaria::rl
