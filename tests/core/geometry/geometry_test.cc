#include "core/geometry/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace binpick::core {
namespace {

TEST(GeometryTest, WrapAngleMapsIntoHalfOpenRange) {
  EXPECT_NEAR(WrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 1e-15);
  EXPECT_NEAR(WrapAngle(-2.0 * M_PI - 0.5), -0.5, 1e-12);
}

// Distance from p to the nearest of points[0, end).
double NearestBefore(const std::vector<Vec2>& points, size_t end, const Vec2& p) {
  double best = INFINITY;
  for (size_t i = 0; i < end; ++i) best = std::min(best, (points[i] - p).norm());
  return best;
}

TEST(GeometryTest, FarthestFirstPutsEachPointFarthestFromThoseBefore) {
  std::vector<Vec2> grid;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 2; ++j) grid.emplace_back(0.01 * i, 0.01 * j);
  }
  const std::vector<Vec2> order = FarthestFirst(grid);
  ASSERT_EQ(order.size(), grid.size());
  EXPECT_EQ(order[0], grid[0]);
  EXPECT_EQ(order[1], Vec2(0.04, 0.02));  // the opposite corner
  for (const Vec2& p : grid) {
    EXPECT_EQ(std::count(order.begin(), order.end(), p), 1);
  }
  for (size_t k = 1; k < order.size(); ++k) {
    const double chosen = NearestBefore(order, k, order[k]);
    for (size_t later = k + 1; later < order.size(); ++later) {
      EXPECT_LE(NearestBefore(order, k, order[later]), chosen + 1e-15) << k << " " << later;
    }
  }
  EXPECT_TRUE(FarthestFirst({}).empty());
}

TEST(GeometryTest, LeftNormalIsDirectionTurnedByQuarter) {
  const double a = 0.7;
  EXPECT_NEAR(Direction(a).dot(LeftNormal(a)), 0.0, 1e-15);
  EXPECT_GT(Cross(Direction(a), LeftNormal(a)), 0.0);
}

}  // namespace
}  // namespace binpick::core
