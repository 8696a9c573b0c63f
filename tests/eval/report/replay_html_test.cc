#include "eval/report/replay_html.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "core/errors.h"
#include "core/file_io.h"
#include "tests/eval/pick_trial_results.h"

namespace binpick::eval {
namespace {

std::string Unbase64(const std::string& in) {
  static const std::string kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : in) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(kAlphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xFF);
    }
  }
  return out;
}

std::vector<float> Floats(const std::string& b64) {
  const std::string bytes = Unbase64(b64);
  std::vector<float> v(bytes.size() / sizeof(float));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

sim::Replay SmallReplay() {
  sim::Replay r;
  r.scene.bodies = {"part0", "gripper_hand"};
  sim::ReplayGeom g;
  g.body = 0;
  g.type = 7;
  g.mesh = 0;
  r.scene.geoms.push_back(g);
  r.scene.meshes.push_back({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}});
  r.pile.times = {0.0f, 1.0f / 30.0f};
  r.pile.poses.assign(2 * 2 * 7, 0.5f);
  r.pile.poses[3] = -1.25f;
  r.pile.phases = {{"settle", 0}};
  sim::ReplayPart part;
  part.points = {0.1f, 0.2f, 0.3f};
  part.kinds = {1};
  part.silhouette.contours.push_back({{{0.0, 0.0}, {0.01, 0.0}, {0.0, 0.01}}, true});
  r.parts.push_back(part);
  sim::ReplayTrack pick;
  pick.times = {1.0f / 30.0f};
  pick.poses.assign(2 * 7, 0.25f);
  pick.phases = {{"approach", 0}};
  r.picks["paper"] = pick;
  return r;
}

TEST(ReplayHtmlTest, JsonPacksPosesAndNamesTheOutcome) {
  sim::PickTrialResult result =
      MakePickResult("paper", sim::PickOutcome::kDroppedLift, "the gripped part was not lifted");
  const nlohmann::ordered_json j = ReplayToJson(SmallReplay(), {result}, 3, 7);
  EXPECT_EQ(j.at("format"), "binpick-replay/1");
  EXPECT_EQ(j.at("index"), 7);
  EXPECT_EQ(j.at("pile").at("frames"), 2);
  const std::vector<float> poses = Floats(j.at("pile").at("poses").get<std::string>());
  ASSERT_EQ(poses.size(), 28u);
  EXPECT_EQ(poses[3], -1.25f);
  EXPECT_EQ(poses[4], 0.5f);
  ASSERT_EQ(j.at("picks").size(), 1u);
  const auto& pick = j.at("picks")[0];
  EXPECT_EQ(pick.at("outcome"), "dropped_lift");
  EXPECT_EQ(pick.at("track").at("frames"), 1);
  EXPECT_EQ(pick.at("track").at("phases")[0][0], "approach");
  EXPECT_TRUE(pick.at("slip").is_null());
  EXPECT_EQ(Floats(j.at("parts")[0].at("points").get<std::string>()),
            (std::vector<float>{0.1f, 0.2f, 0.3f}));
}

TEST(ReplayHtmlTest, PageInlinesEverythingAndEscapesTheData) {
  sim::PickTrialResult result =
      MakePickResult("paper", sim::PickOutcome::kPhysicsFailure, "a detail with </script> inside");
  const std::string html = ReplayHtml(ReplayToJson(SmallReplay(), {result}, 3, 7));
  EXPECT_NE(html.find("id=\"replay-data\""), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  EXPECT_NE(html.find("<\\/script> inside"), std::string::npos);
  EXPECT_EQ(html.find("</script> inside"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
}

TEST(ReplayHtmlTest, MissingThreeJsIsAnErrorNamingTheFile) {
  try {
    ReplayHtml(nlohmann::ordered_json::object(), "/nonexistent/three");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/three/three.min.js"), std::string::npos)
        << e.what();
  }
}

TEST(ReplayHtmlTest, LinkOnlyWhereTheReplayExists) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("replay_link_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "snapshots" / "trial_000004");
  EXPECT_EQ(ReplayLink(dir.string(), 4, "paper"), "");
  core::WriteFileAtomically((dir / "snapshots" / "trial_000004" / kReplayFile).string(), "x");
  const std::string link = ReplayLink(dir.string(), 4, "exec:my planner");
  EXPECT_NE(link.find("href=\"snapshots/trial_000004/replay.html#criterion=exec%3Amy%20planner\""),
            std::string::npos);
  EXPECT_EQ(ReplayLink(dir.string(), 5, "paper"), "");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace binpick::eval
