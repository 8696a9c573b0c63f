#include "sim/pick_trial.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim/scenario.h"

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

TEST(PickTrialTest, UnknownCriterionIsAnError) {
  PickTrial trial(SinglePart());
  EXPECT_ANY_THROW(trial.Run(1, 0, {"no_such_criterion"}));
}

}  // namespace
}  // namespace binpick::sim
