#include "eval/report/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <cctype>
#include <set>
#include <string>

#include "core/errors.h"
#include "eval/io/output_file.h"
#include "eval/report/snapshots_layout.h"
#include "eval/run/run_folder.h"
#include "eval/stats/summary.h"

namespace binpick::eval {
namespace {

namespace fs = std::filesystem;

RunInfo Info(const std::vector<std::string>& overrides = {}) {
  RunInfo info;
  info.seed = 7;
  info.trials = 8;
  info.criteria = {"paper", "centroid"};
  info.overrides = overrides;
  info.scenario_file = "cell <test>.json";
  info.scenario = {
      {"description", "two parts & a <bin>"},
      {"bin", {{"inner_size", {0.3, 0.3}}, {"height", 0.3}}},
      {"workpieces", {{{"model", "hex_nut"}, {"count", 1}}, {{"model", "gear_blank"}}}}};
  info.scenario_hash = ScenarioHash(info.scenario);
  info.binpick_version = "0.1.0";
  info.mujoco_version = "2.2.2";
  return info;
}

std::vector<TrialRecord> Records(double success_share) {
  std::vector<TrialRecord> records;
  const char* failures[] = {"missed", "dropped_lift", "no_grasp"};
  for (std::int64_t i = 0; i < 8; ++i) {
    for (const char* c : {"paper", "centroid"}) {
      TrialRecord r;
      r.seed = 7;
      r.index = i;
      r.trial_seed = TrialSeed(7, i);
      r.criterion = c;
      const bool ok = static_cast<double>(i) < success_share * 8.0;
      r.outcome = ok ? "success" : failures[i % 3];
      if (ok) {
        r.slip_mm = 0.5 * static_cast<double>(i);
        r.slip_deg = 1.0 + static_cast<double>(i);
      }
      r.points = 200 + 17 * i;
      r.simulated_time_s = 20.0;
      r.wall_time_s = 1.0;
      r.grasp_type = ok ? "trapezoid" : "";
      r.details = {{"detail", "because <" + std::to_string(i) + ">"}};
      records.push_back(r);
    }
  }
  return records;
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("report_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // A run folder as binpick trials writes it.
  void WriteRun(const fs::path& dir, const RunInfo& info, double success_share) {
    RunFolder folder(dir.string());
    std::vector<TrialRecord> none;
    folder.Start(info, &none);
    folder.Finish(info, Records(success_share), {{"threads", 1}});
  }

  fs::path root_;
};

// Every src= and href= of the page that is not an anchor or a data: URI. (A plain scan:
// std::regex trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.)
std::vector<std::string> References(const std::string& html) {
  std::vector<std::string> refs;
  for (const std::string key : {"src=\"", "href=\""}) {
    for (size_t at = html.find(key); at != std::string::npos; at = html.find(key, at + 1)) {
      // Only whole attribute names: "src=" must not be the end of e.g. "data-src=".
      if (at > 0 && std::isspace(static_cast<unsigned char>(html[at - 1])) == 0) continue;
      const size_t begin = at + key.size();
      const size_t end = html.find('"', begin);
      if (end == std::string::npos) break;
      const std::string value = html.substr(begin, end - begin);
      if (value.empty() || value[0] == '#' || value.rfind("data:", 0) == 0) continue;
      refs.push_back(value);
    }
  }
  return refs;
}

TEST_F(ReportTest, RunReportReferencesOnlyFilesThatExist) {
  const fs::path dir = root_ / "run";
  WriteRun(dir, Info(), 0.5);
  // Snapshots of trial 5 (a failure) only, and not all of its views.
  const fs::path snap = dir / "snapshots" / SnapshotTrialFolder(5);
  fs::create_directories(snap);
  WriteFileAtomically((snap / "top.png").string(), "png bytes");
  WriteFileAtomically((snap / "grasps_paper.png").string(), "png bytes");

  const std::vector<std::string> written = WriteReport(dir.string());
  ASSERT_EQ(written.size(), 1u);
  const std::string html = ReadFileOrThrow((dir / "report.html").string());
  const std::vector<std::string> refs = References(html);
  std::set<std::string> unique(refs.begin(), refs.end());
  EXPECT_EQ(unique.size(), 2u);  // top.png and grasps_paper.png
  for (const std::string& ref : refs) {
    EXPECT_TRUE(fs::is_regular_file(dir / ref)) << ref;
    EXPECT_EQ(ref.find(".."), std::string::npos) << ref;
    EXPECT_NE(ref[0], '/') << "absolute path " << ref;
  }
  EXPECT_NE(html.find("snapshots/trial_000005/top.png"), std::string::npos);
  EXPECT_EQ(html.find("trial_000004/top.png"), std::string::npos);
  // What the page says: sections, figures, escaped text, no script.
  for (const char* text :
       {"id=\"scenario\"", "id=\"criteria\"", "id=\"outcomes\"", "id=\"slip\"", "id=\"points\"",
        "id=\"sweep\"", "id=\"comparisons\"", "id=\"failures\"", "<svg", "Wilson 95%",
        "dropped_lift", "two parts &amp; a &lt;bin&gt;", "because &lt;5&gt;", "McNemar"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  // The rate as summary.json has it: 4 of 8.
  EXPECT_NE(html.find("50.0%"), std::string::npos);
}

TEST_F(ReportTest, EmbeddedImagesLeaveNoFileReference) {
  const fs::path dir = root_ / "run";
  WriteRun(dir, Info(), 0.25);
  const fs::path snap = dir / "snapshots" / SnapshotTrialFolder(3);
  fs::create_directories(snap);
  WriteFileAtomically((snap / "top.png").string(), "abc");
  ReportOptions options;
  options.embed_images = true;
  const std::string html = RunReportHtml(dir.string(), options);
  EXPECT_TRUE(References(html).empty());
  EXPECT_NE(html.find("data:image/png;base64,YWJj"), std::string::npos);
}

TEST_F(ReportTest, SweepReportPlotsSuccessAgainstTheValueAndLinksPointReports) {
  const fs::path dir = root_ / "sweep";
  nlohmann::ordered_json sweep;
  sweep["points"] = nlohmann::ordered_json::array();
  const double values[] = {0.5, 1.0, 2.0};
  for (int p = 0; p < 3; ++p) {
    char value[16];
    std::snprintf(value, sizeof value, "%g", values[p]);
    const std::string assignment = std::string("sensor.noise=") + value;
    const std::string folder = "00" + std::to_string(p) + "_sensor.noise=" + value;
    WriteRun(dir / folder, Info({assignment}), 1.0 - 0.25 * p);
    const auto summary =
        nlohmann::json::parse(ReadFileOrThrow((dir / folder / "summary.json").string()));
    nlohmann::ordered_json entry;
    entry["assignments"] = {assignment};
    entry["folder"] = folder;
    entry["complete"] = true;
    nlohmann::ordered_json criteria;
    for (const char* c : {"paper", "centroid"}) {
      for (const char* key : {"trials", "successes", "success_rate", "wilson95"}) {
        criteria[c][key] = summary["criteria"][c][key];
      }
    }
    entry["criteria"] = criteria;
    sweep["points"].push_back(entry);
  }
  WriteFileAtomically((dir / "sweep.json").string(), sweep.dump(2));
  const std::vector<std::string> written = WriteReport(dir.string());
  ASSERT_EQ(written.size(), 4u);  // three points, then the sweep
  const std::string html = ReadFileOrThrow((dir / "report.html").string());
  EXPECT_NE(html.find("sensor.noise"), std::string::npos);
  EXPECT_NE(html.find("<polyline"), std::string::npos);
  const std::vector<std::string> refs = References(html);
  EXPECT_EQ(refs.size(), 3u);
  for (const std::string& ref : refs) EXPECT_TRUE(fs::is_regular_file(dir / ref)) << ref;
  // A point's own report links back to the sweep's.
  const std::string point = ReadFileOrThrow((dir / "001_sensor.noise=1" / "report.html").string());
  EXPECT_NE(point.find("href=\"../report.html\""), std::string::npos);
  for (const std::string& ref : References(point)) {
    EXPECT_TRUE(fs::exists(dir / "001_sensor.noise=1" / ref)) << ref;
  }
}

TEST_F(ReportTest, NotARunFolderIsAnError) {
  EXPECT_THROW(WriteReport((root_ / "empty").string()), core::InputError);
  const fs::path dir = root_ / "bad";
  fs::create_directories(dir);
  WriteFileAtomically((dir / "run.json").string(), "{\"seed\": ");
  EXPECT_THROW(WriteReport(dir.string()), core::InputError);
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

TEST(Base64Test, Rfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

}  // namespace
}  // namespace binpick::eval
