#include "rl/analysis/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "rl/analysis/statistics.h"

namespace fragaria::rl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(const char* format, double v) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
std::string p_text(double p) {
  if (std::isnan(p)) return "n/a";
  if (p == 0) return "< 1e-300";
  return fmt(p < 1e-3 ? "%.2e" : "%.4f", p);
}

// The paper's Table 1 scaling and decimals per metric.
double table_scale(Metric m) {
  return m == Metric::FS ? 1e3 : m == Metric::AR ? 1e4 : 1.0;
}
int table_decimals(Metric m) {
  switch (m) {
    case Metric::FS:
      return 1;
    case Metric::TO:
      return 0;
    case Metric::AE:
      return 3;
    case Metric::AR:
      return 2;
    case Metric::PS:
      return 3;
  }
  return 3;
}
std::string metric_header(Metric m, bool latex) {
  switch (m) {
    case Metric::FS:
      return latex ? "FS ($\\times 10^3$)" : "FS (x10^3)";
    case Metric::TO:
      return "TO";
    case Metric::AE:
      return "AE (rad)";
    case Metric::AR:
      return latex ? "AR ($\\times 10^4$)" : "AR (x10^4)";
    case Metric::PS:
      return "PS";
  }
  return "?";
}
std::string mean_se_text(const MetricSummary& s, Metric m, const char* pm) {
  char format[16];
  std::snprintf(format, sizeof format, "%%.%df", table_decimals(m));
  const double scale = table_scale(m);
  return fmt(format, s.mean / scale) + pm + fmt(format, s.standard_error / scale);
}

std::vector<double> group_metric_values(const RunGroup& g, Metric m) {
  std::vector<double> v;
  for (const auto& run : g.runs) v.push_back(run_metrics(run).value(m));
  return v;
}

// The omnibus protocol (paper Section 2.5) on the pooled samples of one metric.
void test_metric(Metric metric, const std::vector<const RunGroup*>& testable,
                 const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                 const ReportOptions& options, Report& report) {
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
      not_normal += out.groups[i] +
                    (std::isnan(sw.p_value) ? " (constant)" : " (p = " + p_text(sw.p_value) + ")");
    }
  }
  out.levene_p = kNaN;
  if (not_normal.empty()) {
    out.levene_p = stats::levene(samples).p_value;
    out.parametric = out.levene_p > options.alpha;
    out.reason =
        out.parametric
            ? "Shapiro-Wilk accepts normality in every group and Levene accepts equal variances (p "
              "= " +
                  p_text(out.levene_p) + ")"
            : "normal, but Levene rejects equal variances (p = " + p_text(out.levene_p) + ")";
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
    out.post_hoc = "Mann-Whitney U, Bonferroni x" + std::to_string(pairs.size());
  }
  const bool significant = out.p_value < options.alpha;
  const std::string omnibus_text =
      out.test + " p = " + p_text(out.p_value) +
      (significant ? ""
                   : std::string(" is not significant at ") + fmt("%g", options.alpha) +
                         ": post hoc shown for reference");

  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const auto [a, b] = pairs[c];
    Comparison row;
    row.group = out.groups[a];
    row.reference = out.groups[b];
    row.metric = metric;
    row.n_group = samples[a].size();
    row.n_reference = samples[b].size();
    row.mean_group = stats::mean(samples[a]);
    row.mean_reference = stats::mean(samples[b]);
    row.relative_improvement = stats::relative_improvement(row.mean_group, row.mean_reference);
    row.cohens_d = stats::cohens_d(samples[a], samples[b]);
    if (out.parametric) {
      row.p_value = row.p_uncorrected = tukey_p[c];
      row.test = "Tukey HSD";
    } else {
      const auto u = stats::mann_whitney_u(samples[a], samples[b]);
      row.p_uncorrected = u.p_value;
      row.p_value = stats::bonferroni(u.p_value, pairs.size());
      row.test = std::string("Mann-Whitney U (") + (u.exact ? "exact" : "asymptotic") + ")" +
                 (pairs.size() > 1 ? ", Bonferroni x" + std::to_string(pairs.size()) : "");
    }
    row.reason = out.reason + "; " + omnibus_text;
    report.comparisons.push_back(row);
  }
  report.omnibus.push_back(std::move(out));
}

}  // namespace

Report make_report(const std::vector<RunGroup>& groups, const ReportOptions& options) {
  if (groups.empty()) throw std::invalid_argument("report: no groups given");
  std::set<std::string> names;
  for (const auto& g : groups) {
    if (g.name.empty()) throw std::invalid_argument("report: a group has an empty name");
    if (!names.insert(g.name).second) {
      throw std::invalid_argument("report: group '" + g.name + "' given twice");
    }
    if (g.runs.empty()) throw std::invalid_argument("report: group '" + g.name + "' has no runs");
  }
  const auto baseline_it = std::find_if(
      groups.begin(), groups.end(), [&](const RunGroup& g) { return g.name == options.baseline; });
  if (baseline_it == groups.end()) {
    throw std::invalid_argument("report: baseline '" + options.baseline +
                                "' is not one of the groups");
  }

  Report report;
  report.transfer = options.transfer;
  report.baseline = options.baseline;
  for (const auto& g : groups) {
    GroupSummary s;
    s.name = g.name;
    s.runs = g.runs.size();
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      const auto values = group_metric_values(g, kAllMetrics[m]);
      s.metrics[m] = {stats::mean(values), stats::standard_error(values)};
    }
    report.table1.push_back(s);
  }

  // Only groups of two or more runs are tested: with one seed there is no
  // between-seed spread, so neither its standard error nor a test across
  // methods means anything.
  std::vector<const RunGroup*> testable;
  for (const auto& g : groups) {
    if (g.runs.size() >= 2) {
      testable.push_back(&g);
    } else {
      report.notes.push_back("group '" + g.name +
                             "' has a single run: Table 1 only; testing needs at least 2 runs "
                             "per group (one seed has no between-seed spread)");
    }
  }
  const auto index_of = [&](const std::string& name) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < testable.size(); ++i) {
      if (testable[i]->name == name) return static_cast<std::ptrdiff_t>(i);
    }
    return -1;
  };
  const std::ptrdiff_t base = index_of(options.baseline);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (group, reference) in `testable`
  if (base >= 0) {
    for (std::size_t i = 0; i < testable.size(); ++i) {
      if (static_cast<std::ptrdiff_t>(i) != base)
        pairs.emplace_back(i, static_cast<std::size_t>(base));
    }
  }
  if (options.all_pairs) {
    for (std::size_t j = 0; j < testable.size(); ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        if (static_cast<std::ptrdiff_t>(i) == base || static_cast<std::ptrdiff_t>(j) == base)
          continue;
        pairs.emplace_back(j, i);
      }
    }
  }
  if (testable.size() < 2) {
    report.notes.push_back("no tests: fewer than 2 groups have at least 2 runs");
    return report;
  }
  if (pairs.empty()) {
    report.notes.push_back("no tests: the baseline '" + options.baseline +
                           "' cannot be tested (use --all-pairs to compare the other groups)");
    return report;
  }
  for (Metric m : kAllMetrics) test_metric(m, testable, pairs, options, report);
  return report;
}

ReportFormat parse_report_format(std::string_view name) {
  if (name == "md") return ReportFormat::kMarkdown;
  if (name == "csv") return ReportFormat::kCsv;
  if (name == "json") return ReportFormat::kJson;
  if (name == "latex") return ReportFormat::kLatex;
  throw std::invalid_argument("--format: '" + std::string(name) +
                              "' is not one of md, csv, json, latex");
}

namespace {

std::string table1_title(const Report& r) {
  return r.transfer ? "Table 3: transfer comparison, mean +- standard error over runs"
                    : "Table 1: mean +- standard error over runs";
}
std::string table2_title(const Report& r) {
  return r.transfer ? "Table 3 (tests): transfer comparison on the pooled last-10-epoch samples"
                    : "Table 2: significance tests on the pooled last-10-epoch samples";
}
std::string comparison_name(const Comparison& c) {
  return c.group + " vs " + c.reference;
}

// A '|' would end a Markdown table cell.
std::string md(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string markdown(const Report& r) {
  std::ostringstream o;
  o << "## " << table1_title(r) << "\n\n| Group | Runs |";
  for (Metric m : kAllMetrics) o << ' ' << metric_header(m, false) << " |";
  o << "\n|---|---|";
  for (std::size_t i = 0; i < kAllMetrics.size(); ++i) o << "---|";
  o << '\n';
  for (const auto& g : r.table1) {
    o << "| " << md(g.name) << " | " << g.runs << " |";
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      o << ' ' << mean_se_text(g.metrics[m], kAllMetrics[m], " ± ") << " |";
    }
    o << '\n';
  }
  if (!r.comparisons.empty()) {
    o << "\n## " << table2_title(r)
      << "\n\n| Comparison | Metric | Relative improvement | p-value | Cohen's d | Test |\n"
         "|---|---|---|---|---|---|\n";
    for (const auto& c : r.comparisons) {
      o << "| " << md(comparison_name(c)) << " | " << metric_name(c.metric) << " | "
        << fmt("%+.1f%%", 100 * c.relative_improvement) << " | " << p_text(c.p_value) << " | "
        << fmt("%.2f", c.cohens_d) << " | " << c.test << " |\n";
    }
    o << "\n### Omnibus protocol per metric\n\n| Metric | Shapiro-Wilk p |"
         " Levene p | Omnibus | Post hoc | Why |\n|---|---|---|---|---|---|\n";
    for (const auto& om : r.omnibus) {
      o << "| " << metric_name(om.metric) << " | ";
      for (std::size_t i = 0; i < om.groups.size(); ++i) {
        o << (i ? ", " : "") << md(om.groups[i]) << ' ' << p_text(om.shapiro_p[i]);
      }
      o << " | " << p_text(om.levene_p) << " | " << om.test << " " << fmt("%.4g", om.statistic)
        << ", p = " << p_text(om.p_value) << " | " << om.post_hoc << " | " << md(om.reason)
        << " |\n";
    }
  }
  if (!r.notes.empty()) {
    o << "\nNotes:\n";
    for (const auto& n : r.notes) o << "- " << n << '\n';
  }
  return o.str();
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}
std::string num(double v) {
  return std::isnan(v) ? "" : fmt("%.10g", v);
}

std::string csv(const Report& r) {
  std::ostringstream o;
  o << "table,group,versus,metric,runs,n,mean,standard_error,versus_mean,relative_improvement,"
       "p_value,p_uncorrected,cohens_d,test,reason\n";
  const std::string t1 = r.transfer ? "3" : "1";
  const std::string t2 = r.transfer ? "3-tests" : "2";
  for (const auto& g : r.table1) {
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      o << t1 << ',' << csv_cell(g.name) << ",," << metric_name(kAllMetrics[m]) << ',' << g.runs
        << ',' << g.runs << ',' << num(g.metrics[m].mean) << ',' << num(g.metrics[m].standard_error)
        << ",,,,,,,\n";
    }
  }
  for (const auto& c : r.comparisons) {
    o << t2 << ',' << csv_cell(c.group) << ',' << csv_cell(c.reference) << ','
      << metric_name(c.metric) << ",," << c.n_group << ',' << num(c.mean_group) << ",,"
      << num(c.mean_reference) << ',' << num(c.relative_improvement) << ',' << num(c.p_value) << ','
      << num(c.p_uncorrected) << ',' << num(c.cohens_d) << ',' << csv_cell(c.test) << ','
      << csv_cell(c.reason) << '\n';
  }
  for (const auto& n : r.notes) o << "note,,,,,,,,,,,,,," << csv_cell(n) << '\n';
  return o.str();
}

std::string json_string(const std::string& s) {
  std::string q = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      q += buf;
    } else {
      q += static_cast<char>(c);
    }
  }
  return q + '"';
}
std::string json_num(double v) {
  if (std::isnan(v) || std::isinf(v)) return "null";
  return fmt("%.17g", v);
}

std::string json(const Report& r) {
  std::ostringstream o;
  o << "{\n  \"table\": " << (r.transfer ? 3 : 1)
    << ",\n  \"baseline\": " << json_string(r.baseline) << ",\n  \"groups\": [";
  for (std::size_t i = 0; i < r.table1.size(); ++i) {
    const auto& g = r.table1[i];
    o << (i ? "," : "") << "\n    {\"name\": " << json_string(g.name) << ", \"runs\": " << g.runs
      << ", \"metrics\": {";
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      o << (m ? ", " : "") << '"' << metric_name(kAllMetrics[m])
        << "\": {\"mean\": " << json_num(g.metrics[m].mean)
        << ", \"standard_error\": " << json_num(g.metrics[m].standard_error) << '}';
    }
    o << "}}";
  }
  o << "\n  ],\n  \"omnibus\": [";
  for (std::size_t i = 0; i < r.omnibus.size(); ++i) {
    const auto& om = r.omnibus[i];
    o << (i ? "," : "") << "\n    {\"metric\": \"" << metric_name(om.metric)
      << "\", \"shapiro_p\": {";
    for (std::size_t g = 0; g < om.groups.size(); ++g) {
      o << (g ? ", " : "") << json_string(om.groups[g]) << ": " << json_num(om.shapiro_p[g]);
    }
    o << "}, \"levene_p\": " << json_num(om.levene_p)
      << ", \"parametric\": " << (om.parametric ? "true" : "false")
      << ", \"test\": " << json_string(om.test) << ", \"statistic\": " << json_num(om.statistic)
      << ", \"p_value\": " << json_num(om.p_value) << ", \"post_hoc\": " << json_string(om.post_hoc)
      << ", \"reason\": " << json_string(om.reason) << '}';
  }
  o << "\n  ],\n  \"comparisons\": [";
  for (std::size_t i = 0; i < r.comparisons.size(); ++i) {
    const auto& c = r.comparisons[i];
    o << (i ? "," : "") << "\n    {\"group\": " << json_string(c.group)
      << ", \"versus\": " << json_string(c.reference) << ", \"metric\": \"" << metric_name(c.metric)
      << "\", \"n\": " << c.n_group << ", \"versus_n\": " << c.n_reference
      << ", \"mean\": " << json_num(c.mean_group)
      << ", \"versus_mean\": " << json_num(c.mean_reference)
      << ", \"relative_improvement\": " << json_num(c.relative_improvement)
      << ", \"p_value\": " << json_num(c.p_value)
      << ", \"p_uncorrected\": " << json_num(c.p_uncorrected)
      << ", \"cohens_d\": " << json_num(c.cohens_d) << ", \"test\": " << json_string(c.test)
      << ", \"reason\": " << json_string(c.reason) << '}';
  }
  o << "\n  ],\n  \"notes\": [";
  for (std::size_t i = 0; i < r.notes.size(); ++i) o << (i ? ", " : "") << json_string(r.notes[i]);
  o << "]\n}\n";
  return o.str();
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}
std::string latex_p(double p) {
  if (std::isnan(p)) return "n/a";
  if (p == 0) return "$< 10^{-300}$";
  if (p >= 1e-3) return fmt("%.4f", p);
  char buf[64];
  const int e = static_cast<int>(std::floor(std::log10(p)));
  std::snprintf(buf, sizeof buf, "$%.2f \\times 10^{%d}$", p / std::pow(10.0, e), e);
  return buf;
}

std::string latex(const Report& r) {
  std::ostringstream o;
  o << "% " << table1_title(r) << "\n\\begin{tabular}{lr";
  for (std::size_t i = 0; i < kAllMetrics.size(); ++i) o << 'c';
  o << "}\n\\hline\nGroup & Runs";
  for (Metric m : kAllMetrics) o << " & " << metric_header(m, true);
  o << " \\\\\n\\hline\n";
  for (const auto& g : r.table1) {
    o << latex_escape(g.name) << " & " << g.runs;
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      o << " & " << mean_se_text(g.metrics[m], kAllMetrics[m], " $\\pm$ ");
    }
    o << " \\\\\n";
  }
  o << "\\hline\n\\end{tabular}\n";
  if (!r.comparisons.empty()) {
    o << "\n% " << table2_title(r)
      << "\n\\begin{tabular}{llrrrl}\n\\hline\nComparison & Metric & Relative improvement & "
         "$p$-value & Cohen's $d$ & Test \\\\\n\\hline\n";
    for (const auto& c : r.comparisons) {
      o << latex_escape(comparison_name(c)) << " & " << metric_name(c.metric) << " & "
        << latex_escape(fmt("%+.1f%%", 100 * c.relative_improvement)) << " & " << latex_p(c.p_value)
        << " & " << fmt("%.2f", c.cohens_d) << " & " << latex_escape(c.test) << " \\\\\n";
    }
    o << "\\hline\n\\end{tabular}\n";
    for (const auto& om : r.omnibus) {
      o << "% " << metric_name(om.metric) << ": " << om.test << " p = " << p_text(om.p_value)
        << "; " << om.reason << '\n';
    }
  }
  for (const auto& n : r.notes) o << "% note: " << n << '\n';
  return o.str();
}

}  // namespace

std::string format_report(const Report& report, ReportFormat format) {
  switch (format) {
    case ReportFormat::kMarkdown:
      return markdown(report);
    case ReportFormat::kCsv:
      return csv(report);
    case ReportFormat::kJson:
      return json(report);
    case ReportFormat::kLatex:
      return latex(report);
  }
  return {};
}

}  // namespace fragaria::rl
