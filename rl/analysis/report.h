// The paper's tables from groups of run logs, by the paper's own rules (docs/statistics.md):
// Table 1 (mean ± standard error of the per-run metrics, sd with ddof 0), Table 2 (a focus
// group against each other group, or each group against a baseline: relative improvement,
// uncorrected two-sided Mann-Whitney U p on the pooled last 10 epochs, its Bonferroni
// correction, Cohen's d) with the omnibus protocol beside it, and Table 3 (a transfer
// comparison, FS in steps).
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
  std::vector<EpochsLog> runs;
};

struct ReportOptions {
  // Table 2's direction; exactly one is set. `focus` is compared against each other group
  // ("DRFW-TQC vs TQC", as the paper's Table 2 reads); each other group is compared
  // against `baseline` ("TQC vs DRFW-TQC").
  std::string focus;
  std::string baseline;
  // The other groups compared with the focus or baseline; empty: all of them. The
  // paper's Table 2 compares DRFW-TQC with TQC, SAC and DDPG of Table 1's six methods.
  std::vector<std::string> versus;
  bool all_pairs = false;  // also compare every pair of the other groups
  bool transfer = false;   // the paper's Table 3: FS in steps, FS, TO and AE as means
  double alpha = 0.05;     // level of the normality, variance and omnibus tests
};

// Mean ± standard error over the runs of a group: sd(ddof 0) / sqrt(n), NaN for one run.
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

// The metric order of the paper's Table 2 within each comparison.
inline constexpr std::array<Metric, 5> kTable2Metrics = {Metric::PS, Metric::AR, Metric::AE,
                                                         Metric::TO, Metric::FS};

// One row of Table 2: `group` against `reference` on one metric.
struct Comparison {
  std::string group, reference;
  Metric metric = Metric::FS;
  std::size_t n_group = 0, n_reference = 0;  // pooled last-10-epoch sample sizes
  double pooled_mean_group = 0, pooled_mean_reference = 0;
  // (group - reference) / |reference| on Table 1's means as the table prints them (the
  // paper's convention), and on the unrounded means. NaN when the reference mean is 0.
  double relative_improvement = 0;
  double relative_improvement_exact = 0;
  double p_value = 0;           // two-sided Mann-Whitney U, not corrected
  double p_bonferroni = 0;      // min(1, p_value x comparisons)
  std::size_t comparisons = 0;  // the comparisons made per metric: the Bonferroni factor
  double cohens_d = 0;          // pooled standard deviation of the pooled samples
  std::string protocol_test;    // what the omnibus protocol chooses: "Tukey HSD", ...
  double protocol_p = 0;        // and its p: Tukey HSD's, or p_bonferroni
};

struct Report {
  bool transfer = false;
  std::string focus, baseline;          // as in ReportOptions
  std::vector<std::string> versus;      // as in ReportOptions
  std::vector<GroupSummary> table1;     // in the order given
  std::vector<OmnibusOutcome> omnibus;  // one per metric, empty when nothing can be tested
  std::vector<Comparison> comparisons;  // Table 2: per comparison, metrics in kTable2Metrics order
  std::vector<std::string> notes;       // e.g. why a group cannot be tested
};

// What makes runs read together not comparable, each said once: a run given in two groups
// (by its file's absolute normal path), runs of one group or of different groups that
// differ in steps per epoch or in their number of epochs (their "last 10 epochs" are then
// at different steps of training). Pure; empty when all runs agree.
std::vector<std::string> comparability_notes(const std::vector<RunGroup>& groups);

// Builds the tables. Throws std::invalid_argument for no groups, an empty group,
// duplicate group names, neither or both of focus and baseline, a focus, baseline or
// versus that is not a group. A group with a single run is reported in Table 1 and left out of the
// tests with a note saying why.
Report make_report(const std::vector<RunGroup>& groups, const ReportOptions& options);

// How Table 1 (or Table 3 when `transfer`) prints a metric: the mean is divided by `scale`
// and rounded half away from zero to `decimals`.
struct TableDigits {
  double scale = 1;
  int decimals = 0;
};
TableDigits table_digits(Metric metric, bool transfer);

enum class ReportFormat { kMarkdown, kCsv, kJson, kLatex };
// "md", "csv", "json", "latex"; throws std::invalid_argument otherwise.
ReportFormat parse_report_format(std::string_view name);
std::string format_report(const Report& report, ReportFormat format);

}  // namespace fragaria::rl
