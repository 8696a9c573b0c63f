#include "core/silhouette/heightmap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/errors.h"

namespace binpick::core {
namespace {

TEST(HeightMapTest, NodesAndNearestHeight) {
  HeightMap map = MakeFlatHeightMap(0.01, Vec2(1.0, 2.0), 3, 2, 0.5);
  map.At(2, 1) = 0.7;
  map.At(0, 1) = std::nan("");
  EXPECT_EQ(map.Node(2, 1), Vec2(1.02, 2.01));
  EXPECT_DOUBLE_EQ(*map.HeightAt({1.0204, 2.0096}), 0.7);
  EXPECT_DOUBLE_EQ(*map.HeightAt({1.0, 2.0}), 0.5);
  EXPECT_FALSE(map.HeightAt({1.0, 2.01}).has_value());   // NaN: no return
  EXPECT_FALSE(map.HeightAt({0.99, 2.0}).has_value());   // outside
  EXPECT_FALSE(map.HeightAt({1.0, 2.016}).has_value());  // beyond the last row
  EXPECT_TRUE(map.MinCorner().isApprox(Vec2(0.995, 1.995)));
  EXPECT_TRUE(map.MaxCorner().isApprox(Vec2(1.025, 2.015)));
}

TEST(HeightMapTest, ValidationNamesTheProblem) {
  HeightMap map = MakeFlatHeightMap(0.01, Vec2::Zero(), 2, 2, 0.0);
  map.z.pop_back();
  try {
    ValidateHeightMap(map);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cols*rows"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeFlatHeightMap(0.0, Vec2::Zero(), 2, 2, 0.0), InputError);
  EXPECT_THROW(MakeFlatHeightMap(0.01, Vec2::Zero(), 0, 2, 0.0), InputError);
  map = MakeFlatHeightMap(0.01, Vec2::Zero(), 2, 2, 0.0);
  map.z[1] = INFINITY;
  EXPECT_THROW(ValidateHeightMap(map), InputError);
}

TEST(HeightMapTest, PaintRegionWithHoleAndSlope) {
  HeightMap map = MakeFlatHeightMap(0.01, Vec2(-0.1, -0.1), 21, 21, 0.0);
  const std::vector<Vec2> outer{{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
  const std::vector<Vec2> hole{{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}};
  PaintRegion(map, {outer, hole}, 0.03, Vec2(0.1, 0.0));
  EXPECT_DOUBLE_EQ(*map.HeightAt({0.0, 0.0}), 0.0);                   // the hole
  EXPECT_NEAR(*map.HeightAt({0.04, 0.0}), 0.03 + 0.1 * 0.04, 1e-12);  // on the slope
  EXPECT_DOUBLE_EQ(*map.HeightAt({0.08, 0.0}), 0.0);                  // outside
  EXPECT_TRUE(InsideRings({outer, hole}, {0.03, 0.03}));
  EXPECT_FALSE(InsideRings({outer, hole}, {0.01, 0.01}));
}

TEST(HeightMapSensorTest, ExactWithoutOptions) {
  HeightMap map = MakeFlatHeightMap(0.001, Vec2::Zero(), 11, 11, 0.2);
  HeightMapSensor sensor(map, {});
  const auto p = sensor.Measure({0.005, 0.004});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(*p, Vec3(0.005, 0.004, 0.2));
  EXPECT_FALSE(sensor.Measure({0.5, 0.0}).has_value());
  EXPECT_THROW(sensor.Measure({NAN, 0.0}), InputError);
}

TEST(HeightMapSensorTest, NoiseHasTheRequestedSigmaAndIsSeeded) {
  HeightMap map = MakeFlatHeightMap(0.01, Vec2::Zero(), 2, 2, 0.0);
  HeightMapSensorOptions options;
  options.noise_sigma = 0.003;
  options.seed = 42;
  HeightMapSensor a(map, options), b(map, options);
  options.seed = 43;
  HeightMapSensor c(map, options);
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    const double za = a.Measure({0.0, 0.0})->z();
    EXPECT_EQ(za, b.Measure({0.0, 0.0})->z());
    differs = differs || za != c.Measure({0.0, 0.0})->z();
    sum += za;
    sum2 += za * za;
  }
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.003 / std::sqrt(n));
  EXPECT_NEAR(sigma, 0.003, 0.0001);
  EXPECT_TRUE(differs);
}

TEST(HeightMapSensorTest, DropoutsAtTheRequestedRate) {
  HeightMap map = MakeFlatHeightMap(0.01, Vec2::Zero(), 2, 2, 0.0);
  HeightMapSensorOptions options;
  options.dropout_probability = 0.2;
  options.seed = 1;
  HeightMapSensor sensor(map, options);
  int missing = 0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) missing += sensor.Measure({0.0, 0.0}) ? 0 : 1;
  EXPECT_NEAR(missing / static_cast<double>(n), 0.2, 0.02);
}

TEST(HeightMapSensorTest, MixedReturnsAtAStep) {
  // Step from 0.05 (x < 0) to 0 (x >= 0): a spot on the step reads in between.
  HeightMap map = MakeFlatHeightMap(0.0005, Vec2(-0.01, -0.01), 41, 41, 0.0);
  PaintRegion(map, {{{-0.02, -0.02}, {-0.0001, -0.02}, {-0.0001, 0.02}, {-0.02, 0.02}}}, 0.05);
  HeightMapSensorOptions options;
  options.spot_radius = 0.002;
  HeightMapSensor sensor(map, options);
  const double on_step = sensor.Measure({0.0, 0.0})->z();
  EXPECT_GT(on_step, 0.01);
  EXPECT_LT(on_step, 0.04);
  EXPECT_DOUBLE_EQ(sensor.Measure({-0.005, 0.0})->z(), 0.05);  // spot wholly on top
  EXPECT_DOUBLE_EQ(sensor.Measure({0.005, 0.0})->z(), 0.0);
}

TEST(HeightMapSensorTest, InvalidOptionsThrow) {
  HeightMap map = MakeFlatHeightMap(0.01, Vec2::Zero(), 2, 2, 0.0);
  HeightMapSensorOptions options;
  options.noise_sigma = -1.0;
  EXPECT_THROW(HeightMapSensor(map, options), InputError);
  options = {};
  options.dropout_probability = 1.0;
  EXPECT_THROW(HeightMapSensor(map, options), InputError);
}

}  // namespace
}  // namespace binpick::core
