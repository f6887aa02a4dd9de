// Building the tables: Table 1's means and standard errors, the omnibus protocol per
// metric and Table 2's comparisons (docs/statistics.md). Printing is report_format.cpp.
#include "sim/input/input_error.h"
#include "rl/analysis/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "rl/analysis/statistics.h"
#include "rl/analysis/table_text.h"

namespace fragaria::rl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t metric_index(Metric m) {
  return static_cast<std::size_t>(std::find(kAllMetrics.begin(), kAllMetrics.end(), m) -
                                  kAllMetrics.begin());
}

std::vector<double> group_metric_values(const RunGroup& g, Metric m) {
  std::vector<double> v;
  for (const auto& run : g.runs) v.push_back(run_metrics(run).value(m));
  return v;
}

// A mean as Table 1 (or 3) prints it, back in the metric's own unit.
double printed_mean(double mean, Metric m, bool transfer) {
  const TableDigits d = table_digits(m, transfer);
  return rounded_half_away(mean / d.scale, d.decimals) * d.scale;
}

double relative_or_nan(double value, double reference) {
  return reference == 0.0 ? kNaN : stats::relative_improvement(value, reference);
}

std::string p_words(double p) {
  if (std::isnan(p)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", p);
  return buf;
}

// The omnibus protocol (paper Section 2.5) on the pooled samples of one metric, and
// Table 2's rows for `pairs` (group, reference) of `testable`.
void test_metric(Metric metric, const std::vector<const RunGroup*>& testable,
                 const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                 const std::vector<GroupSummary>& table1_testable, const ReportOptions& options,
                 Report& report) {
  std::vector<std::vector<double>> samples;
  OmnibusOutcome out;
  out.metric = metric;
  for (const auto* g : testable) {
    samples.push_back(pooled_last_epochs(g->runs, metric));
    out.groups.push_back(g->name);
  }
  std::string not_normal;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto sw = stats::shapiro_wilk(samples[i]);
    out.shapiro_p.push_back(sw.p_value);
    if (!(sw.p_value > options.alpha)) {
      if (!not_normal.empty()) not_normal += ", ";
      not_normal += out.groups[i] + (std::isnan(sw.p_value) ? " (constant)" : "");
    }
  }
  out.levene_p = kNaN;
  if (not_normal.empty()) {
    out.levene_p = stats::levene(samples).p_value;
    out.parametric = out.levene_p > options.alpha;
    out.reason = out.parametric ? "Shapiro-Wilk accepts normality in every group and Levene "
                                  "accepts equal variances"
                                : "normal, but Levene rejects equal variances";
  } else {
    out.reason = "Shapiro-Wilk rejects normality for " + not_normal;
  }
  std::vector<double> tukey_p;  // indexed like `pairs`
  if (out.parametric) {
    const auto f = stats::one_way_anova(samples);
    out.test = "ANOVA";
    out.statistic = f.statistic;
    out.p_value = f.p_value;
    out.post_hoc = "Tukey HSD";
    const auto tukey = stats::tukey_hsd(samples);
    for (const auto& [a, b] : pairs) {
      for (const auto& t : tukey) {
        if ((t.i == a && t.j == b) || (t.i == b && t.j == a)) tukey_p.push_back(t.p_value);
      }
    }
  } else {
    const auto h = stats::kruskal_wallis(samples);
    out.test = "Kruskal-Wallis";
    out.statistic = h.statistic;
    out.p_value = h.p_value;
    out.post_hoc = "Mann-Whitney U, Bonferroni ×" + std::to_string(pairs.size());
  }
  if (!(out.p_value < options.alpha)) {
    out.reason += "; " + out.test + " p = " + p_words(out.p_value) + " is not significant at " +
                  p_words(options.alpha) + ": post hoc shown for reference";
  }

  const std::size_t m = metric_index(metric);
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const auto [a, b] = pairs[c];
    Comparison row;
    row.group = out.groups[a];
    row.reference = out.groups[b];
    row.metric = metric;
    row.n_group = samples[a].size();
    row.n_reference = samples[b].size();
    row.pooled_mean_group = stats::mean(samples[a]);
    row.pooled_mean_reference = stats::mean(samples[b]);
    const double mean_a = table1_testable[a].metrics[m].mean;
    const double mean_b = table1_testable[b].metrics[m].mean;
    row.relative_improvement = relative_or_nan(printed_mean(mean_a, metric, options.transfer),
                                               printed_mean(mean_b, metric, options.transfer));
    row.relative_improvement_exact = relative_or_nan(mean_a, mean_b);
    row.cohens_d = stats::cohens_d(samples[a], samples[b]);
    row.p_value = stats::mann_whitney_u(samples[a], samples[b]).p_value;
    row.comparisons = pairs.size();
    row.p_bonferroni = stats::bonferroni(row.p_value, pairs.size());
    row.protocol_test = out.post_hoc;
    row.protocol_p = out.parametric ? tukey_p[c] : row.p_bonferroni;
    report.comparisons.push_back(row);
  }
  report.omnibus.push_back(std::move(out));
}

}  // namespace

TableDigits table_digits(Metric metric, bool transfer) {
  switch (metric) {
    case Metric::FS:
      return transfer ? TableDigits{1, 0} : TableDigits{1e3, 1};
    case Metric::TO:
      return {1, 0};
    case Metric::AE:
      return {1, 3};
    case Metric::AR:
      return {1e4, 2};
    case Metric::PS:
      return {1, 3};
  }
  return {1, 3};
}

std::vector<std::string> comparability_notes(const std::vector<RunGroup>& groups) {
  std::vector<std::string> notes;
  // The same file in two groups.
  std::map<std::filesystem::path, std::string> owner;
  for (const auto& g : groups) {
    for (const auto& run : g.runs) {
      if (run.file.empty()) continue;
      const auto key = std::filesystem::absolute(run.file).lexically_normal();
      const auto [at, added] = owner.emplace(key, g.name);
      if (!added && at->second != g.name)
        notes.push_back(run.file.string() + " is in group '" + at->second + "' and in group '" +
                        g.name + "'");
    }
  }
  // Steps per epoch and epoch counts, "N (a, b)" for the distinct values of a set of runs.
  const auto distinct = [](const std::vector<const EpochsLog*>& runs, auto value) {
    std::set<std::int64_t> values;
    for (const auto* r : runs) values.insert(value(*r));
    return values;
  };
  const auto listed = [](const std::set<std::int64_t>& values) {
    std::string text;
    for (const auto v : values) text += (text.empty() ? "" : ", ") + std::to_string(v);
    return text;
  };
  const auto steps = [](const EpochsLog& r) { return r.steps_per_epoch; };
  const auto epochs = [](const EpochsLog& r) { return static_cast<std::int64_t>(r.epochs()); };
  std::vector<const EpochsLog*> all;
  bool within = false;
  for (const auto& g : groups) {
    std::vector<const EpochsLog*> runs;
    for (const auto& r : g.runs) runs.push_back(&r);
    all.insert(all.end(), runs.begin(), runs.end());
    const auto s = distinct(runs, steps), e = distinct(runs, epochs);
    if (s.size() > 1)
      notes.push_back("group '" + g.name + "': its runs differ in steps per epoch (" + listed(s) +
                      "), so their epochs are not the same stage of training");
    if (e.size() > 1)
      notes.push_back("group '" + g.name + "': its runs differ in length (" + listed(e) +
                      " epochs), so their last 10 epochs are at different steps");
    within = within || s.size() > 1 || e.size() > 1;
  }
  if (!within && groups.size() > 1) {
    const auto s = distinct(all, steps), e = distinct(all, epochs);
    std::string what;
    if (s.size() > 1) what = "steps per epoch (" + listed(s) + ")";
    if (e.size() > 1) what += (what.empty() ? "" : " and ") + std::string("length (") + listed(e) + " epochs)";
    if (!what.empty())
      notes.push_back("the groups differ in " + what +
                      ": their last 10 epochs are at different steps of training");
  }
  return notes;
}

Report make_report(const std::vector<RunGroup>& groups, const ReportOptions& options) {
  if (groups.empty()) throw InputError("report: no groups given");
  std::set<std::string> names;
  for (const auto& g : groups) {
    if (g.name.empty()) throw InputError("report: a group has an empty name");
    if (!names.insert(g.name).second) {
      throw InputError("report: group '" + g.name + "' given twice");
    }
    if (g.runs.empty()) throw InputError("report: group '" + g.name + "' has no runs");
  }
  if (options.focus.empty() == options.baseline.empty()) {
    throw InputError("report: give either a focus group or a baseline group");
  }
  const std::string& anchor = options.focus.empty() ? options.baseline : options.focus;
  const char* role = options.focus.empty() ? "baseline" : "focus";
  if (!names.count(anchor)) {
    throw InputError(std::string("report: ") + role + " '" + anchor +
                                "' is not one of the groups");
  }

  Report report;
  report.notes = comparability_notes(groups);
  report.transfer = options.transfer;
  report.focus = options.focus;
  report.baseline = options.baseline;
  report.versus = options.versus;
  for (const auto& g : groups) {
    GroupSummary s;
    s.name = g.name;
    s.runs = g.runs.size();
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      const auto values = group_metric_values(g, kAllMetrics[m]);
      s.metrics[m] = {stats::mean(values), stats::standard_error(values, 0)};
    }
    report.table1.push_back(s);
    // FS is the log's first_success, 0 for a run that never succeeded, and AE is 0 for a
    // run that never picked: both count in the means as the paper's own tables count them,
    // and both look better than they are, so the report says so.
    std::size_t never = 0, no_pick = 0;
    for (const auto& run : g.runs) {
      if (run.rows.empty() || run.rows.back().first_success != 0) continue;
      ++never;
      if (run.rows.back().angle_error == 0) ++no_pick;
    }
    if (never > 0) {
      std::string note = "group '" + g.name + "': " + std::to_string(never) + " of " +
                         std::to_string(g.runs.size()) +
                         " runs never succeeded; their FS is 0 (the logs' first_success) and "
                         "counts in the mean, which is then not a time to first success";
      if (no_pick > 0)
        note += "; " + std::to_string(no_pick) + " of them never picked a fruit, so their AE is 0";
      report.notes.push_back(note);
    }
  }

  // Only groups of two or more runs are tested: with one seed there is no
  // between-seed spread, so neither its standard error nor a test across
  // methods means anything.
  std::vector<const RunGroup*> testable;
  std::vector<GroupSummary> table1_testable;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i].runs.size() >= 2) {
      testable.push_back(&groups[i]);
      table1_testable.push_back(report.table1[i]);
    } else {
      report.notes.push_back("group '" + groups[i].name +
                             "' has a single run: Table 1 only; testing needs at least 2 runs "
                             "per group (one seed has no between-seed spread)");
    }
  }
  std::ptrdiff_t at = -1;
  for (std::size_t i = 0; i < testable.size(); ++i)
    if (testable[i]->name == anchor) at = static_cast<std::ptrdiff_t>(i);
  for (const auto& name : options.versus) {
    if (!names.count(name)) {
      throw InputError("report: versus '" + name + "' is not one of the groups");
    }
    if (name == anchor) {
      throw InputError("report: versus '" + name + "' is the " + role + " itself");
    }
  }
  const auto compared = [&](const std::string& name) {
    return options.versus.empty() ||
           std::find(options.versus.begin(), options.versus.end(), name) != options.versus.end();
  };
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (group, reference) in `testable`
  if (at >= 0) {
    const auto anchor_index = static_cast<std::size_t>(at);
    for (std::size_t i = 0; i < testable.size(); ++i) {
      if (i == anchor_index || !compared(testable[i]->name)) continue;
      pairs.push_back(options.focus.empty() ? std::pair{i, anchor_index}
                                            : std::pair{anchor_index, i});
    }
  }
  if (options.all_pairs) {
    // Every pair of the other groups that --versus keeps.
    for (std::size_t j = 0; j < testable.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        if (static_cast<std::ptrdiff_t>(i) == at || static_cast<std::ptrdiff_t>(j) == at) continue;
        if (!compared(testable[i]->name) || !compared(testable[j]->name)) continue;
        pairs.emplace_back(j, i);
      }
    }
  }
  if (testable.size() < 2) {
    report.notes.push_back("no tests: fewer than 2 groups have at least 2 runs");
    return report;
  }
  if (pairs.empty()) {
    report.notes.push_back(std::string("no tests: the ") + role + " '" + anchor +
                           "' cannot be tested (use --all-pairs to compare the other groups)");
    return report;
  }
  // In the order of Table 2's metrics, so that the omnibus rows read as Table 2 does.
  for (Metric m : kTable2Metrics) test_metric(m, testable, pairs, table1_testable, options, report);
  // As the paper's Table 2 reads: each comparison in turn, its metrics PS, AR, AE, TO, FS.
  const auto pair_of = [&](const Comparison& c) {
    return std::find_if(pairs.begin(), pairs.end(),
                        [&](const auto& p) {
                          return testable[p.first]->name == c.group &&
                                 testable[p.second]->name == c.reference;
                        }) -
           pairs.begin();
  };
  const auto table2_rank = [](Metric m) {
    return std::find(kTable2Metrics.begin(), kTable2Metrics.end(), m) - kTable2Metrics.begin();
  };
  std::stable_sort(report.comparisons.begin(), report.comparisons.end(),
                   [&](const Comparison& a, const Comparison& b) {
                     const auto pa = pair_of(a), pb = pair_of(b);
                     return pa != pb ? pa < pb : table2_rank(a.metric) < table2_rank(b.metric);
                   });
  return report;
}

ReportFormat parse_report_format(std::string_view name) {
  if (name == "md") return ReportFormat::kMarkdown;
  if (name == "csv") return ReportFormat::kCsv;
  if (name == "json") return ReportFormat::kJson;
  if (name == "latex") return ReportFormat::kLatex;
  throw InputError("--format: '" + std::string(name) +
                              "' is not one of md, csv, json, latex");
}

}  // namespace fragaria::rl
