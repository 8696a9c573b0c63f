// Over 500 lines: the trial runner's cases share this file's scenario and run-folder fixtures.
#include "eval/run/trial_runner.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "core/errors.h"
#include "eval/run/merge.h"
#include "eval/io/output_file.h"
#include "tests/eval/run/fake_trial.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;
using testing::FakeTrialOptions;
using testing::FakeTrials;

FakeTrialOptions NoSleep() {
  FakeTrialOptions options;
  options.sleep = false;
  return options;
}

class TrialRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("binpick-trial-runner-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string Dir(const std::string& name) const { return (root_ / name).string(); }

  RunOptions Options(const std::string& name, int threads = 1) const {
    RunOptions o;
    o.out_dir = Dir(name);
    o.scenario_file = "scenarios/fake.json";
    o.scenario = {{"description", "fake"}, {"fake", {{"p", 0.75}}}};
    o.trials = 40;
    o.seed = 7;
    o.threads = threads;
    o.criteria = {"good", "bad", "middle"};
    o.mujoco_version = "2.2.2";
    return o;
  }

  fs::path root_;
};

// trials.jsonl with every wall-clock key removed, one canonical dump per line.
std::vector<std::string> StrippedLines(const std::string& dir) {
  std::ifstream in(dir + "/trials.jsonl");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(StripWallClock(nlohmann::json::parse(line)).dump());
  }
  return lines;
}

std::string StrippedSummary(const std::string& dir) {
  return StripWallClock(nlohmann::json::parse(ReadFileOrThrow(dir + "/summary.json"))).dump();
}

// summary.csv without the wall-clock rows.
std::string StrippedCsv(const std::string& dir) {
  std::ifstream in(dir + "/summary.csv");
  std::string kept;
  for (std::string line; std::getline(in, line);) {
    bool wall = line.rfind("timing,", 0) == 0;
    for (const std::string& key : WallClockKeys()) {
      if (line.find("," + key + ",") != std::string::npos ||
          line.find("," + key + ".") != std::string::npos) {
        wall = true;
      }
    }
    if (!wall) kept += line + "\n";
  }
  return kept;
}

// Everything but wall-clock keys: the bytes of each line minus those keys.
void ExpectSameResults(const std::string& a, const std::string& b) {
  EXPECT_EQ(StrippedLines(a), StrippedLines(b));
  EXPECT_EQ(StrippedSummary(a), StrippedSummary(b));
  EXPECT_EQ(StrippedCsv(a), StrippedCsv(b));
}

TEST_F(TrialRunnerTest, WritesEveryFileWithOneLinePerTrialAndCriterion) {
  const RunResult result = RunTrials(Options("run"), FakeTrials());
  EXPECT_EQ(result.trials_run, 40);
  EXPECT_FALSE(result.stopped);
  const auto lines = StrippedLines(Dir("run"));
  ASSERT_EQ(lines.size(), 120u);
  // Sorted by index, then criterion order; each line carries the run's identity.
  const auto first = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(first["index"], 0);
  EXPECT_EQ(first["criterion"], "good");
  EXPECT_EQ(first["seed"], 7);
  EXPECT_EQ(first["trial_seed"], TrialSeed(7, 0));
  EXPECT_EQ(first["mujoco_version"], "2.2.2");
  EXPECT_EQ(first["scenario_hash"], ScenarioHash(Options("run").scenario));
  EXPECT_EQ(nlohmann::json::parse(lines[2])["criterion"], "middle");
  EXPECT_EQ(nlohmann::json::parse(lines[119])["index"], 39);
  const auto summary = nlohmann::json::parse(ReadFileOrThrow(Dir("run") + "/summary.json"));
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["criteria"]["good"]["trials"], 40);
  EXPECT_EQ(summary["comparisons"].size(), 3u);
  EXPECT_TRUE(fs::exists(Dir("run") + "/summary.csv"));
  EXPECT_TRUE(fs::exists(Dir("run") + "/run.json"));
  // The fake's "good" beats its "bad" on this seed: the statistics see the difference.
  EXPECT_GT(summary["criteria"]["good"]["successes"].get<int>(),
            summary["criteria"]["bad"]["successes"].get<int>());
}

TEST_F(TrialRunnerTest, ResultsAreIdenticalAcrossThreadCounts) {
  RunTrials(Options("one", 1), FakeTrials());
  RunTrials(Options("two", 2), FakeTrials());
  RunTrials(Options("three", 3), FakeTrials());
  ExpectSameResults(Dir("one"), Dir("two"));
  ExpectSameResults(Dir("one"), Dir("three"));
  EXPECT_EQ(ReadFileOrThrow(Dir("one") + "/run.json"), ReadFileOrThrow(Dir("two") + "/run.json"));
  // The thread count itself is a wall-clock fact.
  const auto two = nlohmann::json::parse(ReadFileOrThrow(Dir("two") + "/summary.json"));
  EXPECT_EQ(two["timing"]["threads"], 2);
}

TEST_F(TrialRunnerTest, TrialRandomnessDependsOnSeedAndIndexAlone) {
  EXPECT_EQ(TrialSeed(7, 3), TrialSeed(7, 3));
  EXPECT_NE(TrialSeed(7, 3), TrialSeed(7, 4));
  EXPECT_NE(TrialSeed(7, 3), TrialSeed(8, 3));
  // Reference values of SplitMix64 seeded with 0 (its published first outputs).
  EXPECT_EQ(TrialSeed(0, 0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(TrialSeed(0, 1), 0x6e789e6aa1b965f4ULL);
  // A shorter run is a prefix of a longer one.
  RunOptions shorter = Options("short");
  shorter.trials = 10;
  RunTrials(shorter, FakeTrials());
  RunTrials(Options("long"), FakeTrials());
  const auto a = StrippedLines(Dir("short"));
  const auto b = StrippedLines(Dir("long"));
  ASSERT_EQ(a.size(), 30u);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
}

TEST_F(TrialRunnerTest, ShardsMergedEqualTheUnshardedRun) {
  RunTrials(Options("whole", 2), FakeTrials());
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    RunOptions o = Options("shard" + std::to_string(i), 2);
    o.shard = {i, 3};
    const RunResult r = RunTrials(o, FakeTrials());
    EXPECT_EQ(r.trials_run, i == 0 ? 14 : 13);
    shards.push_back(o.out_dir);
  }
  // Shard 1/3 holds indices 1, 4, 7, ...
  EXPECT_EQ(nlohmann::json::parse(StrippedLines(shards[1])[0])["index"], 1);
  EXPECT_EQ(nlohmann::json::parse(StrippedLines(shards[1])[3])["index"], 4);
  MergeRuns({shards[2], shards[0], shards[1]}, Dir("merged"));
  ExpectSameResults(Dir("whole"), Dir("merged"));
  EXPECT_EQ(ReadFileOrThrow(Dir("whole") + "/run.json"),
            ReadFileOrThrow(Dir("merged") + "/run.json"));
}

TEST_F(TrialRunnerTest, MergeRefusesIncompleteOrMismatchedShards) {
  std::vector<std::string> shards;
  for (int i = 0; i < 2; ++i) {
    RunOptions o = Options("shard" + std::to_string(i));
    o.shard = {i, 2};
    RunTrials(o, FakeTrials(NoSleep()));
    shards.push_back(o.out_dir);
  }
  EXPECT_THROW(MergeRuns({shards[0]}, Dir("m1")), core::InputError);
  EXPECT_THROW(MergeRuns({shards[0], shards[0]}, Dir("m2")), core::InputError);
  RunOptions other = Options("other");
  other.seed = 8;
  other.shard = {1, 2};
  RunTrials(other, FakeTrials(NoSleep()));
  try {
    MergeRuns({shards[0], other.out_dir}, Dir("m3"));
    ADD_FAILURE() << "merged runs of different seeds";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seed 7 vs 8"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(Dir("m1")));
  EXPECT_FALSE(fs::exists(Dir("m3")));
  // A cut-off line in a shard: finish it first.
  std::ofstream(shards[1] + "/trials.jsonl", std::ios::app) << "{\"seed\":7,\"ind";
  EXPECT_THROW(MergeRuns({shards[0], shards[1]}, Dir("m4")), core::InputError);
}

// Simulates kill -9: a run stopped part-way, its last line cut in the middle, no summary.
TEST_F(TrialRunnerTest, ResumeAfterAKillGivesTheSameSummary) {
  RunTrials(Options("whole"), FakeTrials());

  std::atomic<bool> stop{false};
  RunOptions killed = Options("killed", 2);
  killed.stop = &stop;
  FakeTrialOptions fake;
  fake.hook = [&stop](std::int64_t index) {
    if (index >= 17) stop.store(true);
  };
  const RunResult partial = RunTrials(killed, FakeTrials(fake));
  EXPECT_TRUE(partial.stopped);
  EXPECT_LT(partial.trials_run, 40);
  // Cut the file inside its last line and drop what a killed run would not have written.
  const std::string path = killed.out_dir + "/trials.jsonl";
  const std::string text = ReadFileOrThrow(path);
  const size_t last_line = text.rfind('\n', text.size() - 2) + 1;
  const std::string torn = text.substr(0, last_line + (text.size() - last_line) / 2);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << torn;
  fs::remove(killed.out_dir + "/summary.json");
  fs::remove(killed.out_dir + "/summary.csv");

  RunOptions resumed = Options("killed", 2);
  resumed.resume = true;
  const RunResult rest = RunTrials(resumed, FakeTrials());
  // The trial whose line was cut is redone with the ones never started.
  EXPECT_EQ(rest.trials_resumed, partial.trials_run - 1);
  EXPECT_EQ(rest.trials_run + rest.trials_resumed, 40);
  EXPECT_FALSE(rest.stopped);
  ExpectSameResults(Dir("whole"), killed.out_dir);

  // Resuming a finished run runs nothing and changes nothing.
  const RunResult again = RunTrials(resumed, FakeTrials());
  EXPECT_EQ(again.trials_run, 0);
  ExpectSameResults(Dir("whole"), killed.out_dir);
}

// The real thing: a child process running trials is killed with SIGKILL part-way
// (possibly mid-line), then the run is resumed.
TEST_F(TrialRunnerTest, KillNineThenResumeGivesTheSameSummary) {
  RunTrials(Options("whole"), FakeTrials(NoSleep()));
  const RunOptions victim = Options("victim", 2);
  const std::string path = victim.out_dir + "/trials.jsonl";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    FakeTrialOptions slow;  // 20 ms a trial: the kill lands mid-run
    slow.hook = [](std::int64_t) { std::this_thread::sleep_for(std::chrono::milliseconds(20)); };
    try {
      RunTrials(victim, FakeTrials(slow));
    } catch (...) {
    }
    ::_exit(0);
  }
  // Wait for a few trials' lines, then kill without warning.
  for (int k = 0; k < 2000; ++k) {
    std::error_code ec;
    if (fs::exists(path, ec) && fs::file_size(path, ec) > 3000) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before the kill";
  EXPECT_FALSE(fs::exists(victim.out_dir + "/summary.json"));

  RunOptions resumed = victim;
  resumed.resume = true;
  const RunResult rest = RunTrials(resumed, FakeTrials(NoSleep()));
  EXPECT_GT(rest.trials_resumed, 0);
  EXPECT_GT(rest.trials_run, 0);
  EXPECT_EQ(rest.trials_resumed + rest.trials_run, 40);
  ExpectSameResults(Dir("whole"), victim.out_dir);
}

TEST_F(TrialRunnerTest, ResumeRefusesADifferentRun) {
  RunTrials(Options("run"), FakeTrials(NoSleep()));
  RunOptions o = Options("run");
  // Without --resume an existing run is never overwritten.
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  o.resume = true;
  o.seed = 8;
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  o.seed = 7;
  o.scenario["fake"]["p"] = 0.5;
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  o = Options("run");
  o.resume = true;
  o.shard = {1, 2};
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
}

TEST_F(TrialRunnerTest, ResumeOfAnEmptyFolderStartsAfresh) {
  RunOptions o = Options("fresh");
  o.resume = true;
  EXPECT_EQ(RunTrials(o, FakeTrials(NoSleep())).trials_run, 40);
}

TEST_F(TrialRunnerTest, AThrowingTrialIsRecordedAndTheRunGoesOn) {
  FakeTrialOptions fake;
  fake.throw_at_index = 5;
  const RunResult result = RunTrials(Options("run", 2), FakeTrials(fake));
  EXPECT_EQ(result.trials_run, 40);
  int errors = 0;
  for (const std::string& line : StrippedLines(Dir("run"))) {
    const auto j = nlohmann::json::parse(line);
    if (j["index"] == 5) {
      EXPECT_EQ(j["outcome"], kErrorOutcome);
      EXPECT_EQ(j["error"], "fake trial 5 blew up");
      ++errors;
    } else {
      EXPECT_TRUE(j["error"].is_null());
    }
  }
  EXPECT_EQ(errors, 3);
  // Counted as a failure of every criterion.
  const auto summary = nlohmann::json::parse(ReadFileOrThrow(Dir("run") + "/summary.json"));
  EXPECT_EQ(summary["criteria"]["good"]["outcomes"]["error"], 1);
  EXPECT_EQ(summary["criteria"]["good"]["trials"], 40);
}

TEST_F(TrialRunnerTest, AMalformedTrialResultIsAnErrorRecord) {
  const auto wrong = StatelessTrials([](const TrialContext&) {
    return std::vector<TrialRecord>(1);  // one record for three criteria
  });
  RunOptions o = Options("run");
  o.trials = 2;
  RunTrials(o, wrong);
  const auto j = nlohmann::json::parse(StrippedLines(Dir("run"))[0]);
  EXPECT_EQ(j["outcome"], kErrorOutcome);
  EXPECT_NE(j["error"].get<std::string>().find("1 records for 3 criteria"), std::string::npos);
}

TEST_F(TrialRunnerTest, AnUnwritableOutputFolderFailsBeforeAnyTrial) {
  std::atomic<int> calls{0};
  FakeTrialOptions fake;
  fake.calls = &calls;
  // A path through a file, an existing file, a read-only file system (even for root).
  std::ofstream(Dir("file")) << "x";
  for (const std::string& out :
       {Dir("file") + "/out", Dir("file"), std::string("/proc/binpick-trials-test")}) {
    RunOptions o = Options("unused");
    o.out_dir = out;
    try {
      RunTrials(o, FakeTrials(fake));
      ADD_FAILURE() << out;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
    }
  }
  // Permission bits (not for root, whom they do not stop).
  if (::geteuid() != 0) {
    fs::create_directories(Dir("locked"));
    ::chmod(Dir("locked").c_str(), 0555);
    RunOptions o = Options("locked");
    EXPECT_THROW(RunTrials(o, FakeTrials(fake)), core::InputError);
    ::chmod(Dir("locked").c_str(), 0755);
  }
  EXPECT_EQ(calls.load(), 0);
}

TEST_F(TrialRunnerTest, ABadScenarioFailsWithoutOutput) {
  const TrialWorkerFactory rejecting = [](const nlohmann::json&,
                                          int) -> std::unique_ptr<TrialWorker> {
    throw core::InputError("scenario.json: bin.height: expected a positive number, got -1");
  };
  EXPECT_THROW(RunTrials(Options("run"), rejecting), core::InputError);
  EXPECT_FALSE(fs::exists(Dir("run")));
}

TEST_F(TrialRunnerTest, BadOptionsAreInputErrors) {
  RunOptions o = Options("run");
  o.threads = 0;
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  o = Options("run");
  o.criteria = {};
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  o = Options("run");
  o.criteria = {"a", "a"};
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  o = Options("run");
  o.trials = -1;
  EXPECT_THROW(RunTrials(o, FakeTrials()), core::InputError);
  EXPECT_FALSE(fs::exists(Dir("run")));
}

TEST_F(TrialRunnerTest, ZeroTrialsGiveNullRates) {
  RunOptions o = Options("run");
  o.trials = 0;
  const RunResult result = RunTrials(o, FakeTrials());
  const auto& good = result.summary["criteria"]["good"];
  EXPECT_EQ(good["trials"], 0);
  EXPECT_TRUE(good["success_rate"].is_null());
  EXPECT_TRUE(good["wilson95"].is_null());
  EXPECT_TRUE(good["slip_mm"]["median"].is_null());
  EXPECT_TRUE(result.summary["comparisons"][0]["difference95"].is_null());
  EXPECT_EQ(result.summary["comparisons"][0]["mcnemar_exact_p"], 1.0);
}

TEST_F(TrialRunnerTest, SigtermStopsCleanlyAndResumeCompletes) {
  RunTrials(Options("whole"), FakeTrials(NoSleep()));
  RunResult partial;
  {
    StopOnSignals signals;
    RunOptions o = Options("signalled", 2);
    o.stop = signals.flag();
    FakeTrialOptions fake;
    fake.hook = [](std::int64_t index) {
      if (index == 10) std::raise(SIGTERM);
    };
    partial = RunTrials(o, FakeTrials(fake));
    EXPECT_EQ(signals.signal(), SIGTERM);
  }
  EXPECT_TRUE(partial.stopped);
  const auto summary = nlohmann::json::parse(ReadFileOrThrow(Dir("signalled") + "/summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["trials_completed"].get<std::int64_t>(), partial.trials_run);
  EXPECT_EQ(StrippedLines(Dir("signalled")).size(), static_cast<size_t>(3 * partial.trials_run));
  RunOptions o = Options("signalled", 2);
  o.resume = true;
  RunTrials(o, FakeTrials(NoSleep()));
  ExpectSameResults(Dir("whole"), Dir("signalled"));
}

TEST_F(TrialRunnerTest, ProgressLinesWhenNotATerminal) {
  const std::string path = Dir("progress.txt");
  std::FILE* file = std::fopen(path.c_str(), "w");
  RunOptions o = Options("run");
  o.progress = file;
  o.progress_line_interval_s = 1e9;  // only the first and the final line
  RunTrials(o, FakeTrials(NoSleep()));
  std::fclose(file);
  const std::string text = ReadFileOrThrow(path);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
  EXPECT_NE(text.find("40/40"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST(TrialOptionsTest, ParseShard) {
  EXPECT_EQ(ParseShard("0/1").count, 1);
  EXPECT_EQ(ParseShard("3/8").index, 3);
  EXPECT_EQ(ParseShard("3/8").count, 8);
  for (const char* bad : {"", "1", "1/", "/2", "2/2", "-1/2", "1/0", "a/b", "1/2x", "1.5/2"}) {
    EXPECT_THROW(ParseShard(bad), core::InputError) << bad;
  }
}

TEST(TrialOptionsTest, ParseCriteriaList) {
  EXPECT_EQ(ParseCriteriaList("paper"), std::vector<std::string>{"paper"});
  EXPECT_EQ(ParseCriteriaList("a,b,c"), (std::vector<std::string>{"a", "b", "c"}));
  for (const char* bad : {"", "a,", ",a", "a,,b", "a,a"}) {
    EXPECT_THROW(ParseCriteriaList(bad), core::InputError) << bad;
  }
}

TEST(TrialOptionsTest, ParseSetOption) {
  const SetOption noise = ParseSetOption("sensor.noise_mm=0.3,1,3,5,10");
  EXPECT_EQ(noise.path, "sensor.noise_mm");
  ASSERT_EQ(noise.values.size(), 5u);
  EXPECT_EQ(noise.values[0], 0.3);
  EXPECT_EQ(noise.values[4], 10);
  const SetOption mixed = ParseSetOption(R"(drop.height=[0.1,0.5],[0.2,0.4])");
  ASSERT_EQ(mixed.values.size(), 2u);
  EXPECT_EQ(mixed.values[1], nlohmann::json::parse("[0.2,0.4]"));
  const SetOption words = ParseSetOption(R"(physics.cone=elliptic,"a,b",true)");
  ASSERT_EQ(words.values.size(), 3u);
  EXPECT_EQ(words.values[0], "elliptic");  // not JSON: a string
  EXPECT_EQ(words.values[1], "a,b");
  EXPECT_EQ(words.values[2], true);
  for (const char* bad : {"", "x", "=1", "x=", "x=1,,2", "x=[1,2"}) {
    EXPECT_THROW(ParseSetOption(bad), core::InputError) << bad;
  }
}

TEST(TrialOptionsTest, ApplySetValue) {
  nlohmann::json s = {{"workpieces", {{{"count", 3}}, {{"count", 4}}}}, {"bin", {{"height", 0.7}}}};
  ApplySetValue(s, "workpieces[1].count", 9);
  EXPECT_EQ(s["workpieces"][1]["count"], 9);
  ApplySetValue(s, "sensor.noise_mm", 3.0);  // missing keys are created
  EXPECT_EQ(s["sensor"]["noise_mm"], 3.0);
  EXPECT_THROW(ApplySetValue(s, "workpieces[2].count", 1), core::InputError);
  EXPECT_THROW(ApplySetValue(s, "bin.height.x", 1), core::InputError);
  EXPECT_THROW(ApplySetValue(s, "bin[0]", 1), core::InputError);
  EXPECT_THROW(ApplySetValue(s, "", 1), core::InputError);
  EXPECT_THROW(ApplySetValue(s, "a..b", 1), core::InputError);
}

TEST(TrialOptionsTest, SweepPointsAreTheCartesianProduct) {
  const nlohmann::json base = {{"a", 1}};
  const auto single = SweepPoints(base, {ParseSetOption("a=2"), ParseSetOption("b.c=x")});
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].folder, "");
  EXPECT_EQ(single[0].scenario["a"], 2);
  EXPECT_EQ(single[0].assignments, (std::vector<std::string>{"a=2", "b.c=\"x\""}));
  const auto grid = SweepPoints(base, {ParseSetOption("a=1,2"), ParseSetOption("b=[3,4],5,6")});
  ASSERT_EQ(grid.size(), 6u);
  EXPECT_EQ(grid[0].folder, "000_a=1_b=_3_4_");
  EXPECT_EQ(grid[5].folder, "005_a=2_b=6");
  EXPECT_EQ(grid[4].scenario["a"], 2);
  EXPECT_EQ(grid[4].scenario["b"], 5);
}

TEST_F(TrialRunnerTest, SweepRunsEveryPointIntoItsFolder) {
  RunOptions o = Options("sweep");
  o.criteria = {"middle"};
  const auto points = SweepPoints(o.scenario, {ParseSetOption("fake.p=0.2,0.95")});
  const auto results = RunSweep(o, points, FakeTrials(NoSleep()));
  ASSERT_EQ(results.size(), 2u);
  const auto sweep = nlohmann::json::parse(ReadFileOrThrow(Dir("sweep") + "/sweep.json"));
  ASSERT_EQ(sweep["points"].size(), 2u);
  EXPECT_EQ(sweep["points"][0]["folder"], "000_fake.p=0.2");
  const double low = sweep["points"][0]["criteria"]["middle"]["success_rate"];
  const double high = sweep["points"][1]["criteria"]["middle"]["success_rate"];
  EXPECT_LT(low, high);
  const RunInfo info =
      ParseRunInfo(ReadFileOrThrow(Dir("sweep") + "/001_fake.p=0.95/run.json"), "run.json");
  EXPECT_EQ(info.overrides, std::vector<std::string>{"fake.p=0.95"});
  EXPECT_EQ(info.scenario["fake"]["p"], 0.95);
}

}  // namespace
}  // namespace binpick::eval
