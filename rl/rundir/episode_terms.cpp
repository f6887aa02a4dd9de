#include "rl/rundir/episode_terms.h"


#include "rl/experiment/run_files.h"
#include "rl/rundir/number_csv.h"

namespace fragaria::rl {
namespace {

// The columns in file order; touch_<kind> follow for every sim::ContactKind.
constexpr std::array<std::string_view, 21> kFixedColumns = {
    "episode",        "return",
    "r_dis",          "r_tru",
    "r_col",          "r_suc",
    "steps",          "ending_steps",
    "distance_steps", "distance_m",
    "distance_sq_m2", "below_target_m",
    "below_target_highest_finger_m", "angle_rad",
    "angle_sq_rad2",  "finger_level_steps",
    "finger_level_sq_m2", "picks",
    "pick_ordinals",  "other_success",
    "reward_changed"};

const std::vector<std::string>& column_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n(kFixedColumns.begin(), kFixedColumns.end());
    for (int k = 0; k < sim::kContactKindCount; ++k)
      n.push_back("touch_" + std::string(sim::contact_kind_name(static_cast<sim::ContactKind>(k))));
    return n;
  }();
  return names;
}

std::vector<std::string_view> column_views() {
  const auto& names = column_names();
  return {names.begin(), names.end()};
}

}  // namespace

std::string episode_terms_header() { return csv_header(column_views()); }

std::string format_episode_terms_row(const EpisodeTerms& t) {
  const sim::RewardFactors& f = t.factors;
  std::string s = std::to_string(t.episode);
  const auto add = [&](const std::string& v) { s += "," + v; };
  add(format_number(t.episode_return));
  add(format_number(t.sums.distance));
  add(format_number(t.sums.truncation));
  add(format_number(t.sums.collision));
  add(format_number(t.sums.success));
  add(std::to_string(f.steps));
  add(std::to_string(f.ending_steps));
  add(std::to_string(f.distance_steps));
  add(format_number(f.distance_m));
  add(format_number(f.distance_sq_m2));
  add(format_number(f.below_target_m));
  add(format_number(f.below_target_highest_finger_m));
  add(format_number(f.angle_rad));
  add(format_number(f.angle_sq_rad2));
  add(std::to_string(f.finger_level_steps));
  add(format_number(f.finger_level_sq_m2));
  add(std::to_string(f.picks));
  add(std::to_string(f.pick_ordinals));
  add(format_number(f.other_success));
  add(t.reward_changed ? "1" : "0");
  for (const int n : t.touch_steps) add(std::to_string(n));
  return s;
}

std::vector<EpisodeTerms> read_episode_terms(const std::filesystem::path& file) {
  const auto views = column_views();
  const CsvRows t = read_csv_rows(file, views, true);
  std::vector<EpisodeTerms> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto num = [&](std::size_t c) { return t.number(i, c); };
    const auto count = [&](std::size_t c) { return static_cast<int>(t.whole(i, c)); };
    EpisodeTerms e;
    sim::RewardFactors& f = e.factors;
    e.episode = t.whole(i, 0);
    e.episode_return = num(1);
    e.sums.distance = num(2);
    e.sums.truncation = num(3);
    e.sums.collision = num(4);
    e.sums.success = num(5);
    f.steps = count(6);
    f.ending_steps = count(7);
    f.distance_steps = count(8);
    f.distance_m = num(9);
    f.distance_sq_m2 = num(10);
    f.below_target_m = num(11);
    f.below_target_highest_finger_m = num(12);
    f.angle_rad = num(13);
    f.angle_sq_rad2 = num(14);
    f.finger_level_steps = count(15);
    f.finger_level_sq_m2 = num(16);
    f.picks = count(17);
    f.pick_ordinals = count(18);
    f.other_success = num(19);
    e.reward_changed = count(20) != 0;
    for (int k = 0; k < sim::kContactKindCount; ++k)
      e.touch_steps[static_cast<std::size_t>(k)] = count(kFixedColumns.size() + k);
    out.push_back(e);
  }
  return out;
}

void add_touch_steps(std::span<const sim::Contact> contacts,
                     std::array<int, sim::kContactKindCount>& steps) {
  std::array<bool, sim::kContactKindCount> seen{};
  for (const auto& c : contacts) seen[static_cast<std::size_t>(c.kind)] = true;
  for (std::size_t k = 0; k < seen.size(); ++k) steps[k] += seen[k] ? 1 : 0;
}

}  // namespace fragaria::rl
