#include "rl/analysis/statistics.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fragaria::rl::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_size(Sample x, std::size_t at_least, const char* what) {
  if (x.size() < at_least) {
    throw std::invalid_argument(std::string(what) + ": needs at least " + std::to_string(at_least) +
                                " values, got " + std::to_string(x.size()));
  }
}

void require_groups(Samples groups, const char* what) {
  if (groups.size() < 2) {
    throw std::invalid_argument(std::string(what) + ": needs at least 2 groups, got " +
                                std::to_string(groups.size()));
  }
  for (const auto& g : groups) {
    if (g.empty()) throw std::invalid_argument(std::string(what) + ": a group is empty");
  }
}

std::size_t total_size(Samples groups) {
  std::size_t n = 0;
  for (const auto& g : groups) n += g.size();
  return n;
}

// Upper tail of F(d1, d2); Boost throws on an infinite statistic, the tail is 0 there.
double f_sf(double f, double d1, double d2) {
  if (std::isnan(f)) return kNaN;
  if (f == std::numeric_limits<double>::infinity()) return 0.0;
  if (f <= 0) return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f(d1, d2), f));
}

// Normal distribution function and its complement, through erfc so that both
// tails keep their relative accuracy (this is the inner loop of the
// studentised range quadrature).
double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::numbers::sqrt2);
}
double normal_pdf(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi);
}

// Polynomial c[0] + c[1] x + ... (Horner), as AS R94's POLY.
template <std::size_t N>
double poly(const double (&c)[N], double x) {
  double r = 0;
  for (std::size_t i = N; i-- > 0;) r = r * x + c[i];
  return r;
}

// Sum of t^3 - t over the groups of tied values of a sorted sequence.
double tie_term_sorted(const std::vector<double>& sorted) {
  double term = 0;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i + 1;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    const double t = static_cast<double>(j - i);
    term += t * t * t - t;
    i = j;
  }
  return term;
}

}  // namespace

double mean(Sample x) {
  require_size(x, 1, "mean");
  // Two passes: the correction term removes most of the rounding of the first.
  const double n = static_cast<double>(x.size());
  const double m0 = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double correction = 0;
  for (double v : x) correction += v - m0;
  return m0 + correction / n;
}

double variance(Sample x, int ddof) {
  if (x.size() <= static_cast<std::size_t>(std::max(ddof, 0))) return kNaN;
  const double m = mean(x);
  double ss = 0, s = 0;
  for (double v : x) {
    ss += (v - m) * (v - m);
    s += v - m;
  }
  const double n = static_cast<double>(x.size());
  return (ss - s * s / n) / (n - ddof);
}

double standard_deviation(Sample x, int ddof) {
  return std::sqrt(variance(x, ddof));
}

double standard_error(Sample x, int ddof) {
  if (x.size() < 2) return kNaN;
  return standard_deviation(x, ddof) / std::sqrt(static_cast<double>(x.size()));
}

double median(Sample x) {
  require_size(x, 1, "median");
  std::vector<double> v(x.begin(), x.end());
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  const double lower = *std::max_element(v.begin(), v.begin() + mid);
  return 0.5 * (lower + upper);
}

std::vector<double> average_ranks(Sample x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> ranks(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && x[order[j]] == x[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t t = i; t < j; ++t) ranks[order[t]] = average;
    i = j;
  }
  return ranks;
}

// Royston (1995), algorithm AS R94, without censoring, as in scipy's swilk.
TestResult shapiro_wilk(Sample sample) {
  require_size(sample, 3, "Shapiro-Wilk");
  const std::size_t n = sample.size();
  const double med = median(sample);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = sample[i] - med;  // as SciPy: shift by the median
  std::sort(x.begin(), x.end());
  const double range = x.back() - x.front();
  if (!(range > 0)) return {kNaN, kNaN};

  const std::size_t half = n / 2;
  const double an = static_cast<double>(n);
  // Coefficients a[0..half-1] of the lower half (positive; the upper half mirrors them).
  std::vector<double> a(half);
  if (n == 3) {
    a[0] = std::numbers::sqrt2 / 2;
  } else {
    static constexpr double c1[] = {0.0, 0.221157, -0.147981, -2.071190, 4.434685, -2.706056};
    static constexpr double c2[] = {0.0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633};
    const boost::math::normal standard;
    std::vector<double> m(half);
    double summ2 = 0;
    for (std::size_t i = 0; i < half; ++i) {
      m[i] = boost::math::quantile(standard, (static_cast<double>(i + 1) - 0.375) / (an + 0.25));
      summ2 += m[i] * m[i];
    }
    summ2 *= 2;
    const double ssumm2 = std::sqrt(summ2);
    const double rsn = 1 / std::sqrt(an);
    const double a1 = poly(c1, rsn) - m[0] / ssumm2;
    std::size_t first_plain;
    double fac;
    if (n > 5) {
      const double a2 = -m[1] / ssumm2 + poly(c2, rsn);
      fac =
          std::sqrt((summ2 - 2 * m[0] * m[0] - 2 * m[1] * m[1]) / (1 - 2 * a1 * a1 - 2 * a2 * a2));
      a[1] = a2;
      first_plain = 2;
    } else {
      fac = std::sqrt((summ2 - 2 * m[0] * m[0]) / (1 - 2 * a1 * a1));
      first_plain = 1;
    }
    a[0] = a1;
    for (std::size_t i = first_plain; i < half; ++i) a[i] = -m[i] / fac;
  }

  // W as the squared correlation of the data with the coefficients (AS R94's
  // formulation, more stable than (sum a x)^2 / SS).
  const auto coefficient = [&](std::size_t i) {  // signed coefficient of the i-th order statistic
    const std::size_t j = n - 1 - i;
    if (i == j) return 0.0;
    return i < j ? -a[i] : a[j];
  };
  double sa = 0, sx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sa += coefficient(i);
    sx += x[i] / range;
  }
  sa /= an;
  sx /= an;
  double ssa = 0, ssx = 0, sax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double asa = coefficient(i) - sa;
    const double xsx = x[i] / range - sx;
    ssa += asa * asa;
    ssx += xsx * xsx;
    sax += asa * xsx;
  }
  const double ssassx = std::sqrt(ssa * ssx);
  const double w1 = (ssassx - sax) * (ssassx + sax) / (ssa * ssx);  // 1 - W
  const double w = 1 - w1;

  if (n == 3) {
    const double pi6 = 6 / std::numbers::pi, stqr = std::numbers::pi / 3;
    return {w, std::max(0.0, pi6 * (std::asin(std::sqrt(w)) - stqr))};
  }
  double y = std::log(w1);
  const double lxx = std::log(an);
  double mu, sigma;
  if (n <= 11) {
    static constexpr double g[] = {-2.273, 0.459};
    static constexpr double c3[] = {0.5440, -0.39978, 0.025054, -6.714e-4};
    static constexpr double c4[] = {1.3822, -0.77857, 0.062767, -0.0020322};
    const double gamma = poly(g, an);
    if (y >= gamma) return {w, 1e-99};  // beyond the approximation: as SciPy
    y = -std::log(gamma - y);
    mu = poly(c3, an);
    sigma = std::exp(poly(c4, an));
  } else {
    static constexpr double c5[] = {-1.5861, -0.31082, -0.083751, 0.0038915};
    static constexpr double c6[] = {-0.4803, -0.082676, 0.0030302};
    mu = poly(c5, lxx);
    sigma = std::exp(poly(c6, lxx));
  }
  const double p = boost::math::cdf(boost::math::complement(boost::math::normal(mu, sigma), y));
  return {w, p};
}

TestResult levene(Samples groups) {
  require_groups(groups, "Levene");
  const double k = static_cast<double>(groups.size());
  const double n_total = static_cast<double>(total_size(groups));
  std::vector<std::vector<double>> z(groups.size());
  std::vector<double> z_mean(groups.size());
  double z_grand = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double med = median(groups[g]);
    for (double v : groups[g]) z[g].push_back(std::abs(v - med));
    z_mean[g] = mean(z[g]);
    z_grand += z_mean[g] * static_cast<double>(groups[g].size());
  }
  z_grand /= n_total;
  double between = 0, within = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    between +=
        static_cast<double>(groups[g].size()) * (z_mean[g] - z_grand) * (z_mean[g] - z_grand);
    for (double v : z[g]) within += (v - z_mean[g]) * (v - z_mean[g]);
  }
  if (within == 0)
    return {between == 0 ? kNaN : std::numeric_limits<double>::infinity(),
            between == 0 ? kNaN : 0.0};
  const double w = (n_total - k) * between / ((k - 1) * within);
  return {w, f_sf(w, k - 1, n_total - k)};
}

TestResult one_way_anova(Samples groups) {
  require_groups(groups, "ANOVA");
  const double k = static_cast<double>(groups.size());
  const double n_total = static_cast<double>(total_size(groups));
  if (n_total <= k) throw std::invalid_argument("ANOVA: needs more values than groups");
  double grand = 0;
  for (const auto& g : groups) grand += std::accumulate(g.begin(), g.end(), 0.0);
  grand /= n_total;
  double between = 0, within = 0;
  for (const auto& g : groups) {
    const double m = mean(g);
    between += static_cast<double>(g.size()) * (m - grand) * (m - grand);
    for (double v : g) within += (v - m) * (v - m);
  }
  if (within == 0)
    return {between == 0 ? kNaN : std::numeric_limits<double>::infinity(),
            between == 0 ? kNaN : 0.0};
  const double f = (between / (k - 1)) / (within / (n_total - k));
  return {f, f_sf(f, k - 1, n_total - k)};
}

namespace {

using Kronrod = boost::math::quadrature::gauss_kronrod<double, 15>;

// Adaptive Gauss-Kronrod with an absolute tolerance: Boost's own driver only
// knows a relative one, which never settles on pieces where the integrand is
// zero or tiny compared with the whole integral.
template <class F>
double adaptive_piece(const F& f, double a, double b, double abs_tol, int depth) {
  double error = 0;
  const double r = Kronrod::integrate(f, a, b, 0, 0.0, &error);
  if (error <= abs_tol || depth == 0) return r;
  const double mid = 0.5 * (a + b);
  return adaptive_piece(f, a, mid, 0.5 * abs_tol, depth - 1) +
         adaptive_piece(f, mid, b, 0.5 * abs_tol, depth - 1);
}

// The integral over consecutive pieces [cuts[i], cuts[i+1]] to a relative
// accuracy `rel_tol` of the whole, judged from a first coarse pass.
// Depth is capped: noise in an integrand that is itself a quadrature must not
// drive the bisection on forever.
template <class F>
double integrate_pieces(const F& f, const std::vector<double>& cuts, double rel_tol,
                        int max_depth) {
  double coarse = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    coarse += std::abs(Kronrod::integrate(f, cuts[i], cuts[i + 1], 0, 0.0));
  }
  if (coarse == 0) return 0;
  const double abs_tol = rel_tol * coarse / static_cast<double>(cuts.size());
  double total = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    total += adaptive_piece(f, cuts[i], cuts[i + 1], abs_tol, max_depth);
  }
  return total;
}

// The inner integral (over z) is done more tightly than the outer one (over
// s) so that the outer error estimate is not dominated by inner noise.
constexpr double kInnerTolerance = 1e-13;
constexpr double kOuterTolerance = 1e-10;

// P(range of k standard normals > w) when `upper`, else P(range <= w):
//   P(R <= w) = k \int phi(z) (Phi(z) - Phi(z - w))^(k-1) dz.
// The upper tail uses a^(k-1) - b^(k-1) = (a - b) sum a^(k-2-i) b^i with
// a = Phi(z), b = Phi(z) - Phi(z - w), so that no subtraction of nearly equal
// numbers occurs and a tiny tail keeps its relative accuracy.
double range_probability(double w, int k, bool upper) {
  if (w <= 0) return upper ? 1.0 : 0.0;
  const auto integrand = [&](double z) {
    const double phi = normal_pdf(z);
    if (phi == 0) return 0.0;
    const double a = normal_cdf(z);
    const double low = normal_cdf(z - w);
    // Phi(z) - Phi(z - w), from the side with the smaller rounding error.
    const double b = z > 0 ? normal_cdf(w - z) - normal_cdf(-z) : a - low;
    if (!upper) return k * phi * std::pow(b, k - 1);
    // S_m = sum_{i=0}^{m} a^(m-i) b^i by the recurrence S_m = a S_(m-1) + b^m.
    double sum = 1, b_power = 1;
    for (int m = 1; m <= k - 2; ++m) {
      b_power *= b;
      sum = a * sum + b_power;
    }
    return k * phi * low * sum;
  };
  // Break points where the integrand is concentrated: around 0 (phi, small w)
  // and around w / 2, where phi(z) Phi(z - w) peaks with width 1 / sqrt(2)
  // for large w. Pieces that each hold a smooth bump keep the coarse first
  // pass of integrate_pieces close to the answer, which sets the tolerance.
  const double upper_z = std::max(12.0, 0.5 * w + 12.0);
  std::vector<double> cuts = {-12.0, -3.0, 0.0, 3.0, w, upper_z};
  for (double d : {-3.0, -1.0, 0.0, 1.0, 3.0}) cuts.push_back(0.5 * w + d);
  std::erase_if(cuts, [&](double c) { return c < -12.0 || c > upper_z; });
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return integrate_pieces(integrand, cuts, kInnerTolerance, 12);
}

double studentized_range(double q, int k, double df, bool upper) {
  if (k < 2) throw std::invalid_argument("studentised range: k must be at least 2");
  if (!(df > 0)) throw std::invalid_argument("studentised range: df must be positive");
  if (std::isnan(q)) return kNaN;
  if (q <= 0) return upper ? 1.0 : 0.0;
  if (std::isinf(q)) return upper ? 0.0 : 1.0;
  if (df >= 100000) return std::clamp(range_probability(q, k, upper), 0.0, 1.0);
  // s = sqrt(chi^2_df / df), density
  //   g(s) = df^(df/2) s^(df-1) exp(-df s^2 / 2) / (Gamma(df/2) 2^(df/2 - 1)).
  const double log_const =
      0.5 * df * std::log(df) - std::lgamma(0.5 * df) - (0.5 * df - 1) * std::log(2.0);
  const auto integrand = [&](double s) {
    if (s <= 0) return 0.0;
    const double log_g = log_const + (df - 1) * std::log(s) - 0.5 * df * s * s;
    return std::exp(log_g) * range_probability(q * s, k, upper);
  };
  // Split s at quantiles of its distribution so that each piece is smooth and
  // none is missed when df is large and the density is narrow.
  const boost::math::chi_squared chi2(df);
  std::vector<double> cuts = {0.0};
  for (double p : {1e-20, 1e-8, 1e-3, 0.1, 0.5, 0.9}) {
    cuts.push_back(std::sqrt(boost::math::quantile(chi2, p) / df));
  }
  for (double p : {1e-3, 1e-8, 1e-20}) {
    cuts.push_back(std::sqrt(boost::math::quantile(boost::math::complement(chi2, p)) / df));
  }
  if (upper) {
    // For a large q the tail P(R > q s) ~ exp(-q^2 s^2 / 4) pulls the
    // integrand's peak far below s = 1, to about sqrt((df - 1) / (df + q^2 / 2))
    // with width 1 / sqrt(2 df + q^2): cut around it as well.
    const double peak = std::sqrt(std::max(df - 1, 0.0) / (df + 0.5 * q * q));
    const double width = 1 / std::sqrt(2 * df + q * q);
    for (double d : {-6.0, -3.0, -1.0, 0.0, 1.0, 3.0, 6.0}) {
      if (peak + d * width > 0) cuts.push_back(peak + d * width);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return std::clamp(integrate_pieces(integrand, cuts, kOuterTolerance, 8), 0.0, 1.0);
}

}  // namespace

double studentized_range_sf(double q, int k, double df) {
  return studentized_range(q, k, df, true);
}
double studentized_range_cdf(double q, int k, double df) {
  return studentized_range(q, k, df, false);
}

std::vector<TukeyPair> tukey_hsd(Samples groups) {
  require_groups(groups, "Tukey HSD");
  const std::size_t k = groups.size();
  const double n_total = static_cast<double>(total_size(groups));
  const double df = n_total - static_cast<double>(k);
  if (df <= 0) throw std::invalid_argument("Tukey HSD: needs more values than groups");
  double within = 0;
  std::vector<double> means(k);
  for (std::size_t g = 0; g < k; ++g) {
    means[g] = mean(groups[g]);
    for (double v : groups[g]) within += (v - means[g]) * (v - means[g]);
  }
  const double mse = within / df;
  std::vector<TukeyPair> pairs;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      TukeyPair pair;
      pair.i = i;
      pair.j = j;
      pair.mean_difference = means[i] - means[j];
      const double normalise =
          1.0 / static_cast<double>(groups[i].size()) + 1.0 / static_cast<double>(groups[j].size());
      const double standard_err = std::sqrt(normalise * mse / 2);
      pair.statistic = std::abs(pair.mean_difference) / standard_err;
      pair.p_value = studentized_range_sf(pair.statistic, static_cast<int>(k), df);
      pairs.push_back(pair);
    }
  }
  return pairs;
}

TestResult kruskal_wallis(Samples groups) {
  require_groups(groups, "Kruskal-Wallis");
  std::vector<double> all;
  for (const auto& g : groups) all.insert(all.end(), g.begin(), g.end());
  const double n = static_cast<double>(all.size());
  const auto ranks = average_ranks(all);
  double h = 0;
  std::size_t offset = 0;
  for (const auto& g : groups) {
    const double r =
        std::accumulate(ranks.begin() + static_cast<std::ptrdiff_t>(offset),
                        ranks.begin() + static_cast<std::ptrdiff_t>(offset + g.size()), 0.0);
    h += r * r / static_cast<double>(g.size());
    offset += g.size();
  }
  h = 12.0 / (n * (n + 1)) * h - 3 * (n + 1);
  std::sort(all.begin(), all.end());
  const double tie_correction = 1 - tie_term_sorted(all) / (n * n * n - n);
  if (!(tie_correction > 0)) return {kNaN, kNaN};  // all values equal
  h /= tie_correction;
  const double df = static_cast<double>(groups.size() - 1);
  const double p =
      h <= 0 ? 1.0 : boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), h));
  return {h, p};
}

bool mann_whitney_uses_exact(Sample x, Sample y) {
  if (x.size() > 8 && y.size() > 8) return false;
  std::vector<double> all(x.begin(), x.end());
  all.insert(all.end(), y.begin(), y.end());
  std::sort(all.begin(), all.end());
  return std::adjacent_find(all.begin(), all.end()) == all.end();
}

namespace {

// P(U <= u_max) under the null hypothesis for samples of sizes m and n, by
// counting: f(m, n, u) = f(m - 1, n, u - n) + f(m, n - 1, u) (Mann and
// Whitney 1947), with only additions of non-negative counts.
double mann_whitney_exact_cdf(std::size_t m, std::size_t n, std::size_t u_max) {
  const std::size_t small = std::min(m, n), large = std::max(m, n);
  // counts[i][u]: arrangements of i values of the small sample among j of the
  // large one (j advanced in the outer loop) with statistic u <= u_max.
  std::vector<std::vector<double>> counts(small + 1, std::vector<double>(u_max + 1, 0.0));
  for (auto& c : counts) c[0] = 1;  // j = 0: only u = 0
  for (std::size_t j = 1; j <= large; ++j) {
    for (std::size_t i = 1; i <= small; ++i) {
      const auto& fewer = counts[i - 1];  // already advanced to j
      auto& c = counts[i];
      for (std::size_t u = j; u <= u_max; ++u) c[u] += fewer[u - j];
    }
  }
  const double arrangements = std::accumulate(counts[small].begin(), counts[small].end(), 0.0);
  // binom(m + n, small), as a product to keep it exact while it fits.
  double binom = 1;
  for (std::size_t i = 1; i <= small; ++i) {
    binom = binom * static_cast<double>(large + i) / static_cast<double>(i);
  }
  return arrangements / binom;
}

}  // namespace

MannWhitneyResult mann_whitney_u(Sample x, Sample y, MannWhitneyMethod method) {
  require_size(x, 1, "Mann-Whitney U (first sample)");
  require_size(y, 1, "Mann-Whitney U (second sample)");
  const double n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size());
  std::vector<double> all(x.begin(), x.end());
  all.insert(all.end(), y.begin(), y.end());
  const auto ranks = average_ranks(all);
  const double r1 =
      std::accumulate(ranks.begin(), ranks.begin() + static_cast<std::ptrdiff_t>(x.size()), 0.0);
  MannWhitneyResult result;
  result.u1 = r1 - n1 * (n1 + 1) / 2;
  const double u2 = n1 * n2 - result.u1;
  const double u = std::max(result.u1, u2);
  result.exact = method == MannWhitneyMethod::kExact ||
                 (method == MannWhitneyMethod::kAuto && mann_whitney_uses_exact(x, y));
  double p;
  if (result.exact) {
    // Two-sided: 2 P(U >= u) = 2 P(U <= n1 n2 - u) by symmetry.
    const auto u_low = static_cast<std::size_t>(std::llround(n1 * n2 - u));
    p = 2 * mann_whitney_exact_cdf(x.size(), y.size(), u_low);
  } else {
    std::sort(all.begin(), all.end());
    const double n = n1 + n2;
    const double s = std::sqrt(n1 * n2 / 12 * ((n + 1) - tie_term_sorted(all) / (n * (n - 1))));
    const double numerator = u - n1 * n2 / 2 - 0.5;  // continuity correction
    if (s == 0) {
      p = numerator > 0 ? 0.0 : 1.0;  // every value tied: no evidence either way
    } else {
      p = 2 * boost::math::cdf(boost::math::complement(boost::math::normal(), numerator / s));
    }
  }
  result.p_value = std::clamp(p, 0.0, 1.0);
  return result;
}

double bonferroni(double p_value, std::size_t comparisons) {
  return std::min(1.0, p_value * static_cast<double>(comparisons));
}

std::vector<double> bonferroni(std::span<const double> p_values) {
  std::vector<double> out;
  for (double p : p_values) out.push_back(bonferroni(p, p_values.size()));
  return out;
}

double cohens_d(Sample a, Sample b) {
  require_size(a, 1, "Cohen's d (first sample)");
  require_size(b, 1, "Cohen's d (second sample)");
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  if (na + nb <= 2) return kNaN;
  const double va = a.size() > 1 ? variance(a, 1) : 0.0;
  const double vb = b.size() > 1 ? variance(b, 1) : 0.0;
  const double pooled = std::sqrt(((na - 1) * va + (nb - 1) * vb) / (na + nb - 2));
  const double diff = mean(a) - mean(b);
  if (pooled == 0)
    return diff == 0 ? kNaN : std::copysign(std::numeric_limits<double>::infinity(), diff);
  return diff / pooled;
}

double relative_improvement(double value, double reference) {
  return (value - reference) / std::abs(reference);
}

}  // namespace fragaria::rl::stats
