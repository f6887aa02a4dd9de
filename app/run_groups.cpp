// The runs of report, summary and plot curves (see run_groups.h).
#include "app/run_groups.h"

#include <glob.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <system_error>

#include "rl/analysis/run_log.h"
#include "sim/input/input_error.h"

namespace fragaria::app {

namespace fs = std::filesystem;

std::vector<fs::path> runs_of(const fs::path& path, const char* command) {
  std::vector<fs::path> runs = rl::find_runs(path);
  std::error_code ec;
  if (runs.size() == 1 && runs.front() == path) return runs;
  // A folder of run folders: say which of its folders were left out.
  std::vector<std::string> left_out;
  for (const auto& entry : fs::directory_iterator(path, ec)) {
    if (entry.is_directory(ec) && !rl::has_epochs_file(entry.path()))
      left_out.push_back(entry.path().filename().string());
  }
  if (!left_out.empty()) {
    std::sort(left_out.begin(), left_out.end());
    std::string names;
    for (std::size_t i = 0; i < left_out.size() && i < 10; ++i)
      names += (i ? ", " : "") + left_out[i];
    if (left_out.size() > 10) names += ", ... (" + std::to_string(left_out.size() - 10) + " more)";
    std::fprintf(stderr,
                 "fragaria %s: note: %s: %zu of its %zu folders %s no %s or %s, left out: %s\n",
                 command, path.string().c_str(), left_out.size(), left_out.size() + runs.size(),
                 left_out.size() == 1 ? "holds" : "hold", std::string(rl::kEpochsFile).c_str(),
                 std::string(rl::kAuthorsEpochsFile).c_str(), names.c_str());
  }
  return runs;
}

namespace {

// The paths a glob(3) pattern matches, sorted; a pattern that matches nothing gives none.
std::vector<fs::path> glob_paths(const std::string& pattern) {
  glob_t matches{};
  std::vector<fs::path> paths;
  if (::glob(pattern.c_str(), GLOB_TILDE, nullptr, &matches) == 0) {
    for (std::size_t i = 0; i < matches.gl_pathc; ++i) paths.emplace_back(matches.gl_pathv[i]);
  }
  globfree(&matches);
  return paths;
}

}  // namespace

std::vector<NamedRuns> expand_groups(const std::vector<std::string>& specs, bool same_name_adds,
                                     const char* command) {
  std::vector<NamedRuns> groups;
  std::vector<std::set<fs::path>> seen;
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      throw InputError("--group '" + spec + "': expected NAME=PATTERN[,PATTERN...]");
    const std::string name = spec.substr(0, eq);
    auto at = std::find_if(groups.begin(), groups.end(),
                           [&](const NamedRuns& g) { return g.name == name; });
    if (at != groups.end() && !same_name_adds)
      throw InputError("--group '" + spec + "': a second group or run named '" + name +
                       "' (give one group its runs as NAME=DIR,DIR,...)");
    if (at == groups.end()) {
      groups.push_back({name, {}});
      seen.emplace_back();
      at = groups.end() - 1;
    }
    std::set<fs::path>& known = seen[static_cast<std::size_t>(at - groups.begin())];
    const std::string rest = spec.substr(eq + 1);
    for (std::size_t start = 0; start <= rest.size();) {
      const auto comma = rest.find(',', start);
      const std::string pattern =
          rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!pattern.empty()) {
        const auto paths = glob_paths(pattern);
        if (paths.empty())
          throw InputError("--group " + name + ": '" + pattern +
                           "' matches no run directory (an empty group)");
        for (const auto& p : paths) {
          for (auto& run : runs_of(p, command)) {
            if (known.insert(fs::weakly_canonical(run)).second) at->runs.push_back(std::move(run));
          }
        }
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (at->runs.empty()) throw InputError("--group '" + spec + "': no run directories");
  }
  return groups;
}

std::vector<rl::EpochsLog> read_logs(const std::vector<fs::path>& runs, RunReading reading,
                                     const char* command) {
  std::vector<rl::EpochsLog> logs;
  std::vector<std::string> refused;
  for (const auto& run : runs) {
    try {
      rl::EpochsLog log;
      if (reading == RunReading::kMetrics) {
        log = rl::read_run(run);
      } else {
        log = rl::read_epochs(rl::find_epochs_file(run), rl::EpochsReading::kFinished);
        if (log.rows.empty())
          throw InputError(log.file.string() + ": no rows (the run has not logged any epochs yet)");
      }
      for (const auto& note : log.notes)
        std::fprintf(stderr, "fragaria %s: note: %s\n", command, note.c_str());
      logs.push_back(std::move(log));
    } catch (const InputError& e) {
      refused.emplace_back(e.what());
    }
  }
  if (!refused.empty()) {
    std::string message;
    for (std::size_t i = 0; i < refused.size() && i < kMostListedFiles; ++i)
      message += (i ? "\n" : "") + refused[i];
    if (refused.size() > kMostListedFiles)
      message +=
          "\n... and " + std::to_string(refused.size() - kMostListedFiles) + " more files refused";
    if (refused.size() > 1)
      message += "\n(" + std::to_string(refused.size()) + " of " + std::to_string(runs.size()) +
                 " runs refused)";
    throw InputError(message);
  }
  return logs;
}

}  // namespace fragaria::app
