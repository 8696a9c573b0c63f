#include "eval/stats/statistics.h"

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/statistics/bivariate_statistics.hpp>
#include <cmath>
#include <numeric>
#include <string>

#include "core/errors.h"

namespace binpick::eval {
namespace {

void CheckConfidence(double confidence) {
  core::ThrowUnless(
      confidence > 0.0 && confidence < 1.0,
      "confidence level must lie strictly between 0 and 1, got " + std::to_string(confidence));
}

void CheckCounts(std::int64_t successes, std::int64_t n) {
  core::ThrowUnless(n >= 1, "an interval needs at least one trial, got n = " + std::to_string(n));
  core::ThrowUnless(successes >= 0 && successes <= n, "successes must lie in [0, n], got " +
                                                          std::to_string(successes) +
                                                          " of n = " + std::to_string(n));
}

}  // namespace

double NormalQuantileTwoSided(double confidence) {
  CheckConfidence(confidence);
  // The upper alpha/2 point, taken from the complement for accuracy near confidence 1.
  const boost::math::normal_distribution<double> normal;
  return boost::math::quantile(boost::math::complement(normal, (1.0 - confidence) / 2.0));
}

Interval WilsonInterval(std::int64_t successes, std::int64_t n, double confidence) {
  CheckCounts(successes, n);
  const double z = NormalQuantileTwoSided(confidence);
  const double x = static_cast<double>(successes);
  const double m = static_cast<double>(n);
  const double z2 = z * z;
  // Roots in p of (x - m p)^2 = z^2 m p (1 - p).
  const double centre = (x + z2 / 2.0) / (m + z2);
  const double half = z / (m + z2) * std::sqrt(x * (m - x) / m + z2 / 4.0);
  Interval interval{std::max(0.0, centre - half), std::min(1.0, centre + half)};
  // The bounds are exactly 0 and 1 at the extremes; rounding would leave 1e-17.
  if (successes == 0) interval.lo = 0.0;
  if (successes == n) interval.hi = 1.0;
  return interval;
}

Interval ClopperPearsonInterval(std::int64_t successes, std::int64_t n, double confidence) {
  CheckCounts(successes, n);
  CheckConfidence(confidence);
  const double alpha = 1.0 - confidence;
  const double x = static_cast<double>(successes);
  const double m = static_cast<double>(n);
  Interval interval{0.0, 1.0};
  if (successes > 0) {
    const boost::math::beta_distribution<double> lower(x, m - x + 1.0);
    interval.lo = boost::math::quantile(lower, alpha / 2.0);
  }
  if (successes < n) {
    const boost::math::beta_distribution<double> upper(x + 1.0, m - x);
    interval.hi = boost::math::quantile(boost::math::complement(upper, alpha / 2.0));
  }
  return interval;
}

double McNemarExactP(const PairedCounts& counts) {
  core::ThrowUnless(
      counts.both_success >= 0 && counts.only_a >= 0 && counts.only_b >= 0 && counts.both_fail >= 0,
      "paired counts must be non-negative");
  const std::int64_t discordant = counts.only_a + counts.only_b;
  if (discordant == 0) return 1.0;
  const std::int64_t smaller = std::min(counts.only_a, counts.only_b);
  // Binomial(d, 1/2) is symmetric, so doubling one tail is the two-sided exact p-value.
  const boost::math::binomial_distribution<double> binomial(static_cast<double>(discordant), 0.5);
  const double tail = boost::math::cdf(binomial, static_cast<double>(smaller));
  return std::min(1.0, 2.0 * tail);
}

PairedDifference NewcombePairedDifference(const PairedCounts& counts, double confidence) {
  core::ThrowUnless(
      counts.both_success >= 0 && counts.only_a >= 0 && counts.only_b >= 0 && counts.both_fail >= 0,
      "paired counts must be non-negative");
  const std::int64_t n = counts.Total();
  core::ThrowUnless(n >= 1, "a paired difference needs at least one pair, got none");
  const std::int64_t a_successes = counts.both_success + counts.only_a;
  const std::int64_t b_successes = counts.both_success + counts.only_b;
  const double m = static_cast<double>(n);
  const double p1 = static_cast<double>(a_successes) / m;
  const double p2 = static_cast<double>(b_successes) / m;
  const Interval w1 = WilsonInterval(a_successes, n, confidence);
  const Interval w2 = WilsonInterval(b_successes, n, confidence);

  // Correlation of the two marginals, with Newcombe's correction of the numerator.
  double phi = 0.0;
  if (a_successes > 0 && a_successes < n && b_successes > 0 && b_successes < n) {
    const double product = static_cast<double>(a_successes) * static_cast<double>(n - a_successes) *
                           static_cast<double>(b_successes) * static_cast<double>(n - b_successes);
    const double numerator =
        static_cast<double>(counts.both_success) * static_cast<double>(counts.both_fail) -
        static_cast<double>(counts.only_a) * static_cast<double>(counts.only_b);
    double corrected = 0.0;
    if (numerator > m / 2.0) {
      corrected = numerator - m / 2.0;
    } else if (numerator < 0.0) {
      corrected = numerator;
    }
    phi = corrected / std::sqrt(product);
  }

  // Square and add the marginal distances to the Wilson bounds.
  const double d1 = p1 - w1.lo;
  const double u1 = w1.hi - p1;
  const double d2 = p2 - w2.lo;
  const double u2 = w2.hi - p2;
  const double below = std::sqrt(std::max(0.0, d1 * d1 - 2.0 * phi * d1 * u2 + u2 * u2));
  const double above = std::sqrt(std::max(0.0, d2 * d2 - 2.0 * phi * d2 * u1 + u1 * u1));
  PairedDifference result;
  result.estimate = p1 - p2;
  result.interval = {std::max(-1.0, result.estimate - below),
                     std::min(1.0, result.estimate + above)};
  return result;
}

std::optional<double> Quantile(std::vector<double> values, double q) {
  core::ThrowUnless(q >= 0.0 && q <= 1.0,
                    "quantile level must lie in [0, 1], got " + std::to_string(q));
  if (values.empty()) return std::nullopt;
  for (const double v : values) {
    core::ThrowUnless(!std::isnan(v), "quantile of a sample containing NaN");
  }
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * q;
  const auto below = static_cast<size_t>(std::floor(h));
  if (below + 1 >= values.size()) return values.back();
  const double fraction = h - static_cast<double>(below);
  return values[below] + fraction * (values[below + 1] - values[below]);
}

namespace {

// Ranks 1..n, ties given the average of the ranks they span.
std::vector<double> AverageRanks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&v](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> ranks(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

}  // namespace

std::optional<double> SpearmanRho(const std::vector<double>& x, const std::vector<double>& y) {
  core::ThrowUnless(x.size() == y.size(), "rank correlation of samples of different sizes (" +
                                              std::to_string(x.size()) + " and " +
                                              std::to_string(y.size()) + ")");
  for (size_t i = 0; i < x.size(); ++i) {
    core::ThrowUnless(std::isfinite(x[i]) && std::isfinite(y[i]),
                      "rank correlation of a sample with a non-finite value");
  }
  if (x.size() < 2) return std::nullopt;
  const auto constant = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [&v](double e) { return e == v.front(); });
  };
  if (constant(x) || constant(y)) return std::nullopt;
  return boost::math::statistics::correlation_coefficient(AverageRanks(x), AverageRanks(y));
}

}  // namespace binpick::eval
