// The parameter panel's re-score: while reward weights are typed (delta1 to delta3, d_phi,
// ... rl::rescorable_keys) and before anything is applied, what the run's last recorded
// episodes would have returned under them and how their ranking by return changes
// (rl/experiment/rescore.h computes it from episode_terms.csv). Pure: the host reads the
// episodes, this turns the panel's values into weights and the result into lines.
#pragma once

#include <string>
#include <vector>

#include "app/tui/params_panel.h"
#include "rl/experiment/rescore.h"

namespace fragaria::app::tui {

struct RescorePreview {
  // The rescorable weights typed (valid, not applied), "reward.delta1 = 80"; none: nothing
  // to show.
  std::vector<std::string> typed;
  rl::RescoreResult result;  // the episodes given, under the typed weights
};

// The episodes under the panel's typed weights over its applied ones (fields the run lacks
// or whose text is not valid count at their applied value).
RescorePreview preview_rescore(const ParamPanel& panel,
                               const std::vector<rl::RescoreInput>& episodes);

// The preview as at most `rows` lines of `width` columns: a title, the column names, an
// episode a line (the newest last; as many as fit) and the means and ranks in a closing line.
std::vector<std::string> rescore_preview_lines(const RescorePreview& preview, int width, int rows);

}  // namespace fragaria::app::tui
