#include "sim/pick/silhouette_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "core/geometry/silhouette.h"
#include "sim/scene/pile.h"
#include "sim/scene/scene.h"

namespace binpick::sim {
namespace {

// One flange; dz below its 12 mm thickness so that it is told from the floor.
Scenario Flange() {
  return ParseScenario(nlohmann::json::parse(R"({
    "workpieces": [{"model": "flange", "count": 1}],
    "planner": {"silhouette": {"dz": 0.008, "num_random_points": 200}}
  })"),
                       "silhouette_trial_test.json");
}

TEST(SilhouetteTrialTest, StreamsDifferBySeedIndexAndStream) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL}) {
    for (std::int64_t index : {0, 1, 2}) {
      for (std::uint64_t stream : {kSilhouetteSensorStream, kBreakpointStream, kCheckSensorStream,
                                   kCheckSensorStream + 1}) {
        seen.insert(TrialStreamSeed(seed, index, stream));
      }
    }
  }
  EXPECT_EQ(seen.size(), 3u * 3u * 4u);
  // Recorded runs replay only while the derivation stays put.
  EXPECT_EQ(TrialStreamSeed(1, 0, kBreakpointStream), TrialStreamSeed(1, 0, 2));
  EXPECT_NE(TrialStreamSeed(1, 0, kBreakpointStream), TrialStreamSeed(1, 1, kBreakpointStream));
}

TEST(SilhouetteTrialTest, SearchRegionIsTheBinInterior) {
  BinDef bin;
  bin.inner_size = {0.6, 0.4};
  const core::SearchRegion r = BinSearchRegion(bin);
  EXPECT_EQ(r.min_W, core::Vec2(-0.3, -0.2));
  EXPECT_EQ(r.max_W, core::Vec2(0.3, 0.2));
  ASSERT_TRUE(r.floor_z.has_value());
  EXPECT_EQ(*r.floor_z, 0.0);
  ASSERT_TRUE(r.interior_min_W.has_value() && r.interior_max_W.has_value());
  EXPECT_EQ(*r.interior_min_W, r.min_W);
  EXPECT_EQ(*r.interior_max_W, r.max_W);
}

TEST(SilhouetteTrialTest, PartAtPointNamesThePartAMeasuredPointLiesOn) {
  const Scene scene = Scene::Build(Flange());
  const PileResult pile = GeneratePile(scene, 1, 0);
  ASSERT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
  const PartTruth& flange = pile.truth.parts.at(0);
  const core::Vec3 pivot(0.0, 0.0, 4.0);
  // On its top face (a flange lies flat: the ring between r 20 and 60 mm, top at top_z).
  const core::Vec3 c = flange.p_WP;
  const core::Vec3 on_top(c.x() + 0.04, c.y(), flange.top_z);
  EXPECT_EQ(PartAtPoint(scene, *pile.data, on_top, pivot), 0);
  // A reading 1 cm beyond the outer rim at the top's height (a mixed reading at the
  // depth edge): still the flange.
  EXPECT_EQ(PartAtPoint(scene, *pile.data, core::Vec3(c.x() + 0.07, c.y(), flange.top_z), pivot),
            0);
  // 3 cm above the top is on no part, and so is the floor 20 cm away.
  EXPECT_EQ(PartAtPoint(scene, *pile.data, on_top + core::Vec3(0.0, 0.0, 0.03), pivot), -1);
  EXPECT_EQ(PartAtPoint(scene, *pile.data, core::Vec3(c.x() + 0.2, c.y(), 0.0), pivot), -1);
}

TEST(SilhouetteTrialTest, FollowsTheFlangeDeterministically) {
  const Scenario scenario = Flange();
  const Scene scene = Scene::Build(scenario);
  const PileResult pile = GeneratePile(scene, 1, 0);
  ASSERT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
  ASSERT_EQ(pile.truth.topmost, 0);

  const TrialSilhouette a = ExtractTrialSilhouette(scene.model(), *pile.data, scenario,
                                                   scenario.planner.silhouette, {}, 1, 0, true);
  ASSERT_EQ(a.result.status, core::BreakpointStatus::kOk) << a.result.reason;
  // Every request was a sensor point; every return was recorded.
  EXPECT_EQ(a.stats.points, a.result.measurements);
  EXPECT_EQ(static_cast<std::int64_t>(a.points.size()), a.stats.returns);
  EXPECT_GE(a.stats.sensor_time, 1e-3 * static_cast<double>(a.stats.points));

  // The outer contour encloses about the area of the flange's outer outline, and the
  // origin lies on the flange.
  const core::Silhouette& truth = pile.truth.topmost_outline;
  ASSERT_FALSE(truth.contours.empty());
  const double true_outer_area = core::SignedArea(truth.contours[0]);
  ASSERT_GT(true_outer_area, 0.005);
  ASSERT_FALSE(a.result.silhouette.contours.empty());
  const core::Contour& outer = a.result.silhouette.contours[0];
  ASSERT_TRUE(outer.closed);
  EXPECT_NEAR(std::abs(core::SignedArea(outer)), true_outer_area, 0.1 * true_outer_area);
  EXPECT_TRUE(core::ContourContains(truth.contours[0], a.result.origin_W.head<2>()));

  // Same (seed, index): the same silhouette; another index: another search.
  const TrialSilhouette b = ExtractTrialSilhouette(scene.model(), *pile.data, scenario,
                                                   scenario.planner.silhouette, {}, 1, 0);
  EXPECT_EQ(b.result.measurements, a.result.measurements);
  EXPECT_EQ(b.result.origin_W, a.result.origin_W);
  ASSERT_EQ(b.result.silhouette.contours.size(), a.result.silhouette.contours.size());
  EXPECT_EQ(b.result.silhouette.contours[0].points, outer.points);
  EXPECT_TRUE(b.points.empty());  // not recording
  const TrialSilhouette c = ExtractTrialSilhouette(scene.model(), *pile.data, scenario,
                                                   scenario.planner.silhouette, {}, 1, 1);
  EXPECT_NE(c.result.origin_W, a.result.origin_W);
}

}  // namespace
}  // namespace binpick::sim
