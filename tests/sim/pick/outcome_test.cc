#include "sim/pick/outcome.h"

#include <gtest/gtest.h>

#include <set>

namespace binpick::sim {
namespace {

TEST(PickOutcomeTest, NamesAreTheIssuesAndRoundTrip) {
  const std::set<std::string> expected = {
      "success",      "no_workpiece",      "no_grasp",   "approach_collision", "missed",
      "dropped_lift", "dropped_transport", "wrong_part", "double_pick",        "physics_failure",
      "planner_error"};
  std::set<std::string> names;
  for (PickOutcome o : kAllPickOutcomes) {
    const std::string name = PickOutcomeName(o);
    names.insert(name);
    ASSERT_TRUE(PickOutcomeFromName(name).has_value()) << name;
    EXPECT_EQ(*PickOutcomeFromName(name), o);
  }
  EXPECT_EQ(names, expected);
  EXPECT_FALSE(PickOutcomeFromName("succes").has_value());
  EXPECT_FALSE(PickOutcomeFromName("").has_value());
}

}  // namespace
}  // namespace binpick::sim
