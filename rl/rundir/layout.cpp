#include "rl/rundir/layout.h"

#include <charconv>
#include <cstdio>

#include "rl/rundir/actions.h"
#include "rl/rundir/episode_terms.h"
#include "rl/rundir/episodes.h"
#include "rl/rundir/epochs.h"
#include "rl/rundir/events.h"
#include "rl/rundir/learner.h"

namespace fragaria::rl {

const std::vector<std::string_view>& run_file_names() {
  static const std::vector<std::string_view> names = {
      kConfigFile, kEpochsFile,  kEpisodesFile,     kContactsFile,
      kEventsFile, kActionsFile, kEpisodeTermsFile, kLearnerFile};
  return names;
}

std::string epoch_checkpoint_name(int epoch) {
  char name[32];
  std::snprintf(name, sizeof name, "epoch-%06d.bin", epoch);
  return name;
}

int epoch_of_checkpoint_name(std::string_view name) {
  constexpr std::string_view prefix = "epoch-", suffix = ".bin";
  if (name.size() <= prefix.size() + suffix.size() || name.substr(0, prefix.size()) != prefix ||
      name.substr(name.size() - suffix.size()) != suffix)
    return -1;
  const std::string_view digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  int epoch = -1;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), epoch);
  if (r.ec != std::errc() || r.ptr != digits.data() + digits.size() || epoch < 0) return -1;
  return epoch;
}

bool is_run_file(std::string_view name) {
  if (name.empty()) return false;
  if (name.front() == '.') return true;
  if (name.size() > 4 && name.substr(name.size() - 4) == ".tmp") return true;
  if (name == kCheckpointDir) return true;
  for (const std::string_view known : run_file_names())
    if (name == known) return true;
  return false;
}

}  // namespace fragaria::rl
