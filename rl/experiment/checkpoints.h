// The checkpoints a run keeps (docs/run-directory.md): the latest, checkpoint/checkpoint.bin,
// and with train.keep_checkpoints = N the newest N epochs' as checkpoint/epoch-N.bin; and
// what a fork (`train --fork`) copies of its parent before it continues from one of them.
#pragma once

#include <filesystem>
#include <map>

namespace fragaria::rl {

// checkpoint/checkpoint.bin of `run_dir`.
std::filesystem::path latest_checkpoint(const std::filesystem::path& run_dir);

// The kept epoch checkpoints of `run_dir` by epoch (none when it keeps none).
std::map<int, std::filesystem::path> kept_checkpoints(const std::filesystem::path& run_dir);

// Keeps the checkpoint just written at the end of epoch `epoch` as epoch-N.bin (a hard link
// to checkpoint.bin, which the next checkpoint replaces by a rename, so the kept one costs
// no copy; a copy where links are not possible), then removes the kept ones older than the
// newest `keep`. Throws std::runtime_error when the file cannot be made.
void keep_epoch_checkpoint(const std::filesystem::path& run_dir, int epoch, int keep);

// Copies config.toml and every log of the run in `from` into the new folder `to` (which
// must exist), whole: the trainer then cuts the logs back to the lengths the checkpoint it
// continues from records. Throws std::runtime_error naming a file that cannot be copied.
void copy_run_files(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace fragaria::rl
