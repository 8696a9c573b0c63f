#include "eval/report/snapshots.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>

#include "eval/io/output_file.h"
#include "eval/stats/summary.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

TrialRecord Record(std::int64_t index, const std::string& criterion, const std::string& outcome) {
  TrialRecord r;
  r.index = index;
  r.criterion = criterion;
  r.outcome = outcome;
  return r;
}

TEST(SnapshotsTest, SelectionIsTheFirstTrialsAndTheFirstFailuresOfEachOutcome) {
  std::vector<TrialRecord> records;
  for (std::int64_t i = 0; i < 20; ++i) {
    records.push_back(
        Record(i, "A", i % 4 == 1 ? "missed" : (i % 7 == 3 ? "no_grasp" : "success")));
    records.push_back(Record(i, "B", i == 12 ? "dropped_lift" : "success"));
  }
  // missed: 1, 5, 9, ...; no_grasp: 3, 10, 17; dropped_lift: 12.
  const std::vector<std::int64_t> expected = {0, 1, 3, 5, 10, 12};
  EXPECT_EQ(SelectSnapshotTrials(records, 2, 2), expected);
  // Any order of the records (threads, shards, resumes) gives the same selection.
  std::mt19937_64 rng(5);
  for (int k = 0; k < 5; ++k) {
    std::shuffle(records.begin(), records.end(), rng);
    EXPECT_EQ(SelectSnapshotTrials(records, 2, 2), expected);
  }
  EXPECT_TRUE(SelectSnapshotTrials({}, 3, 2).empty());
  EXPECT_EQ(SelectSnapshotTrials(records, 0, 0), std::vector<std::int64_t>{});
  EXPECT_EQ(SelectSnapshotTrials(records, 100, 0).size(), 20u);
  // A shard's records: the first K of the indices it has.
  std::vector<TrialRecord> shard;
  for (std::int64_t i = 1; i < 20; i += 2) shard.push_back(Record(i, "A", "success"));
  EXPECT_EQ(SelectSnapshotTrials(shard, 2, 2), (std::vector<std::int64_t>{1, 3}));
}

TEST(SnapshotsTest, FileNames) {
  EXPECT_EQ(SnapshotTrialFolder(12), "trial_000012");
  EXPECT_EQ(SnapshotTrialFolder(1234567), "trial_1234567");
  EXPECT_EQ(SnapshotFileStem("paper"), "paper");
  EXPECT_EQ(SnapshotFileStem("max width/../x"), "max_width____x");
  EXPECT_EQ(SnapshotFileStem(""), "_");
}

class SnapshotRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("snapshots_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

std::string TinyScenarioFile() {
  return std::string(BINPICK_SOURCE_DIR) + "/tests/data/trials_tiny.json";
}

TEST_F(SnapshotRunTest, RenderedTrialHasEveryViewAndTheOutcomeOfThePlainTrial) {
  const sim::Scenario scenario = sim::LoadScenario(TinyScenarioFile());
  sim::PickTrial plain(scenario);
  const auto expected = plain.Run(1, 0, {"paper"});

  sim::PickTrial trial(scenario);
  SnapshotOptions options;
  options.width = 96;
  options.height = 72;
  TrialSnapshotter snapshotter(trial.scene().model(), trial.scene().scenario(), options);
  const std::string folder = (root_ / "t0").string();
  const auto results = RenderTrial(&trial, &snapshotter, folder, 1, 0, {"paper"});
  ASSERT_EQ(results.size(), 1u);
  // Watching does not change the trial.
  EXPECT_EQ(results[0].outcome, expected[0].outcome);
  EXPECT_EQ(results[0].points, expected[0].points);
  EXPECT_EQ(results[0].detail, expected[0].detail);
  std::vector<std::string> files = snapshotter.files();
  ASSERT_GE(files.size(), 3u);
  EXPECT_EQ(files[0], "pile.png");
  EXPECT_EQ(files[1], "top.png");
  EXPECT_NE(std::find(files.begin(), files.end(), "grasps_paper.png"), files.end());
  if (results[0].execution) {
    EXPECT_NE(std::find(files.begin(), files.end(), "closed_paper.png"), files.end());
  }
  for (const std::string& f : files) {
    const std::string bytes = ReadFileOrThrow(folder + "/" + f);
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << f;
  }
  const auto manifest = nlohmann::json::parse(ReadFileOrThrow(folder + "/snapshot.json"));
  EXPECT_EQ(manifest["outcomes"]["paper"], sim::PickOutcomeName(expected[0].outcome));
  EXPECT_EQ(manifest["files"].size(), files.size());
  // The same trial again: the same pictures.
  const std::string top = ReadFileOrThrow(folder + "/top.png");
  RenderTrial(&trial, &snapshotter, (root_ / "t0b").string(), 1, 0, {"paper"});
  EXPECT_EQ(ReadFileOrThrow((root_ / "t0b" / "top.png").string()), top);
}

}  // namespace
}  // namespace binpick::eval
