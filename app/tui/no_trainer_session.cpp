// The session factory of a build without the trainer (the picking world or the learners
// are not linked in yet): the TUI still runs its scene editor.
#include <stdexcept>

#include "app/tui/session.h"

namespace fragaria::app::tui {

bool training_available() {
  return false;
}

std::unique_ptr<TrainingSession> start_session(const SessionRequest&) {
  throw std::runtime_error(
      "this fragaria was built without the trainer (the picking environment and the learners "
      "are not linked in), so the TUI cannot train here; `fragaria scene edit FILE` and "
      "`fragaria tui --watch RUN_DIR` work");
}

std::unique_ptr<TrainingSession> fork_session(const rl::ForkOptions&,
                                              const std::filesystem::path&) {
  throw std::runtime_error("this fragaria was built without the trainer: it cannot fork a run");
}

}  // namespace fragaria::app::tui
