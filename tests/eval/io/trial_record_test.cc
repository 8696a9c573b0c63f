#include "eval/io/trial_record.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "sim/pick/outcome.h"

namespace binpick::eval {
namespace {

TrialRecord Example() {
  TrialRecord r;
  r.seed = 18446744073709551615ULL;  // the largest seed survives JSON
  r.index = 12;
  r.trial_seed = TrialSeed(r.seed, r.index);
  r.criterion = "paper";
  r.outcome = "success";
  r.slip_mm = 0.42;
  r.slip_deg = 1.5;
  r.points = 37;
  r.sensing_time_s = 0.037;
  r.planning_time_s = 0.004;
  r.simulated_time_s = 6.25;
  r.wall_time_s = 1.75;
  r.grasp_type = "trapezoid";
  r.grasp_score = 0.8125;
  r.binpick_version = "0.1.0";
  r.mujoco_version = "2.2.2";
  r.scenario_hash = "0123456789abcdef";
  r.details = {{"slip_after_lift_mm", 0.3}};
  return r;
}

TEST(TrialRecordTest, JsonLineRoundTrips) {
  const TrialRecord r = Example();
  const std::string line = TrialRecordToJsonLine(r);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  // Keys in the documented order, starting with the trial's identity.
  EXPECT_EQ(line.rfind("{\"seed\":18446744073709551615,\"index\":12,\"trial_seed\":", 0), 0u)
      << line;
  const TrialRecord back = ParseTrialRecordLine(line, "trials.jsonl", 1);
  EXPECT_EQ(TrialRecordToJsonLine(back), line);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.slip_mm, r.slip_mm);
  EXPECT_EQ(back.details["slip_after_lift_mm"], 0.3);
}

TEST(TrialRecordTest, UnmeasuredFieldsAreNull) {
  TrialRecord r = Example();
  r.outcome = "no_grasp";
  r.slip_mm.reset();
  r.slip_deg.reset();
  r.grasp_type.clear();
  r.grasp_score.reset();
  r.details = nullptr;
  const std::string line = TrialRecordToJsonLine(r);
  const auto j = nlohmann::json::parse(line);
  EXPECT_TRUE(j["slip_mm"].is_null());
  EXPECT_TRUE(j["grasp_type"].is_null());
  EXPECT_TRUE(j["error"].is_null());
  EXPECT_FALSE(j.contains("details"));
  const TrialRecord back = ParseTrialRecordLine(line, "t.jsonl", 3);
  EXPECT_FALSE(back.slip_mm.has_value());
  EXPECT_TRUE(back.grasp_type.empty());
}

TEST(TrialRecordTest, MalformedLinesNameFileLineAndField) {
  auto message = [](const std::string& line) -> std::string {
    try {
      ParseTrialRecordLine(line, "runs/a/trials.jsonl", 7);
    } catch (const core::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("{\"seed\":1,\"ind").find("runs/a/trials.jsonl:7"), std::string::npos);
  nlohmann::json j = nlohmann::json::parse(TrialRecordToJsonLine(Example()));
  j["points"] = "many";
  EXPECT_NE(message(j.dump()).find("trials.jsonl:7: points: expected an integer, got \"many\""),
            std::string::npos)
      << message(j.dump());
  j = nlohmann::json::parse(TrialRecordToJsonLine(Example()));
  j.erase("outcome");
  EXPECT_NE(message(j.dump()).find("outcome: missing"), std::string::npos);
  j = nlohmann::json::parse(TrialRecordToJsonLine(Example()));
  j["index"] = -1;
  EXPECT_NE(message(j.dump()).find("index"), std::string::npos);
  EXPECT_NE(message("[1,2]").find("expected a JSON object"), std::string::npos);
}

TEST(TrialRecordTest, StripWallClockRemovesExactlyTheWallClockKeys) {
  const nlohmann::json j = {{"wall_time_s", 1},
                            {"points", 3},
                            {"timing", {{"threads", 2}}},
                            {"criteria", {{"a", {{"wall_time_per_trial_s", 2}, {"trials", 4}}}}}};
  EXPECT_EQ(StripWallClock(j).dump(), R"({"criteria":{"a":{"trials":4}},"points":3})");
}

TEST(TrialRecordTest, Fnv1a64KnownVectors) {
  // Published FNV-1a 64-bit test vectors (Fowler, Noll, Vo).
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(Fnv1a64Hex("foobar"), "85944171f73967e8");
}

TEST(TrialRecordTest, ScenarioHashIgnoresKeyOrderAndFormatting) {
  const auto a = nlohmann::json::parse(R"({"bin": {"height": 0.75}, "trials": {"count": 5}})");
  const auto b = nlohmann::json::parse("{\"trials\":{\"count\":5},\n \"bin\":{\"height\":0.75}}");
  EXPECT_EQ(ScenarioHash(a), ScenarioHash(b));
  const auto c = nlohmann::json::parse(R"({"bin": {"height": 0.76}, "trials": {"count": 5}})");
  EXPECT_NE(ScenarioHash(a), ScenarioHash(c));
}

TEST(TrialRecordTest, KnownOutcomesAreThePickOutcomesThenError) {
  const auto& names = KnownOutcomes();
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names.front(), "success");
  EXPECT_EQ(names[9], "physics_failure");
  EXPECT_EQ(names[10], "planner_error");
  EXPECT_EQ(names.back(), kErrorOutcome);
  // The same names, in the same order, as the pick's own outcome enum.
  for (size_t k = 0; k < sim::kAllPickOutcomes.size(); ++k) {
    EXPECT_EQ(names[k], sim::PickOutcomeName(sim::kAllPickOutcomes[k])) << k;
  }
}

}  // namespace
}  // namespace binpick::eval
