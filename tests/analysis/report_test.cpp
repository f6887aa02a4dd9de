// make_report: the protocol's bookkeeping (which groups are tested, which
// pairs, the Bonferroni factor, the notes) on hand-made logs.
#include "rl/analysis/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rl/analysis/statistics.h"

namespace fragaria::rl {
namespace {

// 12 epochs; `level` moves every column, `wiggle` makes runs differ.
EpochsLog log_of(double level, double wiggle) {
  EpochsLog log;
  log.file = "hand.csv";
  for (int e = 1; e <= 12; ++e) {
    const double x = e + wiggle * ((e * 7) % 5);
    EpochRow row;
    row.epoch = 1980 * e;
    row.success_count = 1;
    row.reset_count = 2;
    row.success_rate = 0.02 * x * level;
    row.reward = 100 * x * x * level;  // skewed within a run
    row.collision = e;
    row.timeout = static_cast<std::int64_t>(3 * e + level);
    row.first_success = static_cast<std::int64_t>(1000 * level + 10 * wiggle);
    row.angle_error = 0.3 / (x * level);
    log.rows.push_back(row);
  }
  return log;
}

RunGroup group(const std::string& name, double level, int runs) {
  RunGroup g{name, {}};
  for (int r = 0; r < runs; ++r) {
    g.runs.push_back(log_of(level, 0.1 * (r + 1)));
    g.runs.back().file = name + "/seed_" + std::to_string(r) + "/epoch_stats.csv";
    g.runs.back().steps_per_epoch = 1980;
  }
  return g;
}

TEST(Report, BadGroupsAreBadInput) {
  ReportOptions o;
  o.baseline = "A";
  EXPECT_THROW(make_report({}, o), std::invalid_argument);
  EXPECT_THROW(make_report({group("A", 1, 2), RunGroup{"B", {}}}, o), std::invalid_argument);
  EXPECT_THROW(make_report({group("A", 1, 2), group("A", 2, 2)}, o), std::invalid_argument);
  o.baseline = "Z";
  EXPECT_THROW(make_report({group("A", 1, 2), group("B", 2, 2)}, o), std::invalid_argument);
  o.baseline = "A";
  o.focus = "B";  // both directions at once
  EXPECT_THROW(make_report({group("A", 1, 2), group("B", 2, 2)}, o), std::invalid_argument);
  o.baseline.clear();
  o.focus.clear();  // neither
  EXPECT_THROW(make_report({group("A", 1, 2), group("B", 2, 2)}, o), std::invalid_argument);
  o.focus = "Z";
  EXPECT_THROW(make_report({group("A", 1, 2), group("B", 2, 2)}, o), std::invalid_argument);
  EXPECT_THROW(parse_report_format("xml"), std::invalid_argument);
  EXPECT_EQ(parse_report_format("latex"), ReportFormat::kLatex);
}

TEST(Report, Table1IsMeanAndStandardErrorOverRuns) {
  ReportOptions o;
  o.baseline = "A";
  const auto r = make_report({group("A", 1, 3), group("B", 2, 1)}, o);
  ASSERT_EQ(r.table1.size(), 2u);
  // TO: final timeout = 36 + level for every run.
  EXPECT_DOUBLE_EQ(r.table1[0].metrics[1].mean, 37.0);
  EXPECT_DOUBLE_EQ(r.table1[0].metrics[1].standard_error, 0.0);
  // FS: 1001, 1002, 1003: mean 1002; the population sd sqrt(2/3) over sqrt(3) runs gives
  // the standard error sqrt(2) / 3 (sample sd would give 1 / sqrt(3)).
  EXPECT_NEAR(r.table1[0].metrics[0].mean, 1002.0, 1e-9);
  EXPECT_NEAR(r.table1[0].metrics[0].standard_error, std::sqrt(2.0) / 3.0, 1e-12);
  // The single-run group is in Table 1, not tested, and the report says why.
  EXPECT_TRUE(std::isnan(r.table1[1].metrics[0].standard_error));
  EXPECT_TRUE(r.comparisons.empty());
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_NE(r.notes[0].find("'B' has a single run"), std::string::npos);
}

const Comparison& row_of(const Report& r, const std::string& group, const std::string& reference,
                         Metric metric) {
  for (const auto& c : r.comparisons)
    if (c.group == group && c.reference == reference && c.metric == metric) return c;
  throw std::logic_error("no comparison " + group + " vs " + reference);
}

const GroupSummary& summary_of(const Report& r, const std::string& name) {
  for (const auto& g : r.table1)
    if (g.name == name) return g;
  throw std::logic_error("no group " + name);
}

TEST(Report, BaselinePairsAndBonferroni) {
  ReportOptions o;
  o.baseline = "A";
  const std::vector<RunGroup> groups = {group("A", 1, 3), group("B", 1.5, 3), group("C", 2, 3)};
  const auto r = make_report(groups, o);
  ASSERT_EQ(r.comparisons.size(), 10u);  // (B vs A, C vs A) x 5 metrics
  ASSERT_EQ(r.omnibus.size(), 5u);
  for (const auto& c : r.comparisons) {
    SCOPED_TRACE(c.group + " " + std::string(metric_name(c.metric)));
    EXPECT_EQ(c.reference, "A");
    EXPECT_EQ(c.n_group, 30u);
    const auto m = static_cast<std::size_t>(
        std::find(kAllMetrics.begin(), kAllMetrics.end(), c.metric) - kAllMetrics.begin());
    const double a = summary_of(r, c.group).metrics[m].mean;
    const double b = summary_of(r, c.reference).metrics[m].mean;
    EXPECT_NEAR(c.relative_improvement_exact, (a - b) / std::abs(b), 1e-12);
    // Table 2's p is Mann-Whitney U, uncorrected, whatever the omnibus protocol chose.
    const auto ga = pooled_last_epochs(groups[c.group == "B" ? 1 : 2].runs, c.metric);
    const auto gb = pooled_last_epochs(groups[0].runs, c.metric);
    EXPECT_DOUBLE_EQ(c.p_value, stats::mann_whitney_u(ga, gb).p_value);
    EXPECT_EQ(c.comparisons, 2u);
    EXPECT_DOUBLE_EQ(c.p_bonferroni, std::min(1.0, 2 * c.p_value));
    if (c.protocol_test == "Tukey HSD") {
      const std::vector<std::vector<double>> all = {pooled_last_epochs(groups[0].runs, c.metric),
                                                    pooled_last_epochs(groups[1].runs, c.metric),
                                                    pooled_last_epochs(groups[2].runs, c.metric)};
      const std::size_t i = c.group == "B" ? 1 : 2;
      for (const auto& t : stats::tukey_hsd(all))
        if (t.i == 0 && t.j == i) {
          EXPECT_DOUBLE_EQ(c.protocol_p, t.p_value);
        }
    } else {
      EXPECT_EQ(c.protocol_test, "Mann-Whitney U, Bonferroni ×2");
      EXPECT_DOUBLE_EQ(c.protocol_p, c.p_bonferroni);
    }
  }
  // FS: C's runs 2001..2003 and A's 1001..1003 print as 2.0 and 1.0 thousand steps, so the
  // relative improvement on the printed means is exactly +100 %, and 1000 / 1002 exact.
  EXPECT_DOUBLE_EQ(row_of(r, "C", "A", Metric::FS).relative_improvement, 1.0);
  EXPECT_DOUBLE_EQ(row_of(r, "C", "A", Metric::FS).relative_improvement_exact, 1000.0 / 1002.0);
  // As the paper's Table 2 reads: per comparison, its metrics PS, AR, AE, TO, FS.
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(r.comparisons[i].group, i < 5 ? "B" : "C");
    EXPECT_EQ(r.comparisons[i].metric, kTable2Metrics[i % 5]);
  }
  o.all_pairs = true;
  const auto all = make_report(groups, o);
  ASSERT_EQ(all.comparisons.size(), 15u);
  EXPECT_EQ(all.comparisons[10].group, "C");
  EXPECT_EQ(all.comparisons[10].reference, "B");
  EXPECT_EQ(all.comparisons[10].comparisons, 3u);  // the factor follows the comparisons made
}

TEST(Report, AFocusGroupAgainstEachOther) {
  ReportOptions o;
  o.focus = "C";
  const auto r =
      make_report({group("A", 1, 3), group("B", 1.5, 3), group("C", 2, 3), group("D", 3, 1)}, o);
  ASSERT_EQ(r.comparisons.size(), 10u);  // C vs A, C vs B (D has one run) x 5 metrics
  EXPECT_EQ(r.comparisons[0].group, "C");
  EXPECT_EQ(r.comparisons[0].reference, "A");
  EXPECT_EQ(r.comparisons[5].group, "C");
  EXPECT_EQ(r.comparisons[5].reference, "B");
  for (const auto& c : r.comparisons) EXPECT_EQ(c.comparisons, 2u);
  // The direction turns the sign: C vs A on FS is +100 % here, A vs C is -50 %.
  EXPECT_DOUBLE_EQ(row_of(r, "C", "A", Metric::FS).relative_improvement, 1.0);
  ReportOptions back;
  back.baseline = "C";
  const auto b = make_report({group("A", 1, 3), group("C", 2, 3)}, back);
  const Comparison& a_vs_c = row_of(b, "A", "C", Metric::FS);
  EXPECT_DOUBLE_EQ(a_vs_c.relative_improvement, -0.5);
  EXPECT_EQ(a_vs_c.comparisons, 1u);
  EXPECT_DOUBLE_EQ(a_vs_c.p_bonferroni, a_vs_c.p_value);
  // --versus narrows the comparisons, and the Bonferroni factor with them.
  o.versus = {"B"};
  const auto narrow =
      make_report({group("A", 1, 3), group("B", 1.5, 3), group("C", 2, 3), group("D", 3, 1)}, o);
  ASSERT_EQ(narrow.comparisons.size(), 5u);
  EXPECT_EQ(narrow.comparisons[0].reference, "B");
  EXPECT_EQ(narrow.comparisons[0].comparisons, 1u);
  o.versus = {"C"};
  EXPECT_THROW(make_report({group("A", 1, 3), group("C", 2, 3)}, o), std::invalid_argument);
}

TEST(Report, VersusAlsoLimitsAllPairsAndTheOmnibusReadsAsTable2) {
  ReportOptions o;
  o.focus = "A";
  o.versus = {"B", "C"};
  o.all_pairs = true;
  const std::vector<RunGroup> groups = {group("A", 1, 3), group("B", 1.5, 3), group("C", 2, 3),
                                        group("D", 3, 3)};
  const auto r = make_report(groups, o);
  // A vs B, A vs C and the one pair of the kept others, C vs B; D is in no comparison.
  ASSERT_EQ(r.comparisons.size(), 15u);
  for (const auto& c : r.comparisons) {
    EXPECT_NE(c.group, "D");
    EXPECT_NE(c.reference, "D");
    EXPECT_EQ(c.comparisons, 3u);
  }
  EXPECT_EQ(r.comparisons[10].group, "C");
  EXPECT_EQ(r.comparisons[10].reference, "B");
  ASSERT_EQ(r.omnibus.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(r.omnibus[i].metric, kTable2Metrics[i]);
  const std::string md = format_report(r, ReportFormat::kMarkdown);
  EXPECT_NE(md.find("(beside Table 2)"), std::string::npos);
  o.transfer = true;
  const std::string t3 = format_report(make_report(groups, o), ReportFormat::kMarkdown);
  EXPECT_NE(t3.find("(beside Table 3)"), std::string::npos) << t3;
  EXPECT_EQ(t3.find("Table 2"), std::string::npos) << t3;
}

TEST(Report, RunsThatNeverSucceededAreSaid) {
  ReportOptions o;
  o.focus = "A";
  std::vector<RunGroup> groups = {group("A", 1, 3), group("K16", 2, 3)};
  for (std::size_t r = 0; r < 2; ++r)
    for (auto& row : groups[1].runs[r].rows) row.first_success = 0;
  for (auto& row : groups[1].runs[0].rows) row.angle_error = 0;
  const auto rep = make_report(groups, o);
  ASSERT_EQ(rep.notes.size(), 1u);
  EXPECT_EQ(rep.notes[0],
            "group 'K16': 2 of 3 runs never succeeded; their FS is 0 (the logs' first_success) "
            "and counts in the mean, which is then not a time to first success; 1 of them never "
            "picked a fruit, so their AE is 0");
  // (0 + 0 + 2003) / 3: the zeros count.
  EXPECT_DOUBLE_EQ(summary_of(rep, "K16").metrics[0].mean, 2003.0 / 3.0);
}

TEST(Report, RunsThatCannotBeComparedAreSaid) {
  EXPECT_TRUE(comparability_notes({group("A", 1, 3), group("B", 2, 3)}).empty());
  // The same file in two groups, however its path is written.
  std::vector<RunGroup> twice = {group("A", 1, 2), group("B", 2, 2)};
  twice[1].runs[1].file = "./A/x/../seed_1/epoch_stats.csv";
  EXPECT_EQ(comparability_notes(twice),
            std::vector<std::string>{"./A/x/../seed_1/epoch_stats.csv is in group 'A' and in "
                                     "group 'B'"});
  // Within a group: steps per epoch and lengths.
  std::vector<RunGroup> mixed = {group("A", 1, 2), group("B", 2, 2)};
  mixed[0].runs[1].steps_per_epoch = 200;
  mixed[0].runs[1].rows.resize(10);
  EXPECT_EQ(comparability_notes(mixed),
            (std::vector<std::string>{
                "group 'A': its runs differ in steps per epoch (200, 1980), so their epochs are "
                "not the same stage of training",
                "group 'A': its runs differ in length (10, 12 epochs), so their last 10 epochs "
                "are at different steps"}));
  // Between groups that each agree.
  std::vector<RunGroup> between = {group("A", 1, 2), group("B", 2, 2)};
  for (auto& run : between[1].runs) run.rows.resize(11);
  EXPECT_EQ(comparability_notes(between),
            std::vector<std::string>{"the groups differ in length (11, 12 epochs): their last 10 "
                                     "epochs are at different steps of training"});
  ReportOptions o;
  o.focus = "A";
  EXPECT_EQ(make_report(between, o).notes, comparability_notes(between));
}

TEST(Report, Table3RoundsFsToSteps) {
  EXPECT_EQ(table_digits(Metric::FS, false).scale, 1e3);
  EXPECT_EQ(table_digits(Metric::FS, false).decimals, 1);
  EXPECT_EQ(table_digits(Metric::FS, true).scale, 1.0);
  EXPECT_EQ(table_digits(Metric::FS, true).decimals, 0);
  ReportOptions o;
  o.focus = "C";
  o.transfer = true;
  // On steps, FS 2002 vs 1002: +99.8 % (1000 / 1002, to the printed steps).
  const auto r = make_report({group("A", 1, 3), group("C", 2, 3)}, o);
  EXPECT_DOUBLE_EQ(row_of(r, "C", "A", Metric::FS).relative_improvement, 1000.0 / 1002.0);
  const std::string md = format_report(r, ReportFormat::kMarkdown);
  EXPECT_NE(md.find("| C | 2,002 | 38 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace fragaria::rl
