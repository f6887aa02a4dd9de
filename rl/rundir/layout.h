// The names of a run directory (docs/run-directory.md): every file and folder a run writes,
// so that whatever inspects or clears a run's folder asks one place.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fragaria::rl {

inline constexpr std::string_view kConfigFile = "config.toml";
inline constexpr std::string_view kContactsFile = "contacts.csv";
inline constexpr std::string_view kCheckpointDir = "checkpoint";
inline constexpr std::string_view kCheckpointFile = "checkpoint.bin";  // inside kCheckpointDir
inline constexpr std::string_view kLockFile = ".lock";  // the trainer's (run_lock.h)

// The files a run writes at the top of its directory (config.toml and its logs; not the
// checkpoint folder).
const std::vector<std::string_view>& run_file_names();

// A kept epoch's checkpoint inside kCheckpointDir (train.keep_checkpoints): the checkpoint
// written at the end of epoch `epoch`, "epoch-000005.bin".
std::string epoch_checkpoint_name(int epoch);
// The epoch of such a name; -1 for any other name.
int epoch_of_checkpoint_name(std::string_view name);

// True for a name a run writes at the top of its directory: its files and the checkpoint
// folder, hidden names (locks, probes) and files still being written (*.tmp).
bool is_run_file(std::string_view name);

}  // namespace fragaria::rl
