#include "eval/stats/summary.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "eval/stats/statistics.h"

namespace binpick::eval {
namespace {

RunInfo Info() {
  RunInfo info;
  info.seed = 3;
  info.trials = 10;
  info.criteria = {"A", "B"};
  info.scenario = {{"bin", {{"height", 0.7}}}};
  info.scenario_hash = ScenarioHash(info.scenario);
  info.binpick_version = "0.1.0";
  info.mujoco_version = "2.2.2";
  return info;
}

TrialRecord Record(std::int64_t index, const std::string& criterion, const std::string& outcome,
                   double slip_mm) {
  TrialRecord r;
  r.index = index;
  r.criterion = criterion;
  r.outcome = outcome;
  if (outcome == "success") {
    r.slip_mm = slip_mm;
    r.slip_deg = slip_mm / 10.0;
  }
  r.points = 10 + index;
  r.sensing_time_s = 0.001 * static_cast<double>(r.points);
  r.simulated_time_s = 5.0;
  r.wall_time_s = 0.5;
  return r;
}

// 10 paired trials: both succeed on 0-4, only A on 5-7, only B on 8, neither on 9.
std::vector<TrialRecord> Records() {
  std::vector<TrialRecord> records;
  for (std::int64_t i = 0; i < 10; ++i) {
    const bool a = i <= 7;
    const bool b = i <= 4 || i == 8;
    records.push_back(Record(i, "A", a ? "success" : "missed", static_cast<double>(i)));
    records.push_back(Record(i, "B", b ? "success" : (i == 9 ? "dropped_lift" : "no_grasp"), 1.0));
  }
  return records;
}

TEST(SummaryTest, CriterionFigures) {
  const auto s = Summarize(Info(), Records(), {{"threads", 2}});
  const auto& a = s["criteria"]["A"];
  EXPECT_EQ(a["trials"], 10);
  EXPECT_EQ(a["successes"], 8);
  EXPECT_DOUBLE_EQ(a["success_rate"].get<double>(), 0.8);
  const Interval w = WilsonInterval(8, 10);
  EXPECT_DOUBLE_EQ(a["wilson95"][0].get<double>(), w.lo);
  EXPECT_DOUBLE_EQ(a["wilson95"][1].get<double>(), w.hi);
  EXPECT_DOUBLE_EQ(a["clopper_pearson95"][1].get<double>(), ClopperPearsonInterval(8, 10).hi);
  // Every known outcome, zeros included.
  EXPECT_EQ(a["outcomes"]["success"], 8);
  EXPECT_EQ(a["outcomes"]["missed"], 2);
  EXPECT_EQ(a["outcomes"]["physics_failure"], 0);
  EXPECT_EQ(a["outcomes"].size(), KnownOutcomes().size());
  // Slip over the 8 successes (0..7 mm): type-7 quantiles.
  EXPECT_EQ(a["slip_mm"]["n"], 8);
  EXPECT_DOUBLE_EQ(a["slip_mm"]["median"].get<double>(), 3.5);
  EXPECT_DOUBLE_EQ(a["slip_mm"]["p95"].get<double>(), 6.65);
  EXPECT_DOUBLE_EQ(a["slip_mm"]["max"].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(a["slip_deg"]["max"].get<double>(), 0.7);
  // Points 10..19 over all trials.
  EXPECT_DOUBLE_EQ(a["measurements_per_pick"]["median"].get<double>(), 14.5);
  EXPECT_FALSE(a.contains("measurements_by_phase"));  // no record has points_by_phase
  EXPECT_NEAR(a["sensing_time_s"].get<double>(), 0.0145, 1e-12);
  // 8 successes in 50 simulated seconds.
  EXPECT_DOUBLE_EQ(a["picks_per_hour"].get<double>(), 3600.0 * 8 / 50);
  EXPECT_DOUBLE_EQ(a["wall_time_per_trial_s"].get<double>(), 0.5);
  EXPECT_EQ(s["criteria"]["B"]["outcomes"]["no_grasp"], 3);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["timing"]["threads"], 2);
}

TEST(SummaryTest, PairedComparison) {
  const auto s = Summarize(Info(), Records(), nullptr);
  ASSERT_EQ(s["comparisons"].size(), 1u);
  const auto& c = s["comparisons"][0];
  EXPECT_EQ(c["a"], "A");
  EXPECT_EQ(c["b"], "B");
  EXPECT_EQ(c["both_success"], 5);
  EXPECT_EQ(c["only_a"], 3);
  EXPECT_EQ(c["only_b"], 1);
  EXPECT_EQ(c["both_fail"], 1);
  // binom.test(1, 4): 2 * 5/16.
  EXPECT_DOUBLE_EQ(c["mcnemar_exact_p"].get<double>(), 0.625);
  const PairedDifference d = NewcombePairedDifference({5, 3, 1, 1});
  EXPECT_DOUBLE_EQ(c["difference"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(c["difference95"][0].get<double>(), d.interval.lo);
  EXPECT_DOUBLE_EQ(c["difference95"][1].get<double>(), d.interval.hi);
}

TEST(SummaryTest, SameRecordsInAnyOrderGiveTheSameSummary) {
  auto records = Records();
  const std::string forward = Summarize(Info(), records, nullptr).dump();
  std::reverse(records.begin(), records.end());
  EXPECT_EQ(Summarize(Info(), records, nullptr).dump(), forward);
}

TEST(SummaryTest, IncompleteRunIsMarked) {
  auto records = Records();
  records.resize(8);  // trials 0-3
  const auto s = Summarize(Info(), records, nullptr);
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_EQ(s["trials_completed"], 4);
  EXPECT_EQ(s["trials_in_shard"], 10);
}

TEST(SummaryTest, ShardCounts) {
  RunInfo info = Info();
  info.trials = 10;
  info.shard_count = 3;
  info.shard_index = 0;
  EXPECT_EQ(info.TrialsInShard(), 4);  // 0 3 6 9
  info.shard_index = 2;
  EXPECT_EQ(info.TrialsInShard(), 3);  // 2 5 8
  EXPECT_TRUE(info.InShard(8));
  EXPECT_FALSE(info.InShard(9));
  info.trials = 1;
  EXPECT_EQ(info.TrialsInShard(), 0);
}

TEST(SummaryTest, CsvHoldsEveryNumber) {
  const auto s = Summarize(Info(), Records(), {{"wall_time_s", 1.5}});
  const std::string csv = SummaryToCsv(s);
  EXPECT_EQ(csv.rfind("section,criterion,other,statistic,value\n", 0), 0u);
  EXPECT_NE(csv.find("criteria,A,,successes,8\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("criteria,A,,wilson95.lo," + s["criteria"]["A"]["wilson95"][0].dump() + "\n"),
            std::string::npos);
  EXPECT_NE(csv.find("criteria,B,,outcomes.no_grasp,3\n"), std::string::npos);
  EXPECT_NE(csv.find("comparisons,A,B,mcnemar_exact_p,0.625\n"), std::string::npos);
  EXPECT_NE(csv.find("run,,,criteria,A;B\n"), std::string::npos);
  EXPECT_NE(csv.find("timing,,,wall_time_s,1.5\n"), std::string::npos);
  EXPECT_NE(
      csv.find("criteria,A,,slip_mm.p95," + s["criteria"]["A"]["slip_mm"]["p95"].dump() + "\n"),
      std::string::npos);
}

TEST(SummaryTest, TableNamesCriteriaAndComparison) {
  const std::string table = FormatSummaryTable(Summarize(Info(), Records(), nullptr));
  EXPECT_NE(table.find("A "), std::string::npos) << table;
  EXPECT_NE(table.find("80.0"), std::string::npos) << table;
  EXPECT_NE(table.find("missed 2"), std::string::npos) << table;
  EXPECT_NE(table.find("A - B: 20.0 points"), std::string::npos) << table;
  EXPECT_NE(table.find("p = 0.6250"), std::string::npos) << table;
}

TEST(SummaryTest, RunInfoRoundTripsAndMismatchesAreNamed) {
  RunInfo info = Info();
  info.overrides = {"sensor.noise_mm=3"};
  const RunInfo back = ParseRunInfo(RunInfoToJson(info).dump(), "run.json");
  EXPECT_EQ(DescribeRunMismatch(info, back), "");
  EXPECT_EQ(back.scenario, info.scenario);
  RunInfo other = info;
  other.criteria = {"A", "C"};
  EXPECT_EQ(DescribeRunMismatch(info, other), "criteria A,B vs A,C");
  other = info;
  other.shard_index = 1;
  other.shard_count = 2;
  other.scenario_file = "elsewhere.json";
  EXPECT_EQ(DescribeRunMismatch(info, other), "");  // shards of one run
  EXPECT_THROW(ParseRunInfo("{}", "run.json"), core::InputError);
  EXPECT_THROW(ParseRunInfo("{", "run.json"), core::InputError);
}

// measurements_by_phase: the median of each phase over the records, when all have one.
TEST(SummaryTest, MeasurementsByPhase) {
  std::vector<TrialRecord> records;
  for (std::int64_t i = 0; i < 4; ++i) {
    TrialRecord r = Record(i, "A", "success", 1.0);
    r.details["points_by_phase"] = {
        {"origin", 20}, {"march", 10 * i}, {"following", 100 + i}, {"verification", 0}};
    records.push_back(r);
  }
  const auto phases = Summarize(Info(), records, nullptr)["criteria"]["A"]["measurements_by_phase"];
  EXPECT_DOUBLE_EQ(phases["origin"]["median"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(phases["march"]["median"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(phases["following"]["median"].get<double>(), 101.5);
  EXPECT_EQ(phases["verification"]["n"], 4);
  records.push_back(Record(4, "A", "success", 1.0));  // a record without phases
  EXPECT_FALSE(
      Summarize(Info(), records, nullptr)["criteria"]["A"].contains("measurements_by_phase"));
}

}  // namespace
}  // namespace binpick::eval
