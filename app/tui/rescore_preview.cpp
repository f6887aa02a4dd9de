#include "app/tui/rescore_preview.h"

#include <algorithm>
#include <cstdio>

#include "rl/experiment/experiment_config.h"

namespace fragaria::app::tui {

RescorePreview preview_rescore(const ParamPanel& panel,
                               const std::vector<rl::RescoreInput>& episodes) {
  RescorePreview out;
  rl::BoundConfig base, weights;
  for (const auto& f : panel.fields) {
    if (!rl::is_rescorable_key(f.key) || !f.unavailable.empty() || f.applied.empty()) continue;
    try {
      base.settings.set(f.key, f.applied, "the panel");
      weights.settings.set(f.key, f.applied, "the panel");
      if (f.pending() && f.error.empty()) {
        weights.settings.set(f.key, f.text, "the panel");
        out.typed.push_back(f.label + " = " + f.text);
      }
    } catch (const std::invalid_argument&) {
      // A value the panel's own check passed but the settings refuse alone (a rule between
      // settings): left at the applied value.
    }
  }
  if (!out.typed.empty())
    out.result = rl::rescore(episodes, base.config.env.reward, weights.config.env.reward);
  return out;
}

std::vector<std::string> rescore_preview_lines(const RescorePreview& p, int width, int rows) {
  std::vector<std::string> lines;
  if (p.typed.empty() || rows < 1) return lines;
  const auto& r = p.result;
  std::string typed;
  for (const auto& t : p.typed) typed += (typed.empty() ? "" : ", ") + t;
  const std::string title = "Re-score, nothing applied: the last " +
                            std::to_string(r.episodes.size()) + " recorded episodes under " + typed;
  lines.push_back(title.substr(0, static_cast<std::size_t>(std::max(0, width))));
  if (r.episodes.empty()) {
    if (rows > 1) lines.push_back("no episode has ended yet");
    return lines;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "mean %.1f -> %.1f (%+.1f), %d of %zu moved rank, "
                                 "Spearman's rho %.2f",
                r.mean_recorded, r.mean_rescored, r.mean_rescored - r.mean_recorded, r.moved,
                r.episodes.size(), r.spearman_rho);
  const std::string summary = buf;
  if (rows < 3) {
    if (rows == 2) lines.push_back(summary.substr(0, static_cast<std::size_t>(width)));
    return lines;
  }
  lines.push_back(std::string("episode  recorded  re-scored    change  rank").substr(
      0, static_cast<std::size_t>(width)));
  const int fit = rows - 3;  // title, column names, summary
  const int n = static_cast<int>(r.episodes.size());
  for (int i = std::max(0, n - fit); i < n; ++i) {
    const auto& e = r.episodes[i];
    std::snprintf(buf, sizeof buf, "%7lld %9.1f%s %9.1f %+9.1f  %d -> %d%s",
                  static_cast<long long>(e.episode), e.recorded, e.other_weights ? "*" : " ",
                  e.rescored, e.rescored - e.recorded, e.rank_before, e.rank_after,
                  e.rank_before != e.rank_after ? "  moved" : "");
    lines.push_back(std::string(buf).substr(0, static_cast<std::size_t>(width)));
  }
  lines.push_back(summary.substr(0, static_cast<std::size_t>(width)));
  return lines;
}

}  // namespace fragaria::app::tui
