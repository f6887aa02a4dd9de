// Running a planned sweep (sweep.h): the local backend (N child processes of
// `fragaria train`), one Slurm array task (`fragaria sweep task`), submission
// of a job array with sbatch, and the status of every run (run directories,
// the runner's attempt records, the run locks, squeue). POSIX only.
//
// A run is started with `train --config configs/NAME.toml --out runs/NAME`
// (plus `--transfer-from SOURCE_RUN`), or continued with `train --resume
// runs/NAME` when it has a checkpoint. While a process works on a run it holds
// an exclusive lock on locks/INDEX.lock (inherited by the trainer), so two
// runners never run the same run and `status` sees which runs are running.
#pragma once

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "rl/experiment/sweep.h"

namespace fragaria::rl {

// The program that provides `train`: $FRAGARIA_TRAIN_EXECUTABLE when set (tests
// use a stand-in), else this program (/proc/self/exe).
std::filesystem::path train_executable();
// This program (/proc/self/exe), for the commands written into sbatch scripts.
std::filesystem::path self_executable();

// The arguments after the executable that start or resume `run` (see above).
// Prepares the run: a run directory without a checkpoint (killed in its first
// epoch) is removed, the config file is rewritten if missing, parents are made.
// Throws std::runtime_error when the run folder is in the way and not a run.
std::vector<std::string> prepare_train_arguments(const std::filesystem::path& sweep_dir,
                                                 const SweepRun& run);

struct LocalRunOptions {
  int jobs = 0;                  // processes; 0: one per core
  bool retry_failed = false;     // start failed runs again (once)
  std::FILE* out = stdout;       // progress and events
  bool tty = false;              // rewrite one progress line in place
  double report_every_s = 30.0;  // progress line period when not a tty
  // Set by the caller's signal handler: 1 stops (children checkpoint and
  // exit), 2 or more kills the children.
  const std::atomic<int>* stop_requests = nullptr;
};
// Runs every unfinished run of the sweep until all are done, failed or waiting
// on a transfer source nobody runs, or until a stop is requested. Returns 0
// when every run is done, 130 when stopped, 1 otherwise.
int run_sweep_local(const std::filesystem::path& sweep_dir, const LocalRunOptions& options);

// One Slurm array task: starts or resumes run `index` and waits for it,
// forwarding SIGTERM/SIGINT to the trainer. A finished run exits 0 at once.
// Returns the trainer's exit code (128 + signal if it died of one).
int run_sweep_task(const std::filesystem::path& sweep_dir, int index, const std::string& backend);

// The status of every run of the sweep.
struct RunStatusRow {
  const SweepRun* run = nullptr;
  RunFacts facts;
  Classified status;
  std::string slurm_job;  // JOB_TASK when it was submitted
};
struct SweepStatus {
  SweepManifest manifest;
  std::vector<RunStatusRow> rows;  // rows[i].run points into manifest.runs
  bool slurm_queried = false;      // it was submitted and squeue answered
  std::string slurm_note;          // why squeue gave nothing, if it did not answer
  int count(RunStatus s) const;
};
// Reads the run directories, the attempt records, the locks and (when the
// sweep was submitted and `query_slurm`) squeue for its jobs.
SweepStatus sweep_status(const std::filesystem::path& sweep_dir, bool query_slurm = true);
// The status as text: counts, then one line per run that is not done
// (every run with `all`).
std::string format_status(const SweepStatus& status, bool all);

// Writes DIR/slurm/array-K.sbatch for the runs that are neither done nor
// queued or running, and submits it with sbatch (unless `dry_run`). Runs whose
// trainer failed (exit 1 or 2: a NaN, bad input) are left out unless
// `retry_failed`, and so are runs whose transfer source failed; runs Slurm
// ended (TIMEOUT, CANCELLED, NODE_FAIL...) are submitted again. Returns
// the script's path; `job_id` is set when submitted. Throws
// std::invalid_argument when a transfer source was not submitted or finished,
// std::runtime_error when sbatch fails (with its message).
struct SubmitResult {
  std::filesystem::path script;
  std::string job_id;
  std::vector<int> indices;
  std::string dependency;
};
SubmitResult submit_sweep(const std::filesystem::path& sweep_dir, SbatchOptions options,
                          bool dry_run, bool retry_failed = false);

// The job id of the latest submission that holds run `index` ("" if none).
std::string submitted_job_of(const std::filesystem::path& sweep_dir, int index);

}  // namespace fragaria::rl
