// fragaria report: the paper's Tables 1 to 3 from groups of run directories.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/input/input_error.h"
#include "app/commands.h"
#include "app/run_groups.h"
#include "rl/analysis/report.h"
#include "rl/experiment/run_files.h"
#include "rl/experiment/sweep.h"
#include "rl/rundir/events.h"

namespace fragaria::app {
namespace {

struct ReportArgs {
  std::vector<std::string> groups;  // NAME=GLOB
  std::string sweep;                // a sweep directory: its groups (docs/sweeps.md)
  std::string focus;
  std::string baseline;
  std::vector<std::string> versus;
  bool all_pairs = false;
  bool transfer = false;
  std::string format = "md";
  std::string out;
};

// Whether a group's name is the paper's method, however written ("DRFW-TQC", "drfw-tqc").
bool is_drfw_name(const std::string& name) {
  std::string lower;
  for (const char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == "drfw-tqc";
}

// The report goes through rl::write_file_atomic (temporary file, flush, rename), so that a
// reader never sees half a report. An --out in a folder that is missing or not writable is
// bad input.
void write_report(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  if (!std::filesystem::is_directory(folder))
    throw InputError("--out " + path.string() + ": the folder " + folder.string() +
                                " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError("--out " + path.string() + ": cannot write in " + folder.string() +
                                " (" + std::strerror(errno) + ")");
  rl::write_file_atomic(path, text);
}

// The groups of a sweep (method and grid value), finished runs only; `drfw` is set to the
// first drfw-tqc group.
std::vector<rl::RunGroup> sweep_report_groups(const std::string& dir, std::string& drfw) {
  std::vector<rl::RunGroup> groups;
  for (const auto& g : rl::sweep_groups(dir)) {
    rl::RunGroup group;
    group.name = g.name;
    int unfinished = 0;
    std::vector<std::filesystem::path> finished;
    for (const auto& run_dir : g.run_dirs) {
      const auto events = rl::read_events(run_dir);
      if (std::none_of(events.begin(), events.end(),
                       [](const rl::Event& e) { return e.type == "finish"; })) {
        ++unfinished;
        continue;
      }
      finished.push_back(run_dir);
    }
    group.runs = read_logs(finished, RunReading::kMetrics, "report");
    if (unfinished > 0) {
      std::fprintf(stderr, "fragaria report: %s: %d of %zu runs not finished, left out\n",
                   g.name.c_str(), unfinished, g.run_dirs.size());
    }
    if (group.runs.empty()) continue;
    if (drfw.empty() && g.method == "drfw-tqc") drfw = g.name;
    groups.push_back(std::move(group));
  }
  if (groups.empty()) throw InputError("--sweep " + dir + ": no finished runs yet");
  return groups;
}

int run_report(const ReportArgs& args) {
  const auto format = rl::parse_report_format(args.format);
  // Groups in command-line order; the same name given twice adds patterns.
  const std::vector<NamedRuns> named = expand_groups(args.groups, true, "report");
  std::vector<rl::RunGroup> groups;
  std::string drfw;  // the group the paper's Table 2 is about, if there is one
  if (!args.sweep.empty()) groups = sweep_report_groups(args.sweep, drfw);
  if (groups.empty() && named.empty()) {
    throw InputError("give --group NAME=GLOB (repeatable) or --sweep DIR");
  }
  // Every run of every group read before anything is reported: one error names every
  // refused file.
  std::vector<std::filesystem::path> all;
  for (const auto& g : named) all.insert(all.end(), g.runs.begin(), g.runs.end());
  std::vector<rl::EpochsLog> logs = read_logs(all, RunReading::kMetrics, "report");
  std::size_t next = 0;
  for (const auto& g : named) {
    rl::RunGroup group;
    group.name = g.name;
    for (std::size_t i = 0; i < g.runs.size(); ++i) group.runs.push_back(std::move(logs[next++]));
    groups.push_back(std::move(group));
  }

  rl::ReportOptions options;
  options.focus = args.focus;
  options.baseline = args.baseline;
  if (options.focus.empty() && options.baseline.empty()) {
    // The paper's direction: DRFW-TQC against each other group, else the first group.
    for (const auto& g : groups) {
      if (drfw.empty() && is_drfw_name(g.name)) drfw = g.name;
    }
    options.focus = drfw.empty() ? groups.front().name : drfw;
    std::fprintf(stderr,
                 "fragaria report: Table 2 compares %s against each other group (choose with "
                 "--focus or --baseline)\n",
                 options.focus.c_str());
  }
  options.versus = args.versus;
  options.all_pairs = args.all_pairs;
  options.transfer = args.transfer;
  const std::string text = rl::format_report(rl::make_report(groups, options), format);
  if (args.out.empty()) {
    std::cout << text << std::flush;
  } else {
    write_report(args.out, text);
  }
  return 0;
}

}  // namespace

void add_report_command(CLI::App& cli, Runner& run) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = cli.add_subcommand(
      "report",
      "The paper's tables from run directories: Table 1 (mean ± standard error per group, in "
      "the order given), Table 2 (the focus group against each other group: relative "
      "improvement, two-sided Mann-Whitney U p on the pooled last 10 epochs and its "
      "Bonferroni correction, Cohen's d; the omnibus protocol beside it), or Table 3 with "
      "--transfer. A run directory holds epochs.csv or the authors' epoch_stats.csv; a folder "
      "of run folders stands for them all. See docs/statistics.md.");
  cmd->footer(
      "The paper's rules (docs/statistics.md): PS, AR and AE are means of the last 10 epochs, FS "
      "the final\nfirst_success and TO the final outtime of each run; ± is the standard error "
      "sd(ddof 0) / sqrt(n)\nover the runs; printed values round half away from zero (278.5 "
      "prints 279); relative improvements\nare taken from Table 1's printed means; p is the "
      "uncorrected two-sided Mann-Whitney U on the pooled\nlast-10-epoch values, its Bonferroni "
      "correction (x the comparisons made) a column of its own.\nThe authors' success_rate above "
      "1 (up to 1.5) is read as written, with a note per file; a damaged\nlog (a missing or "
      "repeated epoch row, a blank line, a repeated column or header, a bad cell) is\nrefused "
      "with exit 2, every refused file named with its lines and columns.");
  cmd->add_option("--group", args->groups,
                  "NAME=PATTERN[,PATTERN...]: a group of run directories (quote each glob; "
                  "repeatable, the same NAME again adds more runs)");
  cmd->add_option("--sweep", args->sweep,
                  "a sweep directory: its finished runs grouped by method and grid value");
  auto* focus = cmd->add_option(
      "--focus", args->focus,
      "Table 2 compares this group against each other group (\"DRFW-TQC vs TQC\", the paper's "
      "direction; default: the drfw-tqc group, else the first group)");
  cmd->add_option("--baseline", args->baseline,
                  "Table 2 compares each other group against this one instead")
      ->excludes(focus);
  cmd->add_option("--versus", args->versus,
                  "compare with these groups only (NAME,NAME,...; default: every other group): "
                  "the paper's Table 2 is DRFW-TQC against TQC, SAC and DDPG")
      ->delimiter(',');
  cmd->add_flag("--all-pairs", args->all_pairs, "also compare every pair of the other groups");
  cmd->add_flag("--transfer", args->transfer,
                "the paper's Table 3 (a transfer comparison): FS in steps; FS, TO and AE as means");
  cmd->add_option("--format", args->format, "md, csv, json or latex")
      ->check(CLI::IsMember({"md", "csv", "json", "latex"}))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "write to FILE (atomically) instead of standard output");
  cmd->callback([args, &run] { run = [args] { return run_report(*args); }; });
}

}  // namespace fragaria::app
