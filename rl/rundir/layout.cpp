#include "rl/rundir/layout.h"

#include "rl/rundir/actions.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/events.h"
#include "rl/rundir/learner.h"

namespace fragaria::rl {

bool is_run_file(std::string_view name) {
  if (name.empty()) return false;
  if (name.front() == '.') return true;
  if (name.size() > 4 && name.substr(name.size() - 4) == ".tmp") return true;
  for (const std::string_view known :
       {kConfigFile, kEpochsFile, kEpisodesFile, kContactsFile, kEventsFile, kActionsFile,
        kEpisodeTermsFile, kLearnerFile, kCheckpointDir}) {
    if (name == known) return true;
  }
  return false;
}

}  // namespace fragaria::rl
