#include "sim/pick/pick_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/silhouette/breakpoint_follower.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

Scenario SinglePart() {
  return ParseScenario(nlohmann::json::parse(R"({
    "workpieces": [{"model": "flange", "count": 1}],
    "physics": {"cone": "elliptic", "impratio": 10, "solver": "Newton", "timestep": 0.004}
  })"),
                       "pick_trial_test.json");
}

TEST(PickTrialTest, CriteriaShareThePileAndTheSilhouette) {
  PickTrial trial(SinglePart());
  const std::vector<PickTrialResult> results = trial.Run(3, 0, {"paper", "centroid"});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].criterion, "paper");
  EXPECT_EQ(results[1].criterion, "centroid");
  for (const PickTrialResult& r : results) {
    EXPECT_EQ(r.pile_status, "settled");
    EXPECT_NE(r.outcome, PickOutcome::kPhysicsFailure) << r.detail;
    EXPECT_GT(r.points, 0);
    EXPECT_GT(r.sensing_time_s, 0.0);
    EXPECT_EQ(r.grasps_found, results[0].grasps_found);
    if (r.execution) {
      EXPECT_GT(r.simulated_time_s, r.sensing_time_s);
    }
  }
}

TEST(PickTrialTest, SameSeedGivesTheSameRecord) {
  const Scenario scenario = SinglePart();
  PickTrial a(scenario);
  PickTrial b(scenario);
  const PickTrialResult ra = a.Run(5, 1, {"paper"}).at(0);
  const PickTrialResult rb = b.Run(5, 1, {"paper"}).at(0);
  EXPECT_EQ(ra.outcome, rb.outcome);
  EXPECT_EQ(ra.points, rb.points);
  EXPECT_EQ(ra.simulated_time_s, rb.simulated_time_s);
  const nlohmann::ordered_json j = PickTrialResultToJson(ra);
  EXPECT_EQ(j["outcome"], PickOutcomeName(ra.outcome));
  EXPECT_TRUE(j.contains("slip_mm"));
  EXPECT_TRUE(j.contains("grasp"));
}

Scenario LoneChannel() {
  return ParseScenario(
      nlohmann::json::parse(R"({"workpieces": [{"model": "u_channel", "count": 1}]})"),
      "pick_trial_test.json");
}

TEST(PickTrialTest, LonePartIsSensedGraspedAndPlacedOnTheTable) {
  PickTrial trial(LoneChannel());
  const PickTrialResult r = trial.Run(2, 0, {"paper"}).at(0);
  ASSERT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;
  ASSERT_TRUE(r.execution.has_value());
  ASSERT_TRUE(r.grasp.has_value());
  EXPECT_EQ(r.target_model, "u_channel");
  EXPECT_GE(r.parts_tried, 1);
  // One attempt per part tried; the last is the executed pick, closed on its aperture.
  ASSERT_EQ(r.attempts.size(), static_cast<size_t>(r.parts_tried));
  EXPECT_EQ(r.attempts.back().result, "success");
  EXPECT_EQ(r.attempts.back().target_model, "u_channel");
  ASSERT_TRUE(r.attempts.back().grip_opening.has_value());
  ASSERT_TRUE(r.attempts.back().aperture.has_value());
  EXPECT_NEAR(*r.attempts.back().grip_opening, r.grasp->aperture, 0.008);
  EXPECT_EQ(PickTrialResultToJson(r)["attempts"].size(), r.attempts.size());
  // The random points, the silhouette and the landing checks all cost measurements.
  EXPECT_GT(r.points, core::BreakpointParams{}.num_random_points + 50);
  EXPECT_GT(r.simulated_time_s, r.sensing_time_s + 1.0);
  ASSERT_TRUE(r.execution->after_transport.has_value());
  EXPECT_LT(r.execution->after_transport->slip_mm, 3.0);
  // The fingertips went below the part's lower contact height, above the landing zones.
  EXPECT_LT(r.execution->tip_z_reached, r.grip_z);
  EXPECT_GT(r.grip_z, r.landing_max_z);
}

TEST(PickTrialTest, PickFromContinuesFromTheGivenState) {
  PickTrial trial(LoneChannel());
  PileResult pile = GeneratePile(trial.scene(), 2, 0);
  ASSERT_EQ(pile.status, PileStatus::kSettled);
  const ScenePart& part = trial.scene().parts().at(0);
  const double x_before = pile.data->xpos[3 * part.body_id];
  const PickTrialResult r = trial.PickFrom(pile.data.get(), 77, "paper");
  ASSERT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;
  // The state is the one after the pick: the part is on the table beside the bin.
  const double x_after = pile.data->xpos[3 * part.body_id];
  EXPECT_GT(std::abs(x_after - x_before), 0.2);
  // Nothing left in the bin: the next pick finds no workpiece.
  const PickTrialResult next = trial.PickFrom(pile.data.get(), 78, "paper");
  EXPECT_EQ(next.outcome, PickOutcome::kNoWorkpiece) << next.detail;
}

TEST(PickTrialTest, UnknownCriterionIsAnError) {
  PickTrial trial(SinglePart());
  EXPECT_ANY_THROW(trial.Run(1, 0, {"no_such_criterion"}));
}

}  // namespace
}  // namespace binpick::sim
