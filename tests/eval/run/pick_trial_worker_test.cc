#include "eval/run/pick_trial_worker.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/run/merge.h"
#include "tests/eval/pick_trial_results.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

const std::string kTinyScenario = std::string(BINPICK_SOURCE_DIR) + "/tests/data/trials_tiny.json";

sim::PartInHand Pose(double mm, double deg) {
  sim::PartInHand p;
  p.slip_mm = mm;
  p.slip_deg = deg;
  return p;
}

TEST(PickTrialResultToRecordTest, ExecutedPickFillsEveryField) {
  sim::PickTrialResult result =
      MakePickResult("paper", sim::PickOutcome::kDroppedTransport, "fell off the table");
  result.pile_status = "settled";
  core::Grasp grasp;
  grasp.type = core::GraspType::kTriangle;
  grasp.score = 0.625;
  result.grasp = grasp;
  result.grasps_found = 7;
  result.grasps_skipped = 2;
  result.target_part = 3;
  sim::PickResult execution;
  execution.after_close = Pose(0.0, 0.0);
  execution.after_lift = Pose(1.5, 2.5);
  execution.after_transport = Pose(4.25, 8.5);
  execution.steps = 1234;
  execution.asleep_fraction = 0.75;
  execution.target_gripped = true;
  result.execution = execution;
  result.points = 321;
  result.sensing_time_s = 1.25;
  result.planning_time_s = 0.0625;
  result.simulated_time_s = 14.5;
  result.wall_time_s = 3.75;

  const TrialRecord r = PickTrialResultToRecord(result);
  EXPECT_EQ(r.criterion, "paper");
  EXPECT_EQ(r.outcome, "dropped_transport");
  ASSERT_TRUE(r.slip_mm && r.slip_deg);
  EXPECT_EQ(*r.slip_mm, 4.25);  // after transport, not after lift
  EXPECT_EQ(*r.slip_deg, 8.5);
  EXPECT_EQ(r.points, 321);
  EXPECT_EQ(r.sensing_time_s, 1.25);
  EXPECT_EQ(r.planning_time_s, 0.0625);
  EXPECT_EQ(r.simulated_time_s, 14.5);
  EXPECT_EQ(r.wall_time_s, 3.75);
  EXPECT_EQ(r.grasp_type, "triangle");
  ASSERT_TRUE(r.grasp_score);
  EXPECT_EQ(*r.grasp_score, 0.625);
  EXPECT_EQ(r.details.at("detail"), "fell off the table");
  EXPECT_EQ(r.details.at("grasps_skipped"), 2);
  EXPECT_EQ(r.details.at("slip_after_lift_mm"), 1.5);
  EXPECT_EQ(r.details.at("steps"), 1234);
  EXPECT_EQ(r.details.at("asleep_fraction"), 0.75);
  // No wall-clock value hides in the details (they must be byte-identical across runs).
  EXPECT_EQ(StripWallClock(r.details), r.details);
  // The line parses back.
  const TrialRecord back = ParseTrialRecordLine(TrialRecordToJsonLine(r), "line", 1);
  EXPECT_EQ(back.outcome, r.outcome);
  EXPECT_EQ(back.grasp_type, r.grasp_type);
}

TEST(PickTrialResultToRecordTest, NoExecutionMeansNullSlipAndNoGrasp) {
  sim::PickTrialResult result = MakePickResult("centroid", sim::PickOutcome::kNoWorkpiece);
  result.points = 40;
  const TrialRecord r = PickTrialResultToRecord(result);
  EXPECT_EQ(r.outcome, "no_workpiece");
  EXPECT_FALSE(r.slip_mm);
  EXPECT_FALSE(r.slip_deg);
  EXPECT_TRUE(r.grasp_type.empty());
  EXPECT_FALSE(r.grasp_score);
  EXPECT_FALSE(r.details.contains("steps"));
  // Dropped during the lift: slip after transport was never measured.
  result.outcome = sim::PickOutcome::kDroppedLift;
  sim::PickResult execution;
  execution.after_close = Pose(0.0, 0.0);
  result.execution = execution;
  const TrialRecord dropped = PickTrialResultToRecord(result);
  EXPECT_FALSE(dropped.slip_mm);
  EXPECT_TRUE(dropped.details.at("slip_after_lift_mm").is_null());
}

TEST(PickTrialResultToRecordTest, DetailsAreThePickDocumentsOwnFields) {
  sim::PickTrialResult result = MakePickResult("paper", sim::PickOutcome::kMissed, "released");
  result.pile_discarded = {"exploded"};
  sim::PartAttempt closed;
  closed.target_part = 2;
  closed.target_model = "block";
  closed.result = "released";
  closed.grip_opening = 0.031;
  closed.aperture = 0.04;
  sim::PartAttempt empty;
  empty.result = "no_grasp";
  result.attempts = {closed, empty};
  const nlohmann::ordered_json pick = sim::PickTrialResultToJson(result);
  const TrialRecord r = PickTrialResultToRecord(result);
  for (const char* key : {"detail", "pile_discarded", "target_part", "parts_tried", "attempts"}) {
    EXPECT_EQ(r.details.at(key), nlohmann::json(pick.at(key))) << key;
  }
  EXPECT_EQ(r.details.at("attempts")[0].at("grip_opening"), 0.031);
  EXPECT_TRUE(r.details.at("attempts")[1].at("aperture").is_null());
  EXPECT_EQ(r.sensing_time_s, pick.at("sensor_time_s").get<double>());
  // The record's line holds the attempts with sorted keys, as trials.jsonl always had.
  const std::string line = TrialRecordToJsonLine(r);
  EXPECT_NE(line.find("{\"aperture\":0.04,\"detail\":\"\",\"grasps_found\":0,"
                      "\"grip_opening\":0.031,\"result\":\"released\",\"target_model\":"
                      "\"block\",\"target_part\":2}"),
            std::string::npos)
      << line;
}

TEST(ScenarioFromJsonTest, ErrorsNameTheFileTheFieldAndTheValue) {
  const nlohmann::json bad = {{"bin", {{"height", -0.5}}}};
  try {
    ScenarioFromJson(bad, "cell.json");
    FAIL() << "accepted a negative bin height";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cell.json"), std::string::npos) << what;
    EXPECT_NE(what.find("bin.height"), std::string::npos) << what;
    EXPECT_NE(what.find("-0.5"), std::string::npos) << what;
  }
  EXPECT_THROW(ScenarioFromJson({{"no_such_section", 1}}, "cell.json"), core::InputError);
}

TEST(CheckCriteriaExistTest, UnknownNameIsAnInputError) {
  EXPECT_NO_THROW(CheckCriteriaExist({"paper", "centroid"}));
  EXPECT_THROW(CheckCriteriaExist({"paper", "papr"}), core::InputError);
}

TEST(MujocoVersionTest, IsTheLibraryVersion) { EXPECT_EQ(MujocoVersion(), "2.2.2"); }

// Real trials on a two-part scenario, two criteria: determinism across threads and
// shards. The suite runs 2 + 2 + 2 trials of two picks, about a second each (Release).
class PickTrialRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() /
                         ("binpick-pick-trial-worker-" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_);
  }
  // The 1-thread run the other runs are compared with; run on first use (ctest runs
  // every test in its own process).
  static const RunResult& Reference() {
    if (reference_ == nullptr) {
      reference_ =
          new RunResult(RunTrials(Options("threads1", 1), PickTrialWorkers(kTinyScenario)));
    }
    return *reference_;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    delete reference_;
    reference_ = nullptr;
  }

  static RunOptions Options(const std::string& name, int threads) {
    RunOptions o;
    o.out_dir = (*root_ / name).string();
    o.scenario_file = kTinyScenario;
    o.scenario = nlohmann::json::parse(ReadFileOrThrow(kTinyScenario));
    o.trials = 2;
    o.seed = 11;
    o.threads = threads;
    o.criteria = {"paper", "centroid"};
    o.mujoco_version = MujocoVersion();
    return o;
  }
  static std::string Stripped(const std::string& dir, const std::string& file) {
    const std::string text = ReadFileOrThrow(dir + "/" + file);
    if (file == "summary.json") return StripWallClock(nlohmann::json::parse(text)).dump(1);
    std::string out;
    size_t start = 0;
    while (start < text.size()) {
      const size_t end = text.find('\n', start);
      out += StripWallClock(nlohmann::json::parse(text.substr(start, end - start))).dump() + "\n";
      start = end + 1;
    }
    return out;
  }

  static fs::path* root_;
  static RunResult* reference_;
};
fs::path* PickTrialRunTest::root_ = nullptr;
RunResult* PickTrialRunTest::reference_ = nullptr;

TEST_F(PickTrialRunTest, PhysicalRecordsByteIdenticalAtTwoThreads) {
  const std::string dir = (*root_ / "threads1").string();
  EXPECT_TRUE(Reference().summary.at("complete").get<bool>());
  std::ifstream in(dir + "/trials.jsonl");
  std::string line;
  int n = 0;
  const std::vector<std::string>& known = KnownOutcomes();
  while (std::getline(in, line)) {
    const TrialRecord r = ParseTrialRecordLine(line, "trials.jsonl", ++n);
    EXPECT_EQ(r.seed, 11u);
    EXPECT_EQ(r.index, (n - 1) / 2);
    EXPECT_EQ(r.criterion, n % 2 == 1 ? "paper" : "centroid");
    EXPECT_NE(std::find(known.begin(), known.end(), r.outcome), known.end()) << r.outcome;
    EXPECT_NE(r.outcome, kErrorOutcome) << r.error;
    EXPECT_GT(r.points, 0);
    EXPECT_GT(r.sensing_time_s, 0.0);
    EXPECT_GE(r.simulated_time_s, r.sensing_time_s);
    EXPECT_GT(r.wall_time_s, 0.0);
    EXPECT_EQ(r.mujoco_version, "2.2.2");
    EXPECT_EQ(r.details.at("pile_status"), "settled");
    // A pick that ran has simulated steps; slip only for a part carried to the table.
    if (r.details.contains("steps")) {
      EXPECT_GT(r.details.at("steps").get<long>(), 0);
    }
    if (r.slip_mm) {
      EXPECT_TRUE(r.outcome == "success" || r.outcome == "dropped_transport" ||
                  r.outcome == "wrong_part" || r.outcome == "double_pick")
          << r.outcome;
    }
  }
  EXPECT_EQ(n, 4);
  const auto& paper = Reference().summary.at("criteria").at("paper");
  EXPECT_EQ(paper.at("trials"), 2);

  RunTrials(Options("threads2", 2), PickTrialWorkers(kTinyScenario));
  const std::string a = (*root_ / "threads1").string();
  const std::string b = (*root_ / "threads2").string();
  EXPECT_EQ(Stripped(a, "trials.jsonl"), Stripped(b, "trials.jsonl"));
  EXPECT_EQ(Stripped(a, "summary.json"), Stripped(b, "summary.json"));
  EXPECT_EQ(ReadFileOrThrow(a + "/run.json"), ReadFileOrThrow(b + "/run.json"));
}

TEST_F(PickTrialRunTest, MergedShardsEqualTheUnshardedRun) {
  Reference();
  for (int i = 0; i < 2; ++i) {
    RunOptions o = Options("shard" + std::to_string(i), 1);
    o.shard.index = i;
    o.shard.count = 2;
    RunTrials(o, PickTrialWorkers(kTinyScenario));
  }
  const std::string merged = (*root_ / "merged").string();
  MergeRuns({(*root_ / "shard1").string(), (*root_ / "shard0").string()}, merged);
  const std::string a = (*root_ / "threads1").string();
  EXPECT_EQ(Stripped(a, "trials.jsonl"), Stripped(merged, "trials.jsonl"));
  EXPECT_EQ(Stripped(a, "summary.json"), Stripped(merged, "summary.json"));
}

TEST_F(PickTrialRunTest, UnwritableOutputFailsBeforeAnyTrial) {
  // A folder below a regular file can never be created (whoever runs the test).
  const std::string file = (*root_ / "a-file").string();
  std::ofstream(file) << "x";
  std::atomic<int> workers{0};
  const TrialWorkerFactory counting = [&workers](const nlohmann::json& scenario, int thread) {
    ++workers;
    return PickTrialWorkers(kTinyScenario)(scenario, thread);
  };
  RunOptions o = Options("unused", 1);
  o.out_dir = file + "/out";
  try {
    RunTrials(o, counting);
    FAIL() << "ran into an uncreatable folder";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create output folder"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(workers.load(), 0);  // not even a scene was compiled
}

TEST_F(PickTrialRunTest, BadScenarioFailsBeforeAnyFileIsWritten) {
  RunOptions o = Options("bad-scenario", 1);
  o.scenario["bin"]["height"] = -1;
  EXPECT_THROW(RunTrials(o, PickTrialWorkers(kTinyScenario)), core::InputError);
  EXPECT_FALSE(fs::exists(o.out_dir + "/run.json"));
}

}  // namespace
}  // namespace binpick::eval
