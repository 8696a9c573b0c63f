#include "core/checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "core/errors.h"

namespace binpick::core {
namespace {

constexpr CheckWording kWording{"grasper ", " must be finite and > 0"};

std::string PositiveError(double v) {
  try {
    RequirePositive(v, "max_opening", kWording);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string NonNegativeError(double v) {
  try {
    RequireNonNegative(v, "friction", {"grasper ", " must be finite and >= 0"});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Checks, PositiveAcceptsFinitePositiveValues) {
  EXPECT_EQ(PositiveError(1e-300), "");
  EXPECT_EQ(PositiveError(0.12), "");
  EXPECT_EQ(PositiveError(std::numeric_limits<double>::max()), "");
}

TEST(Checks, PositiveRejectsZeroNegativeNanAndInfinityWithTheValue) {
  EXPECT_EQ(PositiveError(0.0), "grasper max_opening must be finite and > 0, got 0");
  EXPECT_EQ(PositiveError(-0.25), "grasper max_opening must be finite and > 0, got -0.25");
  EXPECT_EQ(PositiveError(std::nan("")), "grasper max_opening must be finite and > 0, got nan");
  EXPECT_EQ(PositiveError(std::numeric_limits<double>::infinity()),
            "grasper max_opening must be finite and > 0, got inf");
  EXPECT_EQ(PositiveError(-std::numeric_limits<double>::infinity()),
            "grasper max_opening must be finite and > 0, got -inf");
}

TEST(Checks, NonNegativeAcceptsZeroAndRejectsNegativeNanAndInfinity) {
  EXPECT_EQ(NonNegativeError(0.0), "");
  EXPECT_EQ(NonNegativeError(0.5), "");
  EXPECT_EQ(NonNegativeError(-1e-9), "grasper friction must be finite and >= 0, got -1e-09");
  EXPECT_NE(NonNegativeError(std::nan("")).find("got nan"), std::string::npos);
  EXPECT_NE(NonNegativeError(std::numeric_limits<double>::infinity()).find("got inf"),
            std::string::npos);
}

TEST(Checks, AtLeastNamesTheBoundAndTheValue) {
  EXPECT_NO_THROW(RequireAtLeast(1, 1, "max_measurements", "breakpoint params: "));
  try {
    RequireAtLeast(-3, 0, "max_restarts", "breakpoint params: ");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "breakpoint params: max_restarts must be >= 0, got -3");
  }
}

TEST(Checks, FormatNumberRoundTrips) {
  const double values[] = {0.0,
                           -0.0,
                           0.1,
                           1.0 / 3.0,
                           -2.5e-308,
                           6.02214076e23,
                           1e-9,
                           123456789.123456789,
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::denorm_min(),
                           kPi};
  for (const double v : values) {
    const std::string text = FormatNumber(v);
    const double back = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(back, v) << text;
    EXPECT_EQ(std::signbit(back), std::signbit(v)) << text;
  }
}

TEST(Checks, FormatNumberIsShortAndSpellsNonFiniteValues) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(-2.0), "-2");
  EXPECT_EQ(FormatNumber(1e-9), "1e-09");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
}

TEST(Checks, FormatNumberWithSignificantDigitsIsPrintfG) {
  EXPECT_EQ(FormatNumber(0.123456789, 6), "0.123457");
  EXPECT_EQ(FormatNumber(0.1, 17), "0.10000000000000001");
  EXPECT_EQ(FormatNumber(2.0, 6), "2");
}

TEST(Checks, PiIsTheClosestDouble) {
  EXPECT_EQ(kPi, M_PI);
  EXPECT_EQ(std::sin(kPi) < 1.3e-16, true);
}

}  // namespace
}  // namespace binpick::core
