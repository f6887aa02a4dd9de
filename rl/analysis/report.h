// The paper's tables from groups of run logs: Table 1 (mean +- standard error
// of the per-run metrics), Table 2 (each group against a baseline, or every
// pair, with the omnibus protocol choosing the test) and Table 3 (the same for
// a transfer comparison). See docs/statistics.md.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "rl/analysis/run_log.h"

namespace fragaria::rl {

// A named group of runs (e.g. 30 seeds of one method).
struct RunGroup {
  std::string name;
  std::vector<RunLog> runs;
};

struct ReportOptions {
  std::string baseline;    // the group every other group is compared with
  bool all_pairs = false;  // also compare every pair of non-baseline groups
  bool transfer = false;   // title the tables as the paper's Table 3
  double alpha = 0.05;     // level of the normality, variance and omnibus tests
};

// Mean +- standard error over the runs of a group (standard error NaN for one run).
struct MetricSummary {
  double mean = 0;
  double standard_error = 0;
};

struct GroupSummary {
  std::string name;
  std::size_t runs = 0;
  std::array<MetricSummary, kAllMetrics.size()> metrics{};  // in kAllMetrics order
};

// How the omnibus protocol went for one metric across the testable groups.
struct OmnibusOutcome {
  Metric metric = Metric::FS;
  std::vector<std::string> groups;
  std::vector<double> shapiro_p;  // per group, NaN for a constant sample
  double levene_p = 0;            // NaN when not needed (a group is not normal)
  bool parametric = false;        // ANOVA + Tukey HSD, else Kruskal-Wallis + Mann-Whitney U
  std::string test;               // "ANOVA" or "Kruskal-Wallis"
  double statistic = 0, p_value = 0;
  std::string post_hoc;  // "Tukey HSD" or "Mann-Whitney U, Bonferroni x m"
  std::string reason;    // why this path was taken
};

// One row of Table 2: `group` against `reference` on one metric, on the pooled
// last-10-epoch samples.
struct Comparison {
  std::string group, reference;
  Metric metric = Metric::FS;
  std::size_t n_group = 0, n_reference = 0;  // pooled sample sizes
  double mean_group = 0, mean_reference = 0;
  double relative_improvement = 0;  // (mean_group - mean_reference) / |mean_reference|
  double p_value = 0;               // as used for the decision (Bonferroni-corrected for MWU)
  double p_uncorrected = 0;
  double cohens_d = 0;  // pooled standard deviation
  std::string test;     // "Tukey HSD", "Mann-Whitney U (asymptotic)", ...
  std::string reason;
};

struct Report {
  bool transfer = false;
  std::string baseline;
  std::vector<GroupSummary> table1;
  std::vector<OmnibusOutcome> omnibus;  // one per metric, empty when nothing can be tested
  std::vector<Comparison> comparisons;  // Table 2 (or the tests of Table 3)
  std::vector<std::string> notes;       // e.g. why a group cannot be tested
};

// Builds the tables. Throws std::invalid_argument for no groups, an empty
// group, duplicate group names or an unknown baseline. A group with a single
// run is reported in Table 1 and left out of the tests with a note saying why.
Report make_report(const std::vector<RunGroup>& groups, const ReportOptions& options);

enum class ReportFormat { kMarkdown, kCsv, kJson, kLatex };
// "md", "csv", "json", "latex"; throws std::invalid_argument otherwise.
ReportFormat parse_report_format(std::string_view name);
std::string format_report(const Report& report, ReportFormat format);

}  // namespace fragaria::rl
