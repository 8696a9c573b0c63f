// The parts and positions a pick tries on the paper's bin: planner.max_parts_tried caps the
// parts traced, planner.slide_step moves a grasp along its jaws when no grasp of a part is
// admitted at its representative position, and an aborted descent backs off to the next
// part (sim/pick/pick_trial_attempts.cc). Piles of
// scenarios/paper.json, seed 1, whose records show each case.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

Scenario Paper() {
  return LoadScenario(std::string(BINPICK_SOURCE_DIR) + "/scenarios/paper.json");
}

PickTrialResult PickOnPile(const Scenario& scenario, int index) {
  PickTrial trial(scenario);
  return trial.Run(1, index, {"paper"}).at(0);
}

// Pile 0: the first part traced (an L bracket cut by its neighbours) has no stable grasp;
// the second is picked.
TEST(PickTrialPartsTest, MaxPartsTriedCapsTheSearch) {
  Scenario scenario = Paper();
  const PickTrialResult two = PickOnPile(scenario, 0);
  ASSERT_EQ(two.parts_tried, 2) << two.detail;
  EXPECT_EQ(two.outcome, PickOutcome::kSuccess) << two.detail;
  EXPECT_EQ(two.attempts.front().result, "no_grasp");
  // The verification readings by check add up to the phase's, the executed pick's lift
  // probes among them.
  ASSERT_TRUE(two.verification.has_value() && two.points_by_phase.has_value());
  const PointsByCheck& by_check = two.verification->points;
  EXPECT_EQ(by_check.Total(), two.points_by_phase->verification);
  EXPECT_GT(by_check.heights, 0);
  EXPECT_GT(by_check.landing, 0);
  EXPECT_GT(by_check.palm, 0);
  EXPECT_GT(by_check.lift, 0);
  EXPECT_GE(by_check.contacts, 0);
  EXPECT_EQ(PickTrialResultToJson(two)["verification"]["points"]["lift"], by_check.lift);

  scenario.planner.max_parts_tried = 1;
  const PickTrialResult one = PickOnPile(scenario, 0);
  EXPECT_EQ(one.parts_tried, 1);
  EXPECT_EQ(one.attempts.size(), 1u);
  EXPECT_EQ(one.outcome, PickOutcome::kNoGrasp) << one.detail;
  EXPECT_LT(one.points, two.points);
}

// Pile 15: the five grasps measured on the first part all have a neighbour in a landing
// zone at their middle position; a triangle moved along its jaws is admitted and picks the
// part, where without sliding a second part is traced.
TEST(PickTrialPartsTest, ASlidGraspSavesTheNextTrace) {
  Scenario scenario = Paper();
  EXPECT_EQ(scenario.planner.slide_step, 0.0);  // off by default (docs/pick.md)
  scenario.planner.slide_step = 0.005;
  const PickTrialResult slid = PickOnPile(scenario, 15);
  ASSERT_TRUE(slid.verification.has_value());
  EXPECT_EQ(slid.outcome, PickOutcome::kSuccess) << slid.detail;
  EXPECT_EQ(slid.parts_tried, 1);
  EXPECT_GE(slid.verification->slid, 1);
  EXPECT_EQ(slid.verification->slid_admitted, 1);
  ASSERT_TRUE(slid.grasp.has_value());
  // The executed grasp is off its representative position, within its range.
  EXPECT_GT(std::abs(slid.grasp->delta - slid.grasp->delta_range.Mid()), 1e-4);
  EXPECT_GE(slid.grasp->delta, slid.grasp->delta_range.lo);
  EXPECT_LE(slid.grasp->delta, slid.grasp->delta_range.hi);
  const nlohmann::ordered_json j = PickTrialResultToJson(slid);
  EXPECT_EQ(j["verification"]["slid"]["admitted"], 1);

  scenario.planner.slide_step = 0.0;
  const PickTrialResult fixed = PickOnPile(scenario, 15);
  ASSERT_TRUE(fixed.verification.has_value());
  EXPECT_EQ(fixed.verification->slid, 0);
  EXPECT_EQ(fixed.verification->slid_admitted, 0);
  EXPECT_GT(fixed.parts_tried, 1);
  EXPECT_GT(fixed.points, slid.points);
}

// A search with nothing to trace is repeated elsewhere unless its origin is the floor.
TEST(PickTrialPartsTest, SearchElsewhereUnlessTheOriginIsTheFloor) {
  SensedPart part;
  part.silhouette.status = core::BreakpointStatus::kNoWorkpiece;
  part.points = 20;
  part.origin.floor_z = 0.0;
  part.origin.sigma_z = 0.001;
  part.origin.origin_z = 0.019;  // a part thinner than dz, or a wall's edge
  EXPECT_TRUE(SearchElsewhere(part));
  part.origin.origin_z = 0.002;  // within four sigma of the floor
  EXPECT_FALSE(SearchElsewhere(part));
  part.origin.origin_z = 0.019;
  part.points = 0;  // no search was made
  EXPECT_FALSE(SearchElsewhere(part));
  part.points = 20;
  part.silhouette.status = core::BreakpointStatus::kOk;
  EXPECT_FALSE(SearchElsewhere(part));
}

// Pile 520: the first search's chains make no outline; the next search picks a part.
TEST(PickTrialPartsTest, AnUnusableSearchIsRepeatedElsewhere) {
  const PickTrialResult r = PickOnPile(Paper(), 520);
  ASSERT_GE(r.attempts.size(), 2u) << r.detail;
  EXPECT_EQ(r.attempts.front().result, "no_workpiece");
  EXPECT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;
}

// Pile 20: a finger of the first grasp comes down on the angle plate's neighbour, 15 mm above
// the plate's measured top. The hand backs off and the next part is picked; with a single
// part to try (no check on the last part) the descent's abort ends the pick.
TEST(PickTrialPartsTest, AnAbortedDescentBacksOffAndTriesTheNextPart) {
  Scenario scenario = Paper();
  const PickTrialResult r = PickOnPile(scenario, 20);
  ASSERT_GE(r.attempts.size(), 2u) << r.detail;
  EXPECT_EQ(r.attempts.front().result, "backed_off");
  EXPECT_NE(r.attempts.front().detail.find("; backed off"), std::string::npos);
  EXPECT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;

  scenario.planner.max_parts_tried = 1;
  const PickTrialResult once = PickOnPile(scenario, 20);
  EXPECT_EQ(once.outcome, PickOutcome::kApproachCollision) << once.detail;
  ASSERT_TRUE(once.execution.has_value());
  EXPECT_FALSE(once.execution->backed_off);
  EXPECT_EQ(PickTrialResultToJson(once)["execution"]["backed_off"], false);
}

}  // namespace
}  // namespace binpick::sim
