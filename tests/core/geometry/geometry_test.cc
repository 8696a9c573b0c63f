#include "core/geometry/geometry.h"

#include <gtest/gtest.h>

namespace binpick::core {
namespace {

TEST(GeometryTest, WrapAngleMapsIntoHalfOpenRange) {
  EXPECT_NEAR(WrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 1e-15);
  EXPECT_NEAR(WrapAngle(-2.0 * M_PI - 0.5), -0.5, 1e-12);
}

TEST(GeometryTest, LeftNormalIsDirectionTurnedByQuarter) {
  const double a = 0.7;
  EXPECT_NEAR(Direction(a).dot(LeftNormal(a)), 0.0, 1e-15);
  EXPECT_GT(Cross(Direction(a), LeftNormal(a)), 0.0);
}

}  // namespace
}  // namespace binpick::core
