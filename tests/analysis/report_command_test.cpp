// End to end: the fragaria binary's `report` command on the fixture run
// directories of tests/data/runs (ours and the authors' format). Expected
// numbers from make_report_reference.py (NumPy and SciPy 1.10), beside this file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "rl/analysis/csv_table.h"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Table1Ref {
  const char *group, *metric;
  double mean, standard_error;
};
struct Table2Ref {
  const char* metric;
  bool parametric;
  double relative_improvement, p, cohens_d;
};

// BEGIN REFERENCE (make_report_reference.py)
const Table1Ref kTable1[] = {
    {"TQC", "FS", 1778.3333333333333, 819.0446331617778},
    {"TQC", "TO", 18.0, 1.5275252316519468},
    {"TQC", "AE", 0.20796266666666666, 0.0017015601990852684},
    {"TQC", "AR", 7293.6663333333345, 819.9684126327332},
    {"TQC", "PS", 0.4229824, 0.009595763245481495},
    {"DRFW-TQC", "FS", 2131.0, 887.4260532573968},
    {"DRFW-TQC", "TO", 16.666666666666668, 1.452966314513558},
    {"DRFW-TQC", "AE", 0.166748, 0.001668699793252222},
    {"DRFW-TQC", "AR", 11631.595000000001, 644.2603906131432},
    {"DRFW-TQC", "PS", 0.6506611333333333, 0.025652886919430927},
    {"one", "FS", 1327.0, kNaN},
    {"one", "TO", 18.0, kNaN},
    {"one", "AE", 0.19743, kNaN},
    {"one", "AR", 8503.479000000001, kNaN},
    {"one", "PS", 0.42035920000000004, kNaN},
};
const Table2Ref kTable2[] = {
    {"FS", false, 0.19831302717900662, 0.0250057959451375, 0.2871246937282818},
    {"TO", true, 0.0029850746268656613, 0.9777218767151877, 0.007241402543796688},
    {"AE", false, -0.2024065734959193, 3.019859359162157e-11, -6.43580987861414},
    {"AR", true, 0.5947528264134561, 0.002020035594653913, 0.8348678756684714},
    {"PS", true, 0.5382699926364148, 0.00030506298019816747, 0.9919602503351391},
};
// END REFERENCE

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ReportCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(FRAGARIA_BINARY).empty()) GTEST_SKIP() << "fragaria binary not built";
    dir_ = std::filesystem::temp_directory_path() /
           ("fragaria-report-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  static std::string runs(const std::string& glob) {
    std::string quoted = "'";
    quoted += FRAGARIA_SOURCE_DIR;
    quoted += "/tests/data/runs/";
    quoted += glob;
    quoted += '\'';
    return quoted;
  }
  Result run(const std::string& args) const {
    const auto out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = std::string(FRAGARIA_BINARY) + " report " + args + " >" + out.string() +
                            " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  std::filesystem::path dir_;
};

std::string groups_ok() {
  return "--group TQC=" + std::string("'") + FRAGARIA_SOURCE_DIR + "/tests/data/runs/tqc-*' " +
         "--group DRFW-TQC='" + FRAGARIA_SOURCE_DIR + "/tests/data/runs/drfw-*' " +
         "--group one='" + FRAGARIA_SOURCE_DIR + "/tests/data/runs/single-1' --baseline TQC";
}

::testing::AssertionResult Near(double actual, double expected, double rel) {
  if (std::isnan(expected)) {
    return std::isnan(actual) ? ::testing::AssertionSuccess()
                              : ::testing::AssertionFailure() << actual << " is not empty/NaN";
  }
  if (std::abs(actual - expected) <= rel * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " vs expected " << expected;
}

double cell_number(const fragaria::rl::CsvTable& t, std::size_t row, const char* column) {
  const std::string& s = t.rows[row][static_cast<std::size_t>(t.column_index(column))];
  return s.empty() ? kNaN : std::stod(s);
}

TEST_F(ReportCommand, CsvNumbersMatchNumPyAndSciPy) {
  const auto file = dir_ / "report.csv";
  const auto r = run(groups_ok() + " --format csv --out " + file.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());  // the report went to --out
  ASSERT_FALSE(std::filesystem::exists(file.string() + ".tmp." + std::to_string(::getpid())));
  const auto table = fragaria::rl::read_csv(file);
  const auto col = [&](std::size_t row, const char* c) {
    return table.rows[row][static_cast<std::size_t>(table.column_index(c))];
  };
  std::size_t table1_rows = 0, table2_rows = 0, notes = 0;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    if (col(i, "table") == "1") {
      ++table1_rows;
      bool found = false;
      for (const auto& ref : kTable1) {
        if (col(i, "group") != ref.group || col(i, "metric") != ref.metric) continue;
        found = true;
        SCOPED_TRACE(std::string(ref.group) + " " + ref.metric);
        EXPECT_TRUE(Near(cell_number(table, i, "mean"), ref.mean, 1e-9));
        EXPECT_TRUE(Near(cell_number(table, i, "standard_error"), ref.standard_error, 1e-9));
      }
      EXPECT_TRUE(found) << col(i, "group") << " " << col(i, "metric");
    } else if (col(i, "table") == "2") {
      ++table2_rows;
      EXPECT_EQ(col(i, "group"), "DRFW-TQC");
      EXPECT_EQ(col(i, "versus"), "TQC");
      for (const auto& ref : kTable2) {
        if (col(i, "metric") != ref.metric) continue;
        SCOPED_TRACE(ref.metric);
        EXPECT_TRUE(
            Near(cell_number(table, i, "relative_improvement"), ref.relative_improvement, 1e-9));
        EXPECT_TRUE(Near(cell_number(table, i, "p_value"), ref.p, 1e-6));
        EXPECT_TRUE(Near(cell_number(table, i, "cohens_d"), ref.cohens_d, 1e-9));
        EXPECT_EQ(col(i, "test").rfind(ref.parametric ? "Tukey HSD" : "Mann-Whitney U", 0), 0u)
            << col(i, "test");
      }
    } else if (col(i, "table") == "note") {
      ++notes;
      EXPECT_NE(col(i, "reason").find("'one' has a single run"), std::string::npos);
    }
  }
  EXPECT_EQ(table1_rows, 15u);  // 3 groups x 5 metrics
  EXPECT_EQ(table2_rows, 5u);   // one comparison x 5 metrics: the single run is not tested
  EXPECT_EQ(notes, 1u);
}

TEST_F(ReportCommand, MarkdownHasThePaperScaling) {
  const auto r = run(groups_ok());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // FS in thousands and AR in ten thousands, with the paper's decimals.
  EXPECT_NE(
      r.out.find("| TQC | 3 | 1.8 ± 0.8 | 18 ± 2 | 0.208 ± 0.002 | 0.73 ± 0.08 | 0.423 ± 0.010 |"),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| DRFW-TQC vs TQC | AE | -20.2% | 3.02e-11 | -6.44 | Mann-Whitney U"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Table 2"), std::string::npos);
}

TEST_F(ReportCommand, JsonLatexAndTransferTitles) {
  auto r = run(groups_ok() + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"standard_error\": null"), std::string::npos);  // the single run
  EXPECT_NE(r.out.find("\"baseline\": \"TQC\""), std::string::npos);
  r = run(groups_ok() + " --format latex --transfer");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\\begin{tabular}"), std::string::npos);
  EXPECT_NE(r.out.find("Table 3"), std::string::npos);
  EXPECT_NE(r.out.find("$\\pm$"), std::string::npos);
}

TEST_F(ReportCommand, AllPairsComparesEveryTestableGroup) {
  const auto r = run("--group A=" + runs("tqc-*") + " --group B=" + runs("drfw-*") +
                     " --group C=" + runs("tqc-[12]") + " --baseline A --all-pairs --format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // B vs A, C vs A, then C vs B: 3 pairs x 5 metrics.
  std::size_t rows = 0;
  for (std::size_t pos = 0; (pos = r.out.find("\n2,", pos)) != std::string::npos; ++pos) ++rows;
  EXPECT_EQ(rows, 15u);
  EXPECT_NE(r.out.find("\n2,C,B,"), std::string::npos);
}

struct BadCase {
  const char* glob;
  const char* expected;  // part of the message
};

TEST_F(ReportCommand, BadInputExitsWithTwoAndNamesFileRowColumn) {
  const BadCase cases[] = {
      {"bad-short", "bad-short/epochs.csv: 8 epochs, at least 10"},
      {"bad-column", "bad-column/epochs.csv:1: missing column 'angle_error'"},
      {"bad-nan", "bad-nan/epochs.csv:6: column 'reward': 'nan' is not finite"},
      {"bad-text", "bad-text/epoch_stats.csv:8: column 'success_rate': '0.5x' is not a number"},
      {"no-such-run-*", "matches no run directory"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.glob);
    const auto r =
        run("--group TQC=" + runs("tqc-*") + " --group X=" + runs(c.glob) + " --baseline TQC");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const auto unknown = run("--group TQC=" + runs("tqc-*") + " --baseline SAC");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("baseline 'SAC'"), std::string::npos) << unknown.err;
  const auto bad_format = run("--group TQC=" + runs("tqc-*") + " --baseline TQC --format xml");
  EXPECT_EQ(bad_format.exit_code, 2);
}

TEST_F(ReportCommand, FailedRunLeavesNoOutputFile) {
  const auto file = dir_ / "report.md";
  const auto r = run("--group TQC=" + runs("tqc-*") + " --group X=" + runs("bad-nan") +
                     " --baseline TQC --out " + file.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
