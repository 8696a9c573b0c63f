#include "core/silhouette/range_sensor.h"

#include <gtest/gtest.h>

#include <optional>

namespace binpick::core {
namespace {

// Returns a point on the plane z = x for x < 1, no return beyond.
class RampSensor : public RangeSensor {
 public:
  std::optional<Vec3> Measure(const Vec2& target_W) override {
    if (target_W.x() >= 1.0) return std::nullopt;
    return Vec3(target_W.x(), target_W.y(), target_W.x());
  }
};

TEST(RangeSensorTest, CountingSensorForwardsAndCountsNoReturnsToo) {
  RampSensor ramp;
  CountingRangeSensor counting(ramp);
  EXPECT_EQ(counting.count(), 0);
  const auto p = counting.Measure({0.25, 2.0});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(*p, Vec3(0.25, 2.0, 0.25));
  EXPECT_FALSE(counting.Measure({1.5, 0.0}).has_value());
  EXPECT_EQ(counting.count(), 2);
  // Used through the base class, as the algorithm does.
  RangeSensor& base = counting;
  base.Measure({0.0, 0.0});
  EXPECT_EQ(counting.count(), 3);
  counting.ResetCount();
  EXPECT_EQ(counting.count(), 0);
}

}  // namespace
}  // namespace binpick::core
