#include "rl/experiment/checkpoints.h"

#include <stdexcept>
#include <string>

#include "rl/rundir/layout.h"

namespace fragaria::rl {
namespace fs = std::filesystem;

fs::path latest_checkpoint(const fs::path& run_dir) {
  return run_dir / kCheckpointDir / kCheckpointFile;
}

std::map<int, fs::path> kept_checkpoints(const fs::path& run_dir) {
  std::map<int, fs::path> kept;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(run_dir / kCheckpointDir, ec)) {
    const int epoch = epoch_of_checkpoint_name(entry.path().filename().string());
    if (epoch >= 0) kept[epoch] = entry.path();
  }
  return kept;
}

void keep_epoch_checkpoint(const fs::path& run_dir, int epoch, int keep) {
  if (keep <= 0) return;
  const fs::path latest = latest_checkpoint(run_dir);
  const fs::path kept = run_dir / kCheckpointDir / epoch_checkpoint_name(epoch);
  std::error_code ec;
  fs::remove(kept, ec);  // an older run's epoch of that number (after a resume before it)
  fs::create_hard_link(latest, kept, ec);
  if (ec) {
    ec.clear();
    fs::copy_file(latest, kept, ec);
    if (ec) {
      throw std::runtime_error(kept.string() + ": cannot keep the epoch's checkpoint: " +
                               ec.message());
    }
  }
  for (const auto& [e, path] : kept_checkpoints(run_dir)) {
    if (e > epoch - keep) break;
    fs::remove(path, ec);
  }
}

void copy_run_files(const fs::path& from, const fs::path& to) {
  for (const std::string_view name : run_file_names()) {
    const fs::path source = from / name;
    std::error_code ec;
    if (!fs::exists(source, ec)) continue;
    fs::copy_file(source, to / name, ec);
    if (ec) {
      throw std::runtime_error(source.string() + ": cannot copy to " + (to / name).string() +
                               ": " + ec.message());
    }
  }
}

}  // namespace fragaria::rl
