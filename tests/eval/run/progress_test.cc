#include "eval/run/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace binpick::eval {
namespace {

std::vector<TrialRecord> Trial(bool a_success, bool b_success) {
  std::vector<TrialRecord> records(2);
  records[0].criterion = "a";
  records[0].outcome = a_success ? "success" : "missed";
  records[1].criterion = "b";
  records[1].outcome = b_success ? "success" : "missed";
  return records;
}

TEST(ProgressTest, FormatShowsCountsRateTimeLeftAndRunningIntervals) {
  ProgressState s;
  s.done = 50;
  s.total = 200;
  s.run_now = 40;
  s.elapsed_s = 20.0;
  s.criteria = {"paper", "max"};
  s.trials = {50, 50};
  s.successes = {45, 0};
  // 2 trials/s, 150 left: 75 s. 45/50 = 90%, Wilson [78.6, 95.7]; 0/50: [0, 7.1].
  EXPECT_EQ(FormatProgress(s, false),
            "50/200 2.00 trials/s, 1:15 left | paper 90.0% [78.6, 95.7]; max 0.0% [0.0, 7.1]");
  EXPECT_EQ(FormatProgress(s, true).substr(0, 23), "[#####---------------] ");
  s.run_now = 0;
  EXPECT_NE(FormatProgress(s, false).find("- trials/s, - left"), std::string::npos);
  s.trials = {0, 0};
  EXPECT_NE(FormatProgress(s, false).find("paper -; max -"), std::string::npos);
}

TEST(ProgressTest, PlainLinesAtTheIntervalWhenNotATerminal) {
  double now = 0.0;
  std::FILE* out = std::tmpfile();
  ProgressReporter reporter(out, false, 30.0, 10, {"a", "b"}, [&now] { return now; });
  reporter.AddResumed(Trial(true, false));  // one trial from an earlier run
  for (int i = 0; i < 9; ++i) {
    now += 10.0;
    reporter.TrialDone(Trial(i % 3 != 0, true));
  }
  reporter.Finish();
  EXPECT_EQ(reporter.state().done, 10);
  EXPECT_EQ(reporter.state().run_now, 9);
  EXPECT_EQ(reporter.state().successes[0], 7);
  std::rewind(out);
  std::string text;
  for (int c; (c = std::fgetc(out)) != EOF;) text += static_cast<char>(c);
  std::fclose(out);
  // At t = 10 (first), 40, 70, then the final line at 90.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("10/10 0.10 trials/s, 0:00 left"), std::string::npos) << text;
}

TEST(ProgressTest, TerminalRedrawsOneLine) {
  double now = 0.0;
  std::FILE* out = std::tmpfile();
  ProgressReporter reporter(out, true, 30.0, 3, {"a", "b"}, [&now] { return now; });
  for (int i = 0; i < 3; ++i) {
    now += 1.0;
    reporter.TrialDone(Trial(true, true));
  }
  reporter.Finish();
  std::rewind(out);
  std::string text;
  for (int c; (c = std::fgetc(out)) != EOF;) text += static_cast<char>(c);
  std::fclose(out);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 4);
  EXPECT_NE(text.find("[####################] 3/3"), std::string::npos) << text;
}

TEST(ProgressTest, NullStreamIsSilent) {
  ProgressReporter reporter(nullptr, false, 1.0, 1, {"a"});
  reporter.TrialDone(Trial(true, true));
  reporter.Finish();
  EXPECT_EQ(reporter.state().done, 1);
}

}  // namespace
}  // namespace binpick::eval
