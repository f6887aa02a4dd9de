// The statistics of the paper's significance protocol, as pure functions.
// Each follows SciPy 1.10 (the reference the tests compare against): the same
// statistic, the same p-value convention, the same choice between exact and
// asymptotic methods. Distribution functions come from Boost.Math.
//
// Inputs are samples (std::span<const double>) or lists of samples. Inputs
// that the test cannot handle (too few values, fewer than two groups) throw
// std::invalid_argument; degenerate data (zero variance) give NaN, as SciPy does.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace fragaria::rl::stats {

using Sample = std::span<const double>;
using Samples = std::span<const std::vector<double>>;

double mean(Sample x);
// Sample variance with `ddof` delta degrees of freedom (1: unbiased).
double variance(Sample x, int ddof = 1);
double standard_deviation(Sample x, int ddof = 1);
// Standard error of the mean: sd(ddof) / sqrt(n); NaN for n < 2 (one value has no spread).
// scipy.stats.sem uses ddof = 1; the paper's tables use ddof = 0 (docs/statistics.md).
double standard_error(Sample x, int ddof = 1);
double median(Sample x);
// Ranks 1..n with ties given their average rank (scipy.stats.rankdata).
std::vector<double> average_ranks(Sample x);

struct TestResult {
  double statistic = 0;
  double p_value = 0;
};

// Shapiro-Wilk W and p-value by Royston's algorithm (AS R94, scipy.stats.shapiro),
// for 3 <= n; the p-value approximation is validated up to n = 5000.
// Constant data give NaN for both.
TestResult shapiro_wilk(Sample x);

// Levene's test of equal variances, centred on the group medians
// (Brown-Forsythe; scipy.stats.levene's default). F statistic, F(k-1, N-k) tail.
TestResult levene(Samples groups);

// One-way ANOVA F test (scipy.stats.f_oneway).
TestResult one_way_anova(Samples groups);

// The studentised range distribution of k means with `df` degrees of freedom:
// P(Q > q). Computed by double quadrature written so that small tails keep
// their relative accuracy; df >= 100000 uses the infinite-df limit, as SciPy.
double studentized_range_sf(double q, int k, double df);
double studentized_range_cdf(double q, int k, double df);

// One Tukey HSD (Tukey-Kramer for unequal sizes) comparison of groups i and j.
struct TukeyPair {
  std::size_t i = 0, j = 0;
  double mean_difference = 0;  // mean_i - mean_j
  double statistic = 0;        // |mean difference| / standard error (studentised range)
  double p_value = 0;
};
// Every pair i < j, in order (0,1), (0,2), ..., (1,2), ... (scipy.stats.tukey_hsd).
std::vector<TukeyPair> tukey_hsd(Samples groups);

// Kruskal-Wallis H with tie correction, chi-squared(k-1) tail (scipy.stats.kruskal).
TestResult kruskal_wallis(Samples groups);

enum class MannWhitneyMethod { kAuto, kExact, kAsymptotic };
struct MannWhitneyResult {
  double u1 = 0;       // U of the first sample: R1 - n1 (n1 + 1) / 2
  double p_value = 0;  // two-sided
  bool exact = false;  // which method was used
};
// Two-sided Mann-Whitney U (scipy.stats.mannwhitneyu, SciPy 1.10 rules):
// kAuto uses the exact distribution when either sample has at most 8 values
// and there are no ties, else the normal approximation with tie and
// continuity correction.
MannWhitneyResult mann_whitney_u(Sample x, Sample y,
                                 MannWhitneyMethod method = MannWhitneyMethod::kAuto);
// Whether mann_whitney_u(x, y, kAuto) uses the exact distribution.
bool mann_whitney_uses_exact(Sample x, Sample y);

// Bonferroni correction for m comparisons: min(1, p m).
double bonferroni(double p_value, std::size_t comparisons);
std::vector<double> bonferroni(std::span<const double> p_values);

// Cohen's d of a against b with the pooled standard deviation:
// (mean_a - mean_b) / sqrt(((n_a - 1) s_a^2 + (n_b - 1) s_b^2) / (n_a + n_b - 2)).
double cohens_d(Sample a, Sample b);

// (value - reference) / |reference|: the paper's relative improvement.
double relative_improvement(double value, double reference);

}  // namespace fragaria::rl::stats
