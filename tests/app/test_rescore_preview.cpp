// The parameter panel's re-score while weights are typed: three recorded episodes whose
// returns are -delta1 * sum d^2 + r_col (no other factor), re-scored by hand under a typed
// delta1 = 80 over the applied 100, and the lines at the widths of 80, 160 and 240 columns.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/tui/params_panel.h"
#include "app/tui/rescore_preview.h"
#include "rl/experiment/experiment_config.h"

namespace fragaria::app::tui {
namespace {

// sum d^2 = 1.0, 0.5, 0.2 and r_col = 0, -70, -95: under delta1 = 100 the returns are
// -100, -120, -115 (ranks 1, 3, 2); under 80, -80, -110, -111 (ranks 1, 2, 3).
std::vector<rl::RescoreInput> episodes() {
  std::vector<rl::RescoreInput> out;
  const double sq[] = {1.0, 0.5, 0.2}, col[] = {0, -70, -95};
  for (int i = 0; i < 3; ++i) {
    rl::RescoreInput e;
    e.episode = 40 + i;
    e.factors.distance_sq_m2 = sq[i];
    e.r_col = col[i];
    e.recorded_return = -100 * sq[i] + col[i];
    out.push_back(e);
  }
  return out;
}

ParamPanel panel() { return make_param_panel(rl::describe_settings(rl::ExperimentConfig{}), {}); }

bool has(const std::vector<std::string>& lines, const std::string& text) {
  for (const auto& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}

TEST(RescorePreview, NothingTypedShowsNothing) {
  const RescorePreview p = preview_rescore(panel(), episodes());
  EXPECT_TRUE(p.typed.empty());
  EXPECT_TRUE(rescore_preview_lines(p, 160, 20).empty());
  // A field typed that a re-score cannot answer for (the learning rate) shows nothing either.
  ParamPanel typed = panel();
  panel_set_text(typed, "agent.learning_rate", "0.001");
  EXPECT_TRUE(preview_rescore(typed, episodes()).typed.empty());
}

TEST(RescorePreview, TypedDelta1ReScoresAndReRanks) {
  ParamPanel typed = panel();
  panel_set_text(typed, "reward.delta1", "80");
  const RescorePreview p = preview_rescore(typed, episodes());
  ASSERT_EQ(p.typed.size(), 1u);
  const auto& r = p.result;
  ASSERT_EQ(r.episodes.size(), 3u);
  const double after[] = {-80, -110, -111};
  const int before_rank[] = {1, 3, 2}, after_rank[] = {1, 2, 3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.episodes[i].rescored, after[i], 1e-9) << i;
    EXPECT_EQ(r.episodes[i].rank_before, before_rank[i]) << i;
    EXPECT_EQ(r.episodes[i].rank_after, after_rank[i]) << i;
    EXPECT_FALSE(r.episodes[i].other_weights) << i;
  }
  EXPECT_EQ(r.moved, 2);
  // 1 - 6 (0 + 1 + 1) / (3 (9 - 1)) = 0.5
  EXPECT_NEAR(r.spearman_rho, 0.5, 1e-12);
  EXPECT_NEAR(r.mean_recorded, -335.0 / 3, 1e-9);
  EXPECT_NEAR(r.mean_rescored, -301.0 / 3, 1e-9);

  for (const int width : {76, 156, 236}) {
    const auto lines = rescore_preview_lines(p, width, 14);
    ASSERT_EQ(lines.size(), 6u) << width;  // title, columns, 3 episodes, summary
    for (const auto& l : lines) EXPECT_LE(static_cast<int>(l.size()), width) << l;
    EXPECT_NE(lines[0].find("Re-score, nothing applied: the last 3 recorded episodes"),
              std::string::npos);
    EXPECT_EQ(lines[2], "     40    -100.0      -80.0     +20.0  1 -> 1");
    EXPECT_EQ(lines[3], "     41    -120.0     -110.0     +10.0  3 -> 2  moved");
    EXPECT_EQ(lines[4], "     42    -115.0     -111.0      +4.0  2 -> 3  moved");
    EXPECT_EQ(lines[5], "mean -111.7 -> -100.3 (+11.3), 2 of 3 moved rank, Spearman's rho 0.50");
  }
  // Fewer rows: the newest episodes that fit, the summary kept.
  const auto short_lines = rescore_preview_lines(p, 76, 4);
  ASSERT_EQ(short_lines.size(), 4u);
  EXPECT_NE(short_lines[2].find("     42"), std::string::npos);
  EXPECT_TRUE(has(short_lines, "2 of 3 moved rank"));
}

}  // namespace
}  // namespace fragaria::app::tui
