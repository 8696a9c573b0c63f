// Intervals and tests against published values. Sources:
// [N98a] R. G. Newcombe, "Two-sided confidence intervals for the single proportion:
//        comparison of seven methods", Stat Med 17 (1998) 857-872, Table I.
// [FLL]  M. W. Fagerland, S. Lydersen, P. Laake, "Statistical Analysis of Contingency
//        Tables" (CRC 2017), chapter 8 (the Cavo et al. 2012 paired table 59, 6, 16, 80),
//        as printed by the authors' R package contingencytables.
// [R]    R's binom.test / quantile(type = 7), whose results are exact rationals here.
// Published values have 4 decimals: tolerance 5e-5 (half a unit in the last place) plus
// 1e-9 for our own rounding.
#include "eval/stats/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"

namespace binpick::eval {
namespace {

constexpr double kFourDecimals = 5e-5 + 1e-9;

TEST(StatisticsTest, NormalQuantile) {
  EXPECT_NEAR(NormalQuantileTwoSided(0.95), 1.959963984540054, 1e-12);
  EXPECT_NEAR(NormalQuantileTwoSided(0.99), 2.5758293035489, 1e-10);
  EXPECT_THROW(NormalQuantileTwoSided(1.0), core::InputError);
  EXPECT_THROW(NormalQuantileTwoSided(0.0), core::InputError);
}

TEST(StatisticsTest, WilsonMatchesNewcombeTableOne) {
  struct Case {
    int x, n;
    double lo, hi;
  };
  // [N98a] Table I, method 3 (score interval without continuity correction).
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605},
                        Case{0, 20, 0.0, 0.1611}, Case{1, 29, 0.0061, 0.1718}}) {
    const Interval w = WilsonInterval(c.x, c.n);
    EXPECT_NEAR(w.lo, c.lo, kFourDecimals) << c.x << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, kFourDecimals) << c.x << "/" << c.n;
  }
}

TEST(StatisticsTest, WilsonNineHundredFiftyOfAThousand) {
  // The figure users quote: 950/1000 -> [93.5%, 96.2%] (three decimals: tolerance 5e-4).
  const Interval w = WilsonInterval(950, 1000);
  EXPECT_NEAR(w.lo, 0.935, 5e-4);
  EXPECT_NEAR(w.hi, 0.962, 5e-4);
}

TEST(StatisticsTest, WilsonEdgesAreExactAndSymmetric) {
  const Interval none = WilsonInterval(0, 50);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_GT(none.hi, 0.0);
  const Interval all = WilsonInterval(50, 50);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 1.0 - none.hi, 1e-15);
  const Interval one = WilsonInterval(1, 1);
  EXPECT_EQ(one.hi, 1.0);
  EXPECT_GT(one.lo, 0.0);
  // Wider at higher confidence.
  const Interval w99 = WilsonInterval(30, 100, 0.99);
  const Interval w95 = WilsonInterval(30, 100, 0.95);
  EXPECT_LT(w99.lo, w95.lo);
  EXPECT_GT(w99.hi, w95.hi);
}

TEST(StatisticsTest, IntervalsRejectBadCounts) {
  EXPECT_THROW(WilsonInterval(0, 0), core::InputError);
  EXPECT_THROW(WilsonInterval(3, 2), core::InputError);
  EXPECT_THROW(WilsonInterval(-1, 2), core::InputError);
  EXPECT_THROW(ClopperPearsonInterval(0, 0), core::InputError);
  EXPECT_THROW(ClopperPearsonInterval(5, 4), core::InputError);
  EXPECT_THROW(WilsonInterval(1, 2, 1.5), core::InputError);
}

TEST(StatisticsTest, ClopperPearsonMatchesPublishedValues) {
  struct Case {
    int x, n;
    double lo, hi;
  };
  // [N98a] Table I, method 5 (exact), and [FLL] (13/16, 10/10, 0/10).
  for (const Case& c :
       {Case{81, 263, 0.2527, 0.3676}, Case{15, 148, 0.0578, 0.1617}, Case{0, 20, 0.0, 0.1684},
        Case{1, 29, 0.0009, 0.1776}, Case{13, 16, 0.5435, 0.9595}, Case{10, 10, 0.6915, 1.0},
        Case{0, 10, 0.0, 0.3085}}) {
    const Interval cp = ClopperPearsonInterval(c.x, c.n);
    EXPECT_NEAR(cp.lo, c.lo, kFourDecimals) << c.x << "/" << c.n;
    EXPECT_NEAR(cp.hi, c.hi, kFourDecimals) << c.x << "/" << c.n;
  }
}

TEST(StatisticsTest, ClopperPearsonZeroFailuresInThreeHundred) {
  // No failure in 300 trials: the exact upper bound on the failure rate is about 1.2%
  // (the "rule of three" gives 3/300 = 1%). At x = 0 the bound has the closed form
  // 1 - (alpha/2)^(1/n); at x = n the lower bound is (alpha/2)^(1/n).
  const Interval failures = ClopperPearsonInterval(0, 300);
  EXPECT_EQ(failures.lo, 0.0);
  EXPECT_NEAR(failures.hi, 1.0 - std::pow(0.025, 1.0 / 300.0), 1e-12);
  EXPECT_NEAR(failures.hi, 0.01222, 5e-6);
  const Interval successes = ClopperPearsonInterval(300, 300);
  EXPECT_EQ(successes.hi, 1.0);
  EXPECT_NEAR(successes.lo, std::pow(0.025, 1.0 / 300.0), 1e-12);
}

TEST(StatisticsTest, ClopperPearsonContainsWilsonForSmallCounts) {
  // The exact interval is conservative: wider than the score interval at these counts.
  for (int x = 0; x <= 20; ++x) {
    const Interval cp = ClopperPearsonInterval(x, 20);
    const Interval w = WilsonInterval(x, 20);
    EXPECT_LE(cp.lo, w.lo + 1e-12) << x;
    EXPECT_GE(cp.hi, w.hi - 1e-12) << x;
  }
}

TEST(StatisticsTest, McNemarExactMatchesPublishedValues) {
  // [FLL] Cavo et al.: McNemar exact conditional test P = 0.052479.
  EXPECT_NEAR(McNemarExactP({59, 6, 16, 80}), 0.052479, 5e-7);
  // [R] binom.test(2, 12): 2 * 79 / 4096; binom.test(0, 5): 2 / 32.
  EXPECT_NEAR(McNemarExactP({10, 2, 10, 3}), 2.0 * 79.0 / 4096.0, 1e-12);
  EXPECT_NEAR(McNemarExactP({0, 0, 5, 0}), 0.0625, 1e-12);
  // Symmetric in A and B.
  EXPECT_DOUBLE_EQ(McNemarExactP({1, 16, 6, 2}), McNemarExactP({1, 6, 16, 2}));
  // Equal discordant counts and no discordant pair: no evidence at all.
  EXPECT_EQ(McNemarExactP({5, 7, 7, 1}), 1.0);
  EXPECT_EQ(McNemarExactP({40, 0, 0, 60}), 1.0);
  EXPECT_THROW(McNemarExactP({1, -1, 0, 0}), core::InputError);
}

TEST(StatisticsTest, McNemarLargeTables) {
  // 0 vs 1000 discordant pairs: p = 2^-999, representable and positive.
  const double p = McNemarExactP({0, 0, 1000, 0});
  EXPECT_GT(p, 0.0);
  EXPECT_NEAR(std::log2(p), -999.0, 1e-9);
}

TEST(StatisticsTest, NewcombePairedMatchesPublishedValue) {
  // [FLL] Cavo et al.: Newcombe square-and-add, estimate -0.0621 (-0.1186 to -0.0046).
  const PairedDifference d = NewcombePairedDifference({59, 6, 16, 80});
  EXPECT_NEAR(d.estimate, (6.0 - 16.0) / 161.0, 1e-15);
  EXPECT_NEAR(d.interval.lo, -0.1186, kFourDecimals);
  EXPECT_NEAR(d.interval.hi, -0.0046, kFourDecimals);
  // Swapping A and B mirrors the interval.
  const PairedDifference swapped = NewcombePairedDifference({59, 16, 6, 80});
  EXPECT_NEAR(swapped.interval.lo, -d.interval.hi, 1e-12);
  EXPECT_NEAR(swapped.interval.hi, -d.interval.lo, 1e-12);
}

TEST(StatisticsTest, NewcombePairedEdges) {
  // Identical criteria (no discordant pair): estimate 0, a real interval around it.
  const PairedDifference same = NewcombePairedDifference({90, 0, 0, 10});
  EXPECT_EQ(same.estimate, 0.0);
  EXPECT_LT(same.interval.lo, 0.0);
  EXPECT_GT(same.interval.hi, 0.0);
  // A always succeeds, B always fails: difference 1, interval inside [-1, 1].
  const PairedDifference extreme = NewcombePairedDifference({0, 20, 0, 0});
  EXPECT_EQ(extreme.estimate, 1.0);
  EXPECT_LE(extreme.interval.hi, 1.0);
  EXPECT_GT(extreme.interval.lo, 0.5);
  // Everything succeeds: rates equal, interval within [-1, 1] and containing 0.
  const PairedDifference all = NewcombePairedDifference({25, 0, 0, 0});
  EXPECT_LE(all.interval.lo, 0.0);
  EXPECT_GE(all.interval.hi, 0.0);
  EXPECT_THROW(NewcombePairedDifference({0, 0, 0, 0}), core::InputError);
}

TEST(StatisticsTest, QuantileTypeSeven) {
  // [R] quantile(1:4, c(.5, .95)) = 2.5, 3.85; quantile(1:10, .95) = 9.55.
  EXPECT_DOUBLE_EQ(*Quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_NEAR(*Quantile({4, 1, 3, 2}, 0.95), 3.85, 1e-12);
  EXPECT_NEAR(*Quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.95), 9.55, 1e-12);
  EXPECT_DOUBLE_EQ(*Quantile({3, 9, 1}, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(*Quantile({3, 9, 1}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*Quantile({7}, 0.95), 7.0);
  EXPECT_FALSE(Quantile({}, 0.5).has_value());
  EXPECT_THROW(Quantile({1.0}, 1.5), core::InputError);
  EXPECT_THROW(Quantile({1.0, std::nan("")}, 0.5), core::InputError);
}

TEST(StatisticsTest, SpearmanMatchesPublishedValues) {
  // The worked example of Spearman's rho in the Wikipedia article (IQ against hours of
  // television per week, no ties): rho = -29/165.
  const std::vector<double> iq = {106, 100, 86, 101, 99, 103, 97, 113, 112, 110};
  const std::vector<double> tv = {7, 27, 2, 50, 28, 29, 20, 12, 6, 17};
  EXPECT_NEAR(*SpearmanRho(iq, tv), -29.0 / 165.0, 1e-12);
  // Ties take average ranks: [R] cor(c(1,2,2,3), c(1,3,2,4), method = "spearman") =
  // 0.9486833 (= 4.5 / sqrt(22.5)).
  EXPECT_NEAR(*SpearmanRho({1, 2, 2, 3}, {1, 3, 2, 4}), 4.5 / std::sqrt(22.5), 1e-12);
  // Score against 0/1 success, perfectly ordered: the ties in success cap rho at
  // 4 / sqrt(5 * 4) = 2 / sqrt(5) ([R] cor(4:1, c(1,1,0,0), method = "spearman")).
  EXPECT_NEAR(*SpearmanRho({0.9, 0.8, 0.2, 0.1}, {1, 1, 0, 0}), 2.0 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(*SpearmanRho({0.9, 0.8, 0.2, 0.1}, {0, 0, 1, 1}), -2.0 / std::sqrt(5.0), 1e-12);
  // Undefined: too short, or a constant sample.
  EXPECT_FALSE(SpearmanRho({1.0}, {2.0}).has_value());
  EXPECT_FALSE(SpearmanRho({1, 2, 3}, {1, 1, 1}).has_value());
  EXPECT_THROW(SpearmanRho({1, 2}, {1}), core::InputError);
  EXPECT_THROW(SpearmanRho({1, std::nan("")}, {1, 2}), core::InputError);
}

}  // namespace
}  // namespace binpick::eval
