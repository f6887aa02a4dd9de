// The runs that report, summary and plot curves are given: --group NAME=PATTERN[,PATTERN...]
// expanded with glob(3), folders of run folders opened, and every run's epochs file read
// before anything is printed, so that every bad file is named in one error.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "rl/rundir/epochs.h"

namespace fragaria::app {

// One --group: its name and its runs, in the order given.
struct NamedRuns {
  std::string name;
  std::vector<std::filesystem::path> runs;
};

// The runs `path` stands for (rl::find_runs: itself, or its sub-folders that hold an epochs
// file). Sub-folders without one are named in a note on standard error, so that a seed
// whose log is missing is not left out unsaid. Throws InputError when there is none.
std::vector<std::filesystem::path> runs_of(const std::filesystem::path& path, const char* command);

// Parses --group NAME=PATTERN[,PATTERN...] options in order; the same NAME again adds runs
// (when `same_name_adds`), else is refused. Each PATTERN is a glob(3) pattern (quoted on
// the shell) whose every match is a run directory, an epochs CSV or a folder of run folders
// (runs_of). A pattern that matches nothing, or a group without runs, is bad input.
std::vector<NamedRuns> expand_groups(const std::vector<std::string>& specs, bool same_name_adds,
                                     const char* command);

// How a command reads its runs: finished runs with at least rl::kMetricEpochs epochs (the
// tables' metrics), or finished logs of any length with at least one row (curves).
enum class RunReading { kMetrics, kCurves };

// Reads the epochs file of each run through rl::read_epochs. The problems of every file
// are collected: if any file is refused, one InputError lists each refused file's problems
// (up to kMostListedFiles files, then how many more). Each log's notes go to standard
// error once, prefixed with "fragaria COMMAND: note: ".
inline constexpr std::size_t kMostListedFiles = 10;
std::vector<rl::EpochsLog> read_logs(const std::vector<std::filesystem::path>& runs,
                                     RunReading reading, const char* command);

}  // namespace fragaria::app
