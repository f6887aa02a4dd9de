// Printing the tables (docs/statistics.md): Markdown and LaTeX to the paper's digits,
// rounded half away from zero; CSV and JSON with every number exact.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "rl/analysis/report.h"
#include "rl/analysis/table_text.h"

namespace fragaria::rl {
namespace {

// ---- numbers as the tables print them ----------------------------------------------------

std::string shown(double v, int decimals) {
  return std::isfinite(v) ? with_thousands(fixed_half_away(v, decimals)) : "n/a";
}

std::string mean_text(const MetricSummary& s, Metric m, bool transfer) {
  const TableDigits d = table_digits(m, transfer);
  return shown(s.mean / d.scale, d.decimals);
}

std::string mean_se_text(const MetricSummary& s, Metric m, bool transfer, const char* pm) {
  const TableDigits d = table_digits(m, transfer);
  return shown(s.mean / d.scale, d.decimals) + pm + shown(s.standard_error / d.scale, d.decimals);
}

// Table 3 prints FS, TO and AE as means, AR and PS as mean ± standard error; Table 1 all
// five as mean ± standard error.
bool with_error(Metric m, bool transfer) {
  return !transfer || m == Metric::AR || m == Metric::PS;
}

std::string relative_text(double ri) {
  if (!std::isfinite(ri)) return "n/a";
  const std::string t = fixed_half_away(100 * ri, 1);
  return (t[0] == '-' || t == "0.0" ? "" : "+") + t + "%";
}

// "5.19 × 10^-3" (Markdown) or "$5.19 \times 10^{-3}$" (LaTeX), three significant digits.
std::string p_text(double p, bool latex) {
  if (std::isnan(p)) return "n/a";
  if (p == 0) return latex ? "$< 10^{-300}$" : "< 10^-300";
  const Scientific s = scientific_half_away(p, 3);
  const std::string e = std::to_string(s.exponent);
  return latex ? "$" + s.mantissa + " \\times 10^{" + e + "}$" : s.mantissa + " × 10^" + e;
}

std::string metric_header(Metric m, bool transfer, bool latex) {
  switch (m) {
    case Metric::FS:
      return transfer ? "FS" : latex ? "FS ($\\times 10^3$)" : "FS (×10^3)";
    case Metric::TO:
      return "TO";
    case Metric::AE:
      return "AE (rad)";
    case Metric::AR:
      return latex ? "AR ($\\times 10^4$)" : "AR (×10^4)";
    case Metric::PS:
      return "PS";
  }
  return "?";
}

// ---- captions ----------------------------------------------------------------------------

// "30 runs per group", or "2 to 30 runs per group" when the groups differ.
std::string runs_phrase(const Report& r) {
  std::size_t least = r.table1.front().runs, most = least;
  for (const auto& g : r.table1) {
    least = std::min(least, g.runs);
    most = std::max(most, g.runs);
  }
  const std::string n =
      least == most ? std::to_string(most) : std::to_string(least) + " to " + std::to_string(most);
  return n + (most == 1 ? " run" : " runs") + " per group";
}

bool same_run_counts(const Report& r) {
  for (const auto& g : r.table1)
    if (g.runs != r.table1.front().runs) return false;
  return true;
}

std::string table1_title(const Report& r) {
  return r.transfer ? "Table 3: transfer comparison, the mean over " + runs_phrase(r) +
                          " (AR and PS: mean ± standard error)"
                    : "Table 1: mean ± standard error over " + runs_phrase(r);
}

std::string table1_caption(const Report& r) {
  return "± is the standard error: the population standard deviation (ddof 0) over the runs "
         "divided by sqrt(n). PS, AR and AE: each run's mean over its last 10 epochs; FS (the "
         "environment steps to the first successful episode" +
         std::string(r.transfer ? "" : ", in thousands") +
         ") and TO (truncated episodes): each run's final values. Values round half away from "
         "zero.";
}

// "A, B and C"
std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return out;
}

std::string direction(const Report& r) {
  if (r.focus.empty())
    return (r.versus.empty() ? "each other group" : listed(r.versus)) + " against " + r.baseline;
  return r.focus + " against " + (r.versus.empty() ? "each other group" : listed(r.versus));
}

std::string table2_title(const Report& r) {
  return std::string(r.transfer ? "Table 3 tests" : "Table 2") + ": significance tests, " +
         direction(r) + ", on the pooled last-10-epoch values";
}

std::string table2_caption(const Report& r) {
  const std::size_t m = r.comparisons.front().comparisons;
  return "p-value: two-sided Mann-Whitney U on the last 10 epochs of every run of each group "
         "pooled (normal approximation with tie and continuity correction), not corrected for "
         "multiple comparisons; p (Bonferroni) multiplies it by the " +
         std::to_string(m) + (m == 1 ? " comparison" : " comparisons") +
         " made per metric (capped at 1). Relative improvement: (A - B) / |B| on the means as " +
         std::string(r.transfer ? "Table 3" : "Table 1") +
         " prints them (the exact value is in the CSV and JSON output). Effect size: Cohen's d "
         "with the pooled standard deviation.";
}

std::string comparison_name(const Comparison& c) {
  return c.group + " vs " + c.reference;
}

// ---- Markdown ----------------------------------------------------------------------------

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
  const bool runs_column = !same_run_counts(r);
  o << "## " << table1_title(r) << "\n\n| " << (r.transfer ? "Condition" : "Method") << " |";
  if (runs_column) o << " Runs |";
  for (Metric m : kAllMetrics) o << ' ' << metric_header(m, r.transfer, false) << " |";
  o << "\n|---|";
  if (runs_column) o << "---|";
  for (std::size_t i = 0; i < kAllMetrics.size(); ++i) o << "---|";
  o << '\n';
  for (const auto& g : r.table1) {
    o << "| " << md(g.name) << " |";
    if (runs_column) o << ' ' << g.runs << " |";
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      const Metric metric = kAllMetrics[m];
      o << ' '
        << (with_error(metric, r.transfer) ? mean_se_text(g.metrics[m], metric, r.transfer, " ± ")
                                           : mean_text(g.metrics[m], metric, r.transfer))
        << " |";
    }
    o << '\n';
  }
  o << '\n' << table1_caption(r) << '\n';
  if (!r.comparisons.empty()) {
    const std::size_t m = r.comparisons.front().comparisons;
    o << "\n## " << table2_title(r)
      << "\n\n| Comparison | Metric | Relative improvement | p-value | p (Bonferroni ×" << m
      << ") | Effect size |\n|---|---|---|---|---|---|\n";
    for (const auto& c : r.comparisons) {
      o << "| " << md(comparison_name(c)) << " | " << metric_name(c.metric) << " | "
        << relative_text(c.relative_improvement) << " | " << p_text(c.p_value, false) << " | "
        << p_text(c.p_bonferroni, false) << " | " << shown(c.cohens_d, 2) << " |\n";
    }
    o << '\n' << table2_caption(r) << '\n';
    o << "\n### The omnibus protocol per metric (beside Table " << (r.transfer ? 3 : 2)
      << ")\n\n| Metric | Shapiro-Wilk p |"
         " Levene p | Omnibus test | Post hoc | Post hoc p | Why |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const auto& om : r.omnibus) {
      o << "| " << metric_name(om.metric) << " | ";
      for (std::size_t i = 0; i < om.groups.size(); ++i) {
        o << (i ? ", " : "") << md(om.groups[i]) << ' ' << p_text(om.shapiro_p[i], false);
      }
      o << " | " << p_text(om.levene_p, false) << " | " << om.test
        << (om.parametric ? " F = " : " H = ") << shown(om.statistic, 3)
        << ", p = " << p_text(om.p_value, false) << " | " << om.post_hoc << " | ";
      bool first = true;
      for (const auto& c : r.comparisons) {
        if (c.metric != om.metric) continue;
        o << (first ? "" : "; ") << md(comparison_name(c)) << ' ' << p_text(c.protocol_p, false);
        first = false;
      }
      o << " | " << md(om.reason) << " |\n";
    }
  }
  if (!r.notes.empty()) {
    o << "\nNotes:\n";
    for (const auto& n : r.notes) o << "- " << n << '\n';
  }
  return o.str();
}

// ---- CSV and JSON: every number exact ------------------------------------------------------

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}

std::string exact(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string csv(const Report& r) {
  std::ostringstream o;
  // mean and versus_mean are Table 1's means (in a comparison's row, those its relative
  // improvement is computed from); pooled_mean and versus_pooled_mean the means of the
  // pooled last-10-epoch samples that its test compares.
  o << "table,group,versus,metric,runs,n,mean,standard_error,versus_mean,relative_improvement,"
       "relative_improvement_exact,p_value,p_bonferroni,comparisons,cohens_d,protocol_test,"
       "protocol_p,note,pooled_mean,versus_pooled_mean\n";
  const auto table1_mean = [&](const std::string& group, Metric metric) {
    for (const auto& g : r.table1) {
      if (g.name != group) continue;
      for (std::size_t m = 0; m < kAllMetrics.size(); ++m)
        if (kAllMetrics[m] == metric) return g.metrics[m].mean;
    }
    return std::nan("");
  };
  const std::string t1 = r.transfer ? "3" : "1";
  const std::string t2 = r.transfer ? "3-tests" : "2";
  for (const auto& g : r.table1) {
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      o << t1 << ',' << csv_cell(g.name) << ",," << metric_name(kAllMetrics[m]) << ',' << g.runs
        << ',' << g.runs << ',' << exact(g.metrics[m].mean) << ','
        << exact(g.metrics[m].standard_error) << ",,,,,,,,,,,,\n";
    }
  }
  for (const auto& c : r.comparisons) {
    o << t2 << ',' << csv_cell(c.group) << ',' << csv_cell(c.reference) << ','
      << metric_name(c.metric) << ",," << c.n_group << ',' << exact(table1_mean(c.group, c.metric))
      << ",," << exact(table1_mean(c.reference, c.metric)) << ',' << exact(c.relative_improvement)
      << ',' << exact(c.relative_improvement_exact) << ',' << exact(c.p_value) << ','
      << exact(c.p_bonferroni) << ',' << c.comparisons << ',' << exact(c.cohens_d) << ','
      << csv_cell(c.protocol_test) << ',' << exact(c.protocol_p) << ",,"
      << exact(c.pooled_mean_group) << ',' << exact(c.pooled_mean_reference) << "\n";
  }
  for (const auto& om : r.omnibus) {
    // The omnibus test's p in p_value, its post hoc in protocol_test.
    o << "omnibus,,," << metric_name(om.metric) << ",,,,,,,," << exact(om.p_value) << ",,,,"
      << csv_cell(om.post_hoc) << ",," << csv_cell(om.test + ": " + om.reason) << ",,\n";
  }
  for (const auto& n : r.notes) o << "note,,,,,,,,,,,,,,,,," << csv_cell(n) << ",,\n";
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
  return std::isfinite(v) ? exact(v) : "null";
}

std::string json(const Report& r) {
  std::ostringstream o;
  o << "{\n  \"table\": " << (r.transfer ? 3 : 1)
    << ",\n  \"focus\": " << (r.focus.empty() ? "null" : json_string(r.focus))
    << ",\n  \"baseline\": " << (r.baseline.empty() ? "null" : json_string(r.baseline))
    << ",\n  \"standard_error\": \"sd(ddof 0) / sqrt(n) over the runs\",\n  \"groups\": [";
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
      << ", \"pooled_mean\": " << json_num(c.pooled_mean_group)
      << ", \"versus_pooled_mean\": " << json_num(c.pooled_mean_reference)
      << ", \"relative_improvement\": " << json_num(c.relative_improvement)
      << ", \"relative_improvement_exact\": " << json_num(c.relative_improvement_exact)
      << ", \"p_value\": " << json_num(c.p_value)
      << ", \"p_bonferroni\": " << json_num(c.p_bonferroni)
      << ", \"comparisons\": " << c.comparisons << ", \"cohens_d\": " << json_num(c.cohens_d)
      << ", \"protocol_test\": " << json_string(c.protocol_test)
      << ", \"protocol_p\": " << json_num(c.protocol_p) << '}';
  }
  o << "\n  ],\n  \"notes\": [";
  for (std::size_t i = 0; i < r.notes.size(); ++i) o << (i ? ", " : "") << json_string(r.notes[i]);
  o << "]\n}\n";
  return o.str();
}

// ---- LaTeX -------------------------------------------------------------------------------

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

std::string latex(const Report& r) {
  std::ostringstream o;
  const bool runs_column = !same_run_counts(r);
  o << "% " << table1_title(r) << "\n% " << table1_caption(r) << "\n\\begin{tabular}{l"
    << (runs_column ? "r" : "");
  for (std::size_t i = 0; i < kAllMetrics.size(); ++i) o << 'c';
  o << "}\n\\hline\n" << (r.transfer ? "Condition" : "Method") << (runs_column ? " & Runs" : "");
  for (Metric m : kAllMetrics) o << " & " << metric_header(m, r.transfer, true);
  o << " \\\\\n\\hline\n";
  for (const auto& g : r.table1) {
    o << latex_escape(g.name);
    if (runs_column) o << " & " << g.runs;
    for (std::size_t m = 0; m < kAllMetrics.size(); ++m) {
      const Metric metric = kAllMetrics[m];
      o << " & "
        << (with_error(metric, r.transfer)
                ? mean_se_text(g.metrics[m], metric, r.transfer, " $\\pm$ ")
                : mean_text(g.metrics[m], metric, r.transfer));
    }
    o << " \\\\\n";
  }
  o << "\\hline\n\\end{tabular}\n";
  if (!r.comparisons.empty()) {
    o << "\n% " << table2_title(r) << "\n% " << table2_caption(r)
      << "\n\\begin{tabular}{llrrrr}\n\\hline\nComparison & Metric & Relative improvement & "
         "$p$-value & $p$ (Bonferroni $\\times "
      << r.comparisons.front().comparisons << "$) & Effect size \\\\\n\\hline\n";
    for (const auto& c : r.comparisons) {
      o << latex_escape(comparison_name(c)) << " & " << metric_name(c.metric) << " & "
        << latex_escape(relative_text(c.relative_improvement)) << " & " << p_text(c.p_value, true)
        << " & " << p_text(c.p_bonferroni, true) << " & " << shown(c.cohens_d, 2) << " \\\\\n";
    }
    o << "\\hline\n\\end{tabular}\n";
    for (const auto& om : r.omnibus) {
      o << "% " << metric_name(om.metric) << ": " << om.test << " p = " << p_text(om.p_value, false)
        << ", then " << om.post_hoc << "; " << om.reason << '\n';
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
