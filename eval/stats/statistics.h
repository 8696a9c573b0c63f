// Statistics of Monte-Carlo pick trials: intervals for a success rate, the paired
// comparison of two ranking criteria, and sample quantiles.
//
// Conventions: counts are non-negative integers; proportions and interval bounds are in
// [0, 1] (differences in [-1, 1]); `confidence` is the two-sided level, e.g. 0.95.
// Functions that need at least one observation throw core::InputError when given none
// (n = 0); the summary writes such fields as JSON null instead of calling them.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace binpick::eval {

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// The two-sided standard normal quantile z with P(|Z| <= z) = confidence
/// (1.959963984540054 for 0.95). Throws core::InputError unless 0 < confidence < 1.
double NormalQuantileTwoSided(double confidence);

/// Wilson score interval (Wilson 1927; Newcombe 1998a, method 3) for `successes` out of
/// `n` trials: the set of p whose score test does not reject at the given level.
/// Requires n >= 1 and 0 <= successes <= n (else core::InputError). Never leaves [0, 1];
/// lo = 0 exactly when successes = 0 and hi = 1 exactly when successes = n.
Interval WilsonInterval(std::int64_t successes, std::int64_t n, double confidence = 0.95);

/// Clopper-Pearson "exact" interval (Clopper & Pearson 1934) from beta quantiles:
/// lo = B^-1(alpha/2; x, n - x + 1) (0 when x = 0), hi = B^-1(1 - alpha/2; x + 1, n - x)
/// (1 when x = n), alpha = 1 - confidence. Same as R's binom.test(x, n)$conf.int.
/// Requires n >= 1 and 0 <= successes <= n (else core::InputError).
Interval ClopperPearsonInterval(std::int64_t successes, std::int64_t n, double confidence = 0.95);

/// A paired 2x2 table of two criteria A and B tried on the same trials.
struct PairedCounts {
  std::int64_t both_success = 0;  ///< A succeeded and B succeeded.
  std::int64_t only_a = 0;        ///< A succeeded, B failed (discordant).
  std::int64_t only_b = 0;        ///< A failed, B succeeded (discordant).
  std::int64_t both_fail = 0;     ///< both failed.
  std::int64_t Total() const { return both_success + only_a + only_b + both_fail; }
};

/// McNemar's exact (conditional) test, two-sided: conditional on the d = only_a + only_b
/// discordant pairs, only_a ~ Binomial(d, 1/2) under "equal success rates", and
/// p = min(1, 2 P(X <= min(only_a, only_b))). Equal to R's
/// binom.test(only_a, only_a + only_b)$p.value and exact2x2::mcnemar.exact. p = 1 when
/// there is no discordant pair. Throws core::InputError on negative counts.
double McNemarExactP(const PairedCounts& counts);

/// The difference of success rates, rate(A) - rate(B) = (only_a - only_b) / n, and its
/// interval, for paired data.
struct PairedDifference {
  double estimate = 0.0;
  Interval interval;
};

/// Newcombe's (1998b) method 10 for paired proportions, also called the "square-and-add"
/// or hybrid score interval: Wilson intervals of both marginal rates combined through
/// the estimated correlation phi of the two marginals, with phi's numerator
/// (both_success * both_fail - only_a * only_b) reduced by n/2 when it exceeds n/2 and
/// set to 0 when between 0 and n/2 (Newcombe's correction), phi = 0 when a marginal is
/// 0 or n. Recommended over Wald intervals by Fagerland, Lydersen & Laake, "Recommended
/// tests and confidence intervals for paired binomial proportions", Statistics in
/// Medicine 33 (2014) 2850-2875, for its coverage at small n and near 0 or 1 (a Wald
/// interval collapses to a point when there is no discordant pair). Reference: R. G. Newcombe,
/// "Improved confidence intervals for the difference between binomial proportions based on paired
/// data", Statistics in Medicine 17 (1998) 2635-2650. Requires counts.Total() >= 1 (else
/// core::InputError). Bounds lie in [-1, 1].
PairedDifference NewcombePairedDifference(const PairedCounts& counts, double confidence = 0.95);

/// Sample quantile, definition 7 of Hyndman & Fan (1996) (R's default quantile type,
/// NumPy's default "linear"): with x sorted ascending and h = (n - 1) q,
/// Q(q) = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]). Q(0.5) is the usual
/// median, Q(1) the maximum. `values` need not be sorted; NaN is not allowed.
/// Returns nullopt for an empty sample. Throws core::InputError unless 0 <= q <= 1.
std::optional<double> Quantile(std::vector<double> values, double q);

/// Spearman's rank correlation rho of paired samples: Pearson's correlation of the ranks,
/// ties given their average rank (so a 0/1 variable such as success works). nullopt when
/// there are fewer than two pairs or either sample is constant (rho is undefined).
/// Throws core::InputError when the sizes differ or a value is not finite.
std::optional<double> SpearmanRho(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace binpick::eval
