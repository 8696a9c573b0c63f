// Break-point following (core) runs unchanged on the simulated laser sensor.
#include <gtest/gtest.h>

#include <cmath>

#include "core/silhouette/breakpoint_follower.h"
#include "core/geometry/silhouette.h"
#include "sim/sensor/laser_sensor.h"
#include "tests/sim/sensor/sensor_test_scene.h"

namespace binpick::sim {
namespace {

TEST(SensorBreakpoint, FollowsTheOutlineOfABoxOnTheFloor) {
  // A 20 x 10 x 3 cm box on the floor, turned by 0.3 rad.
  auto scene = testing::LoadScene(
      R"(<geom type="box" size="0.5 0.5 0.01" pos="0 0 -0.01" group="1"/>
         <geom type="box" size="0.1 0.05 0.015" pos="0.05 -0.02 0.015" euler="0 0 0.3"/>)");
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 11);
  core::SearchRegion region;
  region.min_W = core::Vec2(-0.15, -0.15);
  region.max_W = core::Vec2(0.25, 0.15);
  region.floor_z = 0.0;
  const core::BreakpointResult result =
      core::FollowBreakpoints(sensor, region, core::BreakpointParams(), 5);
  ASSERT_EQ(result.status, core::BreakpointStatus::kOk) << result.reason;
  ASSERT_FALSE(result.silhouette.contours.empty());
  const core::Contour& outline = result.silhouette.contours[0];
  EXPECT_TRUE(outline.closed);
  // Area of the box's top view: 0.02 m^2 (break points sit within a march step of it).
  EXPECT_NEAR(std::abs(core::SignedArea(outline)), 0.02, 0.005);
  // Every request the follower made went through the sensor and cost sensor time.
  EXPECT_EQ(sensor.stats().points, result.measurements);
  EXPECT_GE(sensor.stats().sensor_time, 1e-3 * static_cast<double>(result.measurements));
}

}  // namespace
}  // namespace binpick::sim
