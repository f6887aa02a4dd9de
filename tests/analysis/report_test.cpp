// make_report: the protocol's bookkeeping (which groups are tested, which
// pairs, the Bonferroni factor, the notes) on hand-made logs.
#include "rl/analysis/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fragaria::rl {
namespace {

// 12 epochs; `level` moves every column, `wiggle` makes runs differ.
RunLog log_of(double level, double wiggle) {
  RunLog log;
  log.file = "hand.csv";
  for (int e = 1; e <= 12; ++e) {
    const double x = e + wiggle * ((e * 7) % 5);
    log.epoch_steps.push_back(1980.0 * e);
    log.success_count.push_back(1);
    log.reset_count.push_back(2);
    log.success_rate.push_back(0.02 * x * level);
    log.reward.push_back(100 * x * x * level);  // skewed within a run
    log.collision.push_back(x);
    log.timeout.push_back(3 * e + level);
    log.first_success.push_back(1000 * level + wiggle);
    log.angle_error.push_back(0.3 / (x * level));
  }
  return log;
}

RunGroup group(const std::string& name, double level, int runs) {
  RunGroup g{name, {}};
  for (int r = 0; r < runs; ++r) g.runs.push_back(log_of(level, 0.1 * (r + 1)));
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
  // FS: 1000 + wiggle over wiggles 0.1, 0.2, 0.3: mean 1000.2, SE 0.1 / sqrt(3).
  EXPECT_NEAR(r.table1[0].metrics[0].mean, 1000.2, 1e-9);
  EXPECT_NEAR(r.table1[0].metrics[0].standard_error, 0.1 / std::sqrt(3.0), 1e-9);
  // The single-run group is in Table 1, not tested, and the report says why.
  EXPECT_TRUE(std::isnan(r.table1[1].metrics[0].standard_error));
  EXPECT_TRUE(r.comparisons.empty());
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_NE(r.notes[0].find("'B' has a single run"), std::string::npos);
}

TEST(Report, BaselinePairsAndBonferroni) {
  ReportOptions o;
  o.baseline = "A";
  const auto r = make_report({group("A", 1, 3), group("B", 1.5, 3), group("C", 2, 3)}, o);
  ASSERT_EQ(r.comparisons.size(), 10u);  // (B vs A, C vs A) x 5 metrics
  ASSERT_EQ(r.omnibus.size(), 5u);
  for (const auto& c : r.comparisons) {
    EXPECT_EQ(c.reference, "A");
    EXPECT_EQ(c.n_group, 30u);
    EXPECT_NEAR(c.relative_improvement,
                (c.mean_group - c.mean_reference) / std::abs(c.mean_reference), 1e-12);
    if (c.test.rfind("Mann-Whitney", 0) == 0) {
      EXPECT_DOUBLE_EQ(c.p_value, std::min(1.0, 2 * c.p_uncorrected));
      EXPECT_NE(c.test.find("Bonferroni x2"), std::string::npos);
    } else {
      EXPECT_EQ(c.test, "Tukey HSD");
      EXPECT_DOUBLE_EQ(c.p_value, c.p_uncorrected);
    }
  }
  o.all_pairs = true;
  const auto all = make_report({group("A", 1, 3), group("B", 1.5, 3), group("C", 2, 3)}, o);
  ASSERT_EQ(all.comparisons.size(), 15u);
  EXPECT_EQ(all.comparisons[2].group, "C");
  EXPECT_EQ(all.comparisons[2].reference, "B");
}

}  // namespace
}  // namespace fragaria::rl
