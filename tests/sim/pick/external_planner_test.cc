#include "sim/pick/external_planner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace binpick::sim {
namespace {

std::string Planner(const std::string& name) {
  return std::string(BINPICK_SOURCE_DIR) + "/tests/data/planners/" + name;
}

TEST(ExternalPlannerTest, RunsACommandWithItsInputAndOutput) {
  const PlannerProcessResult r = RunPlannerProcess("tr a-z A-Z; echo oops >&2", "hello\n", 10.0);
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_EQ(r.output, "HELLO\n");
  EXPECT_EQ(r.stderr_tail, "oops\n");
}

TEST(ExternalPlannerTest, ATimeoutKillsTheWholeProcessGroup) {
  const std::string pidfile = ::testing::TempDir() + "binpick_planner_pid";
  std::remove(pidfile.c_str());
  setenv("BINPICK_PLANNER_PIDFILE", pidfile.c_str(), 1);
  // A timeout that did not work would block for the planner's 600 s: ctest's timeout
  // catches that; no wall-clock bound is asserted here.
  const PlannerProcessResult r = RunPlannerProcess("sh " + Planner("hang.sh"), "{}", 0.5);
  unsetenv("BINPICK_PLANNER_PIDFILE");
  EXPECT_NE(r.error.find("timed out"), std::string::npos) << r.error;
  std::ifstream in(pidfile);
  pid_t sleeper = 0;
  ASSERT_TRUE(in >> sleeper);
  // The planner's own child (a sleep 600) is gone too. It may linger as a zombie of init
  // for a moment; SIGKILL has been sent, so poll briefly.
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    gone = kill(sleeper, 0) != 0;
    if (!gone) {
      std::ifstream stat("/proc/" + std::to_string(sleeper) + "/stat");
      std::string pid, comm, state;
      gone = !(stat >> pid >> comm >> state) || state == "Z";
    }
    if (!gone) usleep(20000);
  }
  EXPECT_TRUE(gone);
}

TEST(ExternalPlannerTest, ACrashIsAnErrorNamingTheSignal) {
  const PlannerProcessResult r = RunPlannerProcess("sh " + Planner("crash.sh"), "{}", 10.0);
  EXPECT_NE(r.error.find("signal 11"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("about to crash"), std::string::npos) << r.error;
  const PlannerProcessResult e = RunPlannerProcess("exit 3", "{}", 10.0);
  EXPECT_EQ(e.exit_status, 3);
  EXPECT_NE(e.error.find("status 3"), std::string::npos);
  const PlannerProcessResult missing = RunPlannerProcess("/no/such/planner", "{}", 10.0);
  EXPECT_NE(missing.error.find("127"), std::string::npos);
}

TEST(ExternalPlannerTest, APlannerThatIgnoresItsInputDoesNotKillUs) {
  // 4 MB on a pipe nobody reads: the writes fail with EPIPE, SIGPIPE must not end the test.
  const PlannerProcessResult r =
      RunPlannerProcess("echo '{\"grasps\": []}'", std::string(4 << 20, 'x'), 10.0);
  EXPECT_EQ(r.error, "");
  std::string error;
  EXPECT_TRUE(ParsePlannerReply(r.output, &error).empty());
  EXPECT_EQ(error, "");
}

TEST(ExternalPlannerTest, GarbageAndMalformedRepliesAreErrors) {
  const PlannerProcessResult r = RunPlannerProcess("sh " + Planner("garbage.sh"), "{}", 10.0);
  EXPECT_EQ(r.error, "");
  std::string error;
  EXPECT_TRUE(ParsePlannerReply(r.output, &error).empty());
  EXPECT_NE(error.find("not JSON"), std::string::npos) << error;
  const char* bad[] = {
      "",
      "[1, 2]",
      "{}",
      "{\"grasps\": 3}",
      "{\"grasps\": [1]}",
      "{\"grasps\": [{\"position\": [0, 0], \"approach\": [0, 0, -1], \"closing\": [1, 0, 0], "
      "\"opening\": 0.1, \"score\": 1}]}",
      "{\"grasps\": [{\"position\": [0, 0, 0], \"approach\": [0, 0, 0], \"closing\": [1, 0, 0], "
      "\"opening\": 0.1, \"score\": 1}]}",
      "{\"grasps\": [{\"position\": [0, 0, 0], \"approach\": [0, 0, -1], \"closing\": [1, 0, 0], "
      "\"opening\": -0.1, \"score\": 1}]}",
      "{\"grasps\": [{\"position\": [0, 0, 0], \"approach\": [0, 0, -1], \"closing\": [1, 0, 0], "
      "\"opening\": 0.1}]}",
      "{\"error\": \"out of memory\"}",
  };
  for (const char* reply : bad) {
    EXPECT_TRUE(ParsePlannerReply(reply, &error).empty()) << reply;
    EXPECT_FALSE(error.empty()) << reply;
  }
  ParsePlannerReply("{\"error\": \"out of memory\"}", &error);
  EXPECT_NE(error.find("out of memory"), std::string::npos);
}

TEST(ExternalPlannerTest, ParsesAGoodReply) {
  std::string error;
  const std::vector<PlannedGrasp> g = ParsePlannerReply(
      R"({"grasps": [{"position": [0.1, 0.2, 0.3], "approach": [0, 0, -2], "closing": [0, 3, 0],
          "opening": 0.05, "score": 0.7, "note": "ignored"}], "planner": "x"})",
      &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].position_W, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(g[0].approach_W, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(g[0].closing_W, Eigen::Vector3d(0, 1, 0));
  EXPECT_DOUBLE_EQ(g[0].opening, 0.05);
  EXPECT_DOUBLE_EQ(g[0].score, 0.7);
}

TEST(ExternalPlannerTest, ProtocolTwoReadsPreGraspOpeningAndInfo) {
  const std::string grasp =
      R"({"position": [0, 0, 0.1], "approach": [0, 0, -1], "closing": [1, 0, 0],
          "opening": 0.04, "score": 1, "pre_grasp_opening": 0.09})";
  std::string error;
  PlannerReplyExtras extras;
  std::vector<PlannedGrasp> g = ParsePlannerReply(
      R"({"protocol": "binpick-planner/2", "info": {"k": 1}, "grasps": [)" + grasp + "]}", &error,
      &extras);
  EXPECT_EQ(error, "");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_DOUBLE_EQ(g[0].pre_grasp_opening, 0.09);
  EXPECT_EQ(extras.protocol, kPlannerProtocol);
  EXPECT_EQ(extras.info, nlohmann::json({{"k", 1}}));
  // No protocol: v2 rules too.
  g = ParsePlannerReply(R"({"grasps": [)" + grasp + "]}", &error, &extras);
  EXPECT_DOUBLE_EQ(g.at(0).pre_grasp_opening, 0.09);
  EXPECT_TRUE(extras.info.is_null());
  // A v1 reply: pre_grasp_opening and info ignored, whatever they hold.
  g = ParsePlannerReply(R"({"protocol": "binpick-planner/1", "info": 3, "grasps": [)" + grasp +
                            "]}",
                        &error, &extras);
  EXPECT_EQ(error, "");
  EXPECT_TRUE(std::isnan(g.at(0).pre_grasp_opening));
  EXPECT_TRUE(extras.info.is_null());
  EXPECT_EQ(extras.protocol, kPlannerProtocolV1);
}

TEST(ExternalPlannerTest, ProtocolTwoErrors) {
  std::string error;
  ParsePlannerReply(R"({"protocol": "binpick-planner/3", "grasps": []})", &error);
  EXPECT_NE(error.find("protocol: expected"), std::string::npos) << error;
  ParsePlannerReply(R"({"info": "text", "grasps": []})", &error);
  EXPECT_NE(error.find("info: expected an object"), std::string::npos) << error;
  const std::string big(kMaxInfoBytes, 'x');
  ParsePlannerReply(R"({"info": {"a": ")" + big + R"("}, "grasps": []})", &error);
  EXPECT_NE(error.find("at most 4096"), std::string::npos) << error;
  // Exactly at the bound is kept.
  const std::string fits(kMaxInfoBytes - 8, 'x');  // {"a":"..."} adds 8 bytes
  PlannerReplyExtras extras;
  ParsePlannerReply(R"({"info": {"a": ")" + fits + R"("}, "grasps": []})", &error, &extras);
  EXPECT_EQ(error, "");
  EXPECT_EQ(extras.info.dump().size(), kMaxInfoBytes);
  ParsePlannerReply(R"({"grasps": [{"position": [0, 0, 0.1], "approach": [0, 0, -1],
      "closing": [1, 0, 0], "opening": 0.04, "score": 1, "pre_grasp_opening": -0.1}]})",
                    &error);
  EXPECT_NE(error.find("grasps[0].pre_grasp_opening: expected a width > 0"), std::string::npos)
      << error;
}

TEST(ExternalPlannerTest, MeasuresTheProcessCpuTime) {
  // A busy shell loop's CPU time is counted; a process sleeping 1 s uses almost none (the
  // measure is the process's CPU, not the clock; the bounds hold at any machine load).
  const PlannerProcessResult busy =
      RunPlannerProcess("i=0; while [ $i -lt 200000 ]; do i=$((i+1)); done", "", 60.0);
  EXPECT_EQ(busy.error, "");
  EXPECT_GT(busy.cpu_time_s, 0.0);
  const PlannerProcessResult idle = RunPlannerProcess("sleep 1", "", 60.0);
  EXPECT_GE(idle.cpu_time_s, 0.0);
  EXPECT_LT(idle.cpu_time_s, 0.5);
  EXPECT_GT(busy.cpu_time_s, idle.cpu_time_s);
}

TEST(ExternalPlannerTest, KeepsALongerStderrTailForTheLog) {
  const PlannerProcessResult r = RunPlannerProcess(
      "i=0; while [ $i -lt 2000 ]; do echo line$i >&2; i=$((i+1)); done", "", 60.0);
  EXPECT_EQ(r.stderr_tail.size(), 2048u);
  EXPECT_EQ(r.stderr_log.size(), kPlannerLogBytes);
  EXPECT_EQ(r.stderr_log.substr(r.stderr_log.size() - 9), "line1999\n");
}

}  // namespace
}  // namespace binpick::sim
