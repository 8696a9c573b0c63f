#include "eval/run/run_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "eval/io/output_file.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("binpick-run-folder-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    info_.seed = 5;
    info_.trials = 4;
    info_.criteria = {"a", "b"};
    info_.scenario = {{"description", "test"}};
    info_.scenario_hash = ScenarioHash(info_.scenario);
    info_.binpick_version = "0.0";
    info_.mujoco_version = "2.2.2";
  }
  void TearDown() override { fs::remove_all(dir_); }

  TrialRecord Record(std::int64_t index, const std::string& criterion,
                     const std::string& outcome = "success") const {
    TrialRecord r;
    r.seed = info_.seed;
    r.index = index;
    r.trial_seed = TrialSeed(info_.seed, index);
    r.criterion = criterion;
    r.outcome = outcome;
    r.wall_time_s = 0.5;
    r.scenario_hash = info_.scenario_hash;
    return r;
  }
  std::vector<TrialRecord> Trial(std::int64_t index) const {
    return {Record(index, "a"), Record(index, "b", "missed")};
  }
  std::string Read(const std::string& path) const { return ReadFileOrThrow(path); }
  void Write(const std::string& path, const std::string& text) const {
    std::ofstream(path, std::ios::binary) << text;
  }

  std::string dir_;
  RunInfo info_;
};

TEST_F(RunFolderTest, StartAppendFinishWritesEveryFileSorted) {
  RunFolder folder(dir_);
  EXPECT_FALSE(folder.HoldsRun());
  folder.CheckWritable();
  EXPECT_FALSE(fs::exists(dir_)) << "the probe left the folder behind";
  std::vector<TrialRecord> kept;
  folder.Start(info_, &kept);
  EXPECT_TRUE(folder.HoldsRun());
  EXPECT_EQ(folder.ReadInfo().criteria, info_.criteria);
  folder.Append(Trial(2));
  folder.Append(Trial(0));
  // Appended lines are on disk, in completion order, before Finish.
  std::vector<TrialRecord> so_far = folder.ReadRecords(RunFolder::CutOff::kError);
  ASSERT_EQ(so_far.size(), 4u);
  EXPECT_EQ(so_far[0].index, 2);

  std::vector<TrialRecord> all = Trial(2);
  for (const TrialRecord& r : Trial(0)) all.push_back(r);
  const nlohmann::ordered_json summary = folder.Finish(info_, all, {{"threads", 1}});
  EXPECT_EQ(summary.at("timing").at("threads"), 1);
  const std::vector<TrialRecord> back = folder.ReadRecords(RunFolder::CutOff::kError);
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[0].index, 0);  // sorted by (index, criterion order)
  EXPECT_EQ(back[1].criterion, "b");
  EXPECT_EQ(back[3].outcome, "missed");
  const std::optional<nlohmann::json> read = folder.ReadSummary();
  ASSERT_TRUE(read);
  EXPECT_EQ(read->at("timing").at("threads"), 1);
  EXPECT_NE(Read(folder.SummaryCsvFile()).find("criteria,a,"), std::string::npos);
}

TEST_F(RunFolderTest, ResumeKeepsCompleteTrialsAndDropsACutOffLastLine) {
  {
    RunFolder folder(dir_);
    std::vector<TrialRecord> kept;
    folder.Start(info_, &kept);
    folder.Append(Trial(0));
    folder.Append(Trial(1));
  }
  // Killed while writing trial 1's second line: trial 1 is redone.
  std::string text = Read(dir_ + "/trials.jsonl");
  text.resize(text.size() - 10);
  Write(dir_ + "/trials.jsonl", text);

  RunFolder folder(dir_);
  const std::vector<TrialRecord> kept = folder.Resume(info_, true);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].index, 0);
  EXPECT_EQ(kept[1].index, 0);
  // The tolerant reader leaves the cut-off line out; the strict one refuses the file.
  EXPECT_EQ(folder.ReadRecords(RunFolder::CutOff::kDrop).size(), 3u);
  EXPECT_THROW(folder.ReadRecords(RunFolder::CutOff::kError), core::InputError);
}

TEST_F(RunFolderTest, ResumeRefusesWithoutResumeOrForAnotherRun) {
  {
    RunFolder folder(dir_);
    std::vector<TrialRecord> kept;
    folder.Start(info_, &kept);
    folder.Append(Trial(0));
  }
  RunFolder folder(dir_);
  EXPECT_THROW(folder.Resume(info_, false), core::InputError);
  RunInfo other = info_;
  other.seed = 6;
  try {
    folder.Resume(other, true);
    FAIL() << "resumed a run with another seed";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir_), std::string::npos) << e.what();
  }
  RunInfo shard = info_;
  shard.shard_count = 2;
  EXPECT_THROW(folder.Resume(shard, true), core::InputError);
}

TEST_F(RunFolderTest, ErrorsNameTheFileAndTheLine) {
  RunFolder folder(dir_);
  std::vector<TrialRecord> kept;
  folder.Start(info_, &kept);
  folder.Append(Trial(0));
  Write(folder.TrialsFile(),
        Read(folder.TrialsFile()) + "\n" + TrialRecordToJsonLine(Record(1, "a")) + "\n{\"seed\":\n");
  for (const RunFolder::CutOff cut_off : {RunFolder::CutOff::kError, RunFolder::CutOff::kDrop}) {
    try {
      folder.ReadRecords(cut_off);
      FAIL() << "accepted a malformed line";
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      // Line 5: line 3 is empty and still counts.
      EXPECT_NE(what.find(folder.TrialsFile() + ":5:"), std::string::npos) << what;
    }
  }
  // A record of another run, found when resuming, is named with its line.
  TrialRecord stranger = Record(1, "b");
  stranger.seed = 99;
  Write(folder.TrialsFile(), TrialRecordToJsonLine(Record(1, "a")) + "\n" +
                                 TrialRecordToJsonLine(stranger) + "\n");
  try {
    folder.Resume(info_, true);
    FAIL() << "resumed with a record of another run";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(folder.TrialsFile() + ":2:"), std::string::npos)
        << e.what();
  }
  // A run.json that is not one names the file.
  Write(folder.RunFile(), "[]");
  try {
    folder.ReadInfo();
    FAIL() << "accepted a run.json that is an array";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(folder.RunFile()), std::string::npos) << e.what();
  }
}

TEST_F(RunFolderTest, MissingTrialsFileIsEmptyOnlyForTheTolerantReader) {
  fs::create_directories(dir_);
  RunFolder folder(dir_);
  EXPECT_TRUE(folder.ReadRecords(RunFolder::CutOff::kDrop).empty());
  EXPECT_THROW(folder.ReadRecords(RunFolder::CutOff::kError), core::InputError);
  EXPECT_FALSE(folder.ReadSummary());
  EXPECT_THROW(folder.Append(Trial(0)), std::logic_error);
}

}  // namespace
}  // namespace binpick::eval
