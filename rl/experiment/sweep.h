// Sweeps: many training runs of one protocol (methods x seeds x grid values),
// planned into a sweep directory whose manifest lists every run with its full
// configuration, then run locally or as a Slurm job array (sweep_runner.h).
// Everything here is pure or reads files only: planning, the manifest format,
// seed and grid lists, the status of a run from its directory, the sbatch
// script text. The layout of a sweep directory is in docs/sweeps.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/input/setting.h"

namespace fragaria::rl {

// ---- lists on the command line ----------------------------------------------

// "0-29", "0,3,5-7", "4": ascending ranges and single seeds, each seed once.
// Throws std::invalid_argument naming `origin`, the text and what was expected.
std::vector<std::int64_t> parse_seed_list(std::string_view text, std::string_view origin);
// "tqc,tqc+dl2,drfw-tqc": names without spaces or '/', each once, in order.
std::vector<std::string> parse_name_list(std::string_view text, std::string_view origin);

// One crossed setting: `--grid gfwn.groups=2,4,8,16`.
struct GridAxis {
  std::string key;                  // section.key
  std::vector<std::string> values;  // as --set would take them, each once
};
GridAxis parse_grid_axis(std::string_view text, std::string_view origin);

// One "section.key=value" that a run applies over the defaults, with where it
// came from (for error messages): "--scene", "--methods", "--set", "--grid"...
using Override = input::Assignment;

// ---- the manifest -------------------------------------------------------------

// One run of a sweep. Paths are relative to the sweep directory except
// `transfer_from`, which is absolute (it lies in another sweep).
struct SweepRun {
  int index = 0;       // position in the manifest; the Slurm array task id
  std::string name;    // "drfw-tqc/gfwn.groups=4/seed-3": also the run's folder under runs/
  std::string method;  // the train.algo variant
  std::int64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> grid;  // (key, value) per axis
  std::vector<Override> overrides;  // what the run sets over the defaults, in order
  std::string config_toml;          // the resolved configuration (every key when resolved)
  int epochs = 0;
  std::int64_t steps_per_epoch = 0;
  std::string transfer_from;  // absolute run directory of the source run, or empty
  int depends_on = -1;        // the source run's index in the source sweep, or -1

  std::string run_dir() const { return "runs/" + name; }
  std::string config_file() const { return "configs/" + name + ".toml"; }
  std::string log_file() const { return "logs/" + name + ".log"; }
  std::int64_t total_steps() const { return steps_per_epoch * epochs; }
  // "drfw-tqc gfwn.groups=4": the method and grid values (what a report groups by).
  std::string group() const;
};

struct SweepManifest {
  std::string scene;
  std::vector<std::string> methods;
  std::vector<std::int64_t> seeds;
  std::vector<std::string> sets;  // "key=value" as given
  std::vector<GridAxis> grid;
  std::string config_file;       // --config: absolute, or empty (the runs' configs hold it)
  std::string transfer_from;     // absolute source sweep directory, or empty
  std::string workdir;           // where relative paths (the scene) are read from
  bool configs_resolved = true;  // false: only the overrides (no trainer in the build)
  std::vector<SweepRun> runs;
};

// What `fragaria sweep plan` was asked for.
struct SweepPlanRequest {
  std::vector<std::string> methods;
  std::vector<std::int64_t> seeds;
  std::string scene;              // empty: the default scene
  std::string config_file;        // --config (absolute): under the method, seed and sets
  std::vector<std::string> sets;  // "key=value", applied in order after method/seed
  std::vector<GridAxis> grid;     // crossed; applied after the sets
  std::string workdir;            // absolute; the trainers run there
};

// Turns a run's overrides into its resolved configuration and reads back what
// the planner needs. Throws std::invalid_argument naming the override's origin.
struct ResolvedConfig {
  std::string toml;
  int epochs = 0;
  std::int64_t steps_per_epoch = 0;
};
using ConfigResolver = std::function<ResolvedConfig(const std::vector<Override>&)>;

// Crosses methods x grid points x seeds (in that nesting: a method's runs are
// together, seeds innermost) and resolves each run's configuration. With
// `source` (a transfer sweep), each run depends on the source run of the same
// method, seed and grid values (grid axes the source lacks are ignored); a run
// without one is an error. `source_dir` is the source sweep's absolute path.
SweepManifest plan_sweep(const SweepPlanRequest& request, const ConfigResolver& resolve,
                         const SweepManifest* source = nullptr,
                         const std::filesystem::path& source_dir = {});

// A resolver that checks nothing: the configuration is the overrides alone (as
// TOML) and epochs / steps_per_epoch come from the overrides or the paper's
// defaults. For builds without the trainer; `fragaria train` then applies the
// defaults itself.
ResolvedConfig overrides_only_config(const std::vector<Override>& overrides);

std::string manifest_to_toml(const SweepManifest& manifest);
// Throws std::invalid_argument naming `origin` and the entry.
SweepManifest manifest_from_toml(std::string_view text, std::string_view origin);

// The manifest of a sweep directory (DIR/sweep.toml).
std::filesystem::path manifest_path(const std::filesystem::path& sweep_dir);
SweepManifest read_manifest(const std::filesystem::path& sweep_dir);
// Creates the sweep directory with its manifest and one config file per run.
// Refuses a directory that already holds a manifest (std::invalid_argument).
void write_sweep_directory(const std::filesystem::path& sweep_dir, const SweepManifest& manifest);

// ---- status ---------------------------------------------------------------------

// What one run's directory says (read_run_facts), plus what the runner recorded.
struct RunFacts {
  bool exists = false;          // the run directory exists
  bool has_config = false;      // config.toml
  bool has_checkpoint = false;  // checkpoint/checkpoint.bin
  bool finished = false;        // a finish event, or epochs.csv has every epoch
  int epochs_done = 0;          // rows of epochs.csv
  std::string error;            // message of the last failure ("error" event without key)
};
RunFacts read_run_facts(const std::filesystem::path& run_dir, int epochs);

// How one attempt at a run ended (appended by the runner to DIR/attempts.jsonl).
struct AttemptRecord {
  int index = -1;
  int exit_code = 0;    // the trainer's exit code; -1 when it died of a signal
  int signal = 0;       // the signal that ended it, or 0
  std::string reason;   // why it failed (the trainer's message), if it did
  std::string backend;  // "local" or "slurm JOBID_TASK"
};
std::string attempt_to_json(const AttemptRecord& a);
// The last attempt of each run index (lines that do not parse are skipped: a
// line cut short by a crash must not hide the others).
std::map<int, AttemptRecord> read_last_attempts(const std::filesystem::path& sweep_dir);

enum class RunStatus { Done, Running, Pending, Failed };
const char* status_name(RunStatus s);

struct StatusInputs {
  RunFacts facts;
  bool locked = false;                // a process holds the run's lock
  std::optional<AttemptRecord> last;  // the last recorded attempt
  std::string slurm_state;            // squeue/sacct state of its task ("" if unknown)
  std::string slurm_reason;           // squeue's reason (Dependency, Resources...)
  // The transfer source's status, when the run has one.
  std::optional<RunStatus> source_status;
  std::string source_name;
};
struct Classified {
  RunStatus status = RunStatus::Pending;
  std::string detail;  // "epoch 3/111", "interrupted at epoch 2/5: resumes", the failure reason
};
Classified classify_run(const StatusInputs& in, int epochs);

// ---- reports --------------------------------------------------------------------

// The runs of a sweep grouped by method and grid value, in manifest order:
// what `fragaria report --sweep DIR` compares.
struct SweepGroup {
  std::string name;  // SweepRun::group()
  std::string method;
  std::vector<std::pair<std::string, std::string>> grid;
  std::vector<std::filesystem::path> run_dirs;  // absolute, finished or not
};
std::vector<SweepGroup> sweep_groups(const std::filesystem::path& sweep_dir);

// ---- Slurm ----------------------------------------------------------------------

// "0-5,7,9-11" for sorted distinct indices (Slurm's --array syntax).
std::string array_spec(const std::vector<int>& sorted_indices);

struct SbatchOptions {
  std::string job_name = "fragaria-sweep";
  std::string partition;   // empty: the cluster's default
  std::string time_limit;  // HH:MM:SS or empty
  int cpus_per_task = 1;
  std::string mem;                 // e.g. 4G, or empty
  int max_parallel = 0;            // array throttle (%N); 0: none
  std::string dependency;          // e.g. aftercorr:123 or afterok:123:124, or empty
  std::vector<std::string> extra;  // further #SBATCH lines, verbatim options
};
// The job-array script: one task per index; each task runs
// `EXE sweep task DIR --index $SLURM_ARRAY_TASK_ID`, which starts or resumes
// its run, so a requeued task (--requeue) continues from its checkpoint.
std::string sbatch_script(const SbatchOptions& options, const std::vector<int>& indices,
                          const std::filesystem::path& executable,
                          const std::filesystem::path& sweep_dir,
                          const std::vector<std::pair<std::string, std::string>>& environment);

// The dependency a submission of `runs` needs on the source sweep's jobs:
// "" when every source run is done, aftercorr:JOB when all pending sources
// belong to one job array with the same task ids, else afterok:JOB[:JOB...].
// `source_job_of` gives the job id whose task runs a source index (or "" when
// it was never submitted); `source_done` whether a source index is done.
// Throws std::invalid_argument when a pending source was never submitted.
std::string slurm_dependency(const std::vector<SweepRun>& runs, const std::vector<int>& indices,
                             const std::function<std::string(int)>& source_job_of,
                             const std::function<bool(int)>& source_done);

}  // namespace fragaria::rl
