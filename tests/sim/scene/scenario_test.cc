#include "sim/scene/scenario.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/errors.h"

namespace binpick::sim {
namespace {

using nlohmann::json;

const std::string kSource = BINPICK_SOURCE_DIR;

// Expects ParseScenario(j) to throw an InputError whose message contains every piece.
void ExpectError(const json& j, const std::vector<std::string>& pieces) {
  try {
    ParseScenario(j, "test.json");
    ADD_FAILURE() << "expected an InputError for " << j.dump();
  } catch (const core::InputError& e) {
    const std::string message = e.what();
    for (const std::string& p : pieces) {
      EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
    }
  }
}

TEST(ScenarioTest, PaperScenarioLoads) {
  const Scenario sc = LoadScenario(kSource + "/scenarios/paper.json");
  EXPECT_DOUBLE_EQ(sc.bin.inner_size[0], 0.75);
  EXPECT_DOUBLE_EQ(sc.bin.height, 0.75);
  EXPECT_GE(sc.PartCount(), 18);
  EXPECT_LE(sc.PartCount(), 22);
  EXPECT_DOUBLE_EQ(sc.sensor.laser_pivot.z(), 4.0);
  for (const WorkpieceDef& w : sc.workpieces) {
    EXPECT_DOUBLE_EQ(w.density, 7850.0);
    EXPECT_DOUBLE_EQ(w.friction, 0.4);
  }
  EXPECT_EQ(sc.planner.criterion, "paper");
}

TEST(ScenarioTest, EveryScenarioFileLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(LoadScenario(entry.path().string()));
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(ScenarioTest, EmptyObjectGivesPaperDefaults) {
  const Scenario sc = ParseScenario(json::object(), "x.json");
  const Scenario paper = LoadScenario(kSource + "/scenarios/paper.json");
  json a = ScenarioToJson(sc), b = ScenarioToJson(paper);
  a.erase("description");
  b.erase("description");
  EXPECT_EQ(a, b);
}

TEST(ScenarioTest, RoundTripsThroughJson) {
  const Scenario sc = LoadScenario(kSource + "/scenarios/paper.json");
  const json j = ScenarioToJson(sc);
  EXPECT_EQ(ScenarioToJson(ParseScenario(j, "again.json")), j);
}

TEST(ScenarioTest, UnknownKeysAreErrors) {
  ExpectError({{"bins", json::object()}}, {"test.json", "bins", "unknown key"});
  ExpectError({{"bin", {{"hieght", 1.0}}}}, {"test.json", "bin.hieght", "1.0"});
  ExpectError({{"workpieces", {{{"model", "flange"}, {"cuont", 2}}}}},
              {"workpieces[0].cuont", "2"});
  ExpectError({{"drop", {{"settle", {{"timeout_s", 3}}}}}}, {"drop.settle.timeout_s"});
}

TEST(ScenarioTest, WrongTypesAreErrors) {
  ExpectError({{"bin", {{"height", "tall"}}}}, {"test.json", "bin.height", "\"tall\""});
  ExpectError({{"workpieces", {{{"model", "flange"}, {"count", 2.5}}}}},
              {"workpieces[0].count", "integer", "2.5"});
  ExpectError({{"physics", {{"solver", 3}}}}, {"physics.solver", "string", "3"});
  ExpectError({{"bin", {{"inner_size", 0.75}}}}, {"bin.inner_size", "two numbers", "0.75"});
  ExpectError({{"workpieces", json::array({"flange"})}}, {"workpieces[0]", "object", "\"flange\""});
}

TEST(ScenarioTest, OutOfRangeValuesAreErrors) {
  json pieces = json::array();
  pieces.push_back({{"model", "flange"}});
  pieces.push_back({{"model", "hex_nut"}});
  pieces.push_back({{"model", "t_bar"}, {"density", -7850}});
  ExpectError({{"workpieces", pieces}}, {"test.json", "workpieces[2].density", "-7850"});
  ExpectError({{"bin", {{"inner_size", {0.75, -0.2}}}}}, {"bin.inner_size[1]", "-0.2"});
  ExpectError({{"bin", {{"wall_thickness", 0}}}}, {"bin.wall_thickness", "0"});
  ExpectError({{"physics", {{"timestep", 0.5}}}}, {"physics.timestep", "0.5"});
  ExpectError({{"physics", {{"condim", 2}}}}, {"physics.condim", "2"});
  ExpectError({{"physics", {{"cone", "round"}}}}, {"physics.cone", "pyramidal", "\"round\""});
  ExpectError({{"drop", {{"height", {0.5, 0.1}}}}}, {"drop.height", "lo <= hi"});
  ExpectError({{"drop", {{"region", {0.9, 0.5}}}}}, {"drop.region", "inside bin.inner_size"});
  ExpectError({{"trials", {{"seed", -1}}}}, {"trials.seed", "-1"});
  ExpectError({{"workpieces", {{{"model", "flange"}, {"count", 0}}}}},
              {"workpieces", "1 to 1000 parts"});
  ExpectError({{"planner", {{"silhouette", {{"dz", -0.01}}}}}}, {"planner.silhouette.dz", "-0.01"});
}

// planner.min_jaw_overlap: absent or null is the paper's finger rule (and is not written
// back); a number is the overhanging model, recorded and passed to the planner's grasper.
TEST(ScenarioTest, MinJawOverlapSelectsTheFingerRule) {
  const Scenario paper = ParseScenario(json::object(), "x.json");
  EXPECT_EQ(paper.planner.min_jaw_overlap, core::kPaperJawRule);
  EXPECT_EQ(PlannerGrasper(paper).min_jaw_overlap, core::kPaperJawRule);
  EXPECT_FALSE(ScenarioToJson(paper)["planner"].contains("min_jaw_overlap"));
  const Scenario null = ParseScenario({{"planner", {{"min_jaw_overlap", nullptr}}}}, "x.json");
  EXPECT_EQ(null.planner.min_jaw_overlap, core::kPaperJawRule);
  const Scenario overhang = ParseScenario({{"planner", {{"min_jaw_overlap", 0.005}}}}, "x.json");
  EXPECT_EQ(overhang.planner.min_jaw_overlap, 0.005);
  const core::Grasper g = PlannerGrasper(overhang);
  EXPECT_EQ(g.min_jaw_overlap, 0.005);
  EXPECT_EQ(g.finger_length, ToGrasper(overhang.gripper).finger_length);
  const json j = ScenarioToJson(overhang);
  EXPECT_EQ(j["planner"]["min_jaw_overlap"], 0.005);
  EXPECT_EQ(ScenarioToJson(ParseScenario(j, "again.json")), j);
  ExpectError({{"planner", {{"min_jaw_overlap", -0.01}}}},
              {"test.json", "planner.min_jaw_overlap", "-0.01"});
  ExpectError({{"planner", {{"min_jaw_overlap", "paper"}}}},
              {"planner.min_jaw_overlap", "\"paper\""});
}

// planner.verify: "full" by default (not written back), "landing" recorded; others rejected.
TEST(ScenarioTest, VerifySelectsTheGraspChecks) {
  const Scenario full = ParseScenario(json::object(), "x.json");
  EXPECT_EQ(full.planner.verify, "full");
  EXPECT_FALSE(ScenarioToJson(full)["planner"].contains("verify"));
  const Scenario landing = ParseScenario({{"planner", {{"verify", "landing"}}}}, "x.json");
  EXPECT_EQ(landing.planner.verify, "landing");
  const json j = ScenarioToJson(landing);
  EXPECT_EQ(j["planner"]["verify"], "landing");
  EXPECT_EQ(ScenarioToJson(ParseScenario(j, "again.json")), j);
  ExpectError({{"planner", {{"verify", "palm"}}}}, {"test.json", "planner.verify", "\"palm\""});
}

// planner.palm_check_spacing and planner.max_grasps_tried: defaults not written back, other
// values recorded and read again; out-of-range values rejected with field and value.
TEST(ScenarioTest, VerificationBudgetKeys) {
  const PlannerDef defaults;
  const json plain = ScenarioToJson(ParseScenario(json::object(), "x.json"));
  EXPECT_FALSE(plain["planner"].contains("palm_check_spacing"));
  EXPECT_FALSE(plain["planner"].contains("max_grasps_tried"));
  const double spacing = defaults.palm_check_spacing == 0.02 ? 0.01 : 0.02;
  const int tried = defaults.max_grasps_tried + 3;
  const Scenario set = ParseScenario(
      {{"planner", {{"palm_check_spacing", spacing}, {"max_grasps_tried", tried}}}}, "x.json");
  EXPECT_EQ(set.planner.palm_check_spacing, spacing);
  EXPECT_EQ(set.planner.max_grasps_tried, tried);
  const json j = ScenarioToJson(set);
  EXPECT_EQ(j["planner"]["palm_check_spacing"], spacing);
  EXPECT_EQ(j["planner"]["max_grasps_tried"], tried);
  EXPECT_EQ(ScenarioToJson(ParseScenario(j, "again.json")), j);
  ExpectError({{"planner", {{"palm_check_spacing", 0.5}}}},
              {"test.json", "planner.palm_check_spacing", "0.5"});
  ExpectError({{"planner", {{"max_grasps_tried", 0}}}},
              {"test.json", "planner.max_grasps_tried", "0"});
  ExpectError({{"planner", {{"max_grasps_tried", 2.5}}}}, {"planner.max_grasps_tried", "2.5"});
}

// planner.slide_step and planner.max_parts_tried: the same round trip and range checks.
TEST(ScenarioTest, SlideAndPartsKeys) {
  const PlannerDef defaults;
  const json plain = ScenarioToJson(ParseScenario(json::object(), "x.json"));
  EXPECT_FALSE(plain["planner"].contains("slide_step"));
  EXPECT_FALSE(plain["planner"].contains("max_parts_tried"));
  const Scenario set = ParseScenario(
      {{"planner", {{"slide_step", 0.007}, {"max_parts_tried", defaults.max_parts_tried + 4}}}},
      "x.json");
  EXPECT_EQ(set.planner.slide_step, 0.007);
  EXPECT_EQ(set.planner.max_parts_tried, defaults.max_parts_tried + 4);
  const json j = ScenarioToJson(set);
  EXPECT_EQ(j["planner"]["slide_step"], 0.007);
  EXPECT_EQ(j["planner"]["max_parts_tried"], defaults.max_parts_tried + 4);
  EXPECT_EQ(ScenarioToJson(ParseScenario(j, "again.json")), j);
  ExpectError({{"planner", {{"slide_step", -0.001}}}},
              {"test.json", "planner.slide_step", "-0.001"});
  ExpectError({{"planner", {{"slide_step", "wide"}}}}, {"planner.slide_step", "wide"});
  ExpectError({{"planner", {{"max_parts_tried", 0}}}},
              {"test.json", "planner.max_parts_tried", "0"});
  ExpectError({{"planner", {{"max_parts_tried", 101}}}}, {"planner.max_parts_tried", "101"});
}

// The place table must clear the bin's walls: a bigger bin with the default table, or a
// table moved over the bin, is an error naming the field and its value.
TEST(ScenarioTest, TableOverTheBinIsAnError) {
  EXPECT_NO_THROW(ParseScenario(json::object(), "x.json"));
  ExpectError({{"bin", {{"inner_size", {1.0, 1.0}}}}},
              {"test.json", "gripper.table_center", "overlaps the bin", "[0.7,0.0]"});
  ExpectError({{"gripper", {{"table_center", {0.0, 0.3}}}}},
              {"gripper.table_center", "overlaps the bin", "[0.0,0.3]"});
  // Beside the bin on the other side, or beyond a corner, is fine.
  EXPECT_NO_THROW(ParseScenario({{"gripper", {{"table_center", {-0.7, 0.0}}}}}, "x.json"));
  EXPECT_NO_THROW(ParseScenario({{"gripper", {{"table_center", {0.6, 0.6}}}}}, "x.json"));
}

TEST(ScenarioTest, NanAndInfinityAreErrors) {
  // JSON text cannot hold NaN; documents built in code (e.g. by --set sweeps) can.
  ExpectError({{"bin", {{"height", std::nan("")}}}}, {"bin.height", "finite"});
  ExpectError({{"workpieces",
                {{{"model", "flange"}, {"friction", std::numeric_limits<double>::infinity()}}}}},
              {"workpieces[0].friction", "finite"});
}

TEST(ScenarioTest, WorkpieceNeedsExactlyOneOfModelAndMesh) {
  ExpectError({{"workpieces", {{{"count", 2}}}}}, {"workpieces[0]", "exactly one"});
  ExpectError({{"workpieces", {{{"model", "flange"}, {"mesh", "a.stl"}}}}},
              {"workpieces[0]", "exactly one"});
  ExpectError({{"workpieces", {{{"model", "sprocket"}}}}},
              {"workpieces[0].model", "sprocket", "flange"});
  ExpectError({{"workpieces", {{{"mesh", "no/such/part.stl"}}}}},
              {"workpieces[0].mesh", "not found", "part.stl"});
}

TEST(ScenarioTest, MeshPathsAreRelativeToTheScenarioFile) {
  const Scenario sc =
      ParseScenario({{"workpieces", {{{"mesh", "../models/flange.obj"}, {"count", 2}}}}},
                    kSource + "/scenarios/custom.json");
  ASSERT_EQ(sc.workpieces.size(), 1u);
  EXPECT_TRUE(std::filesystem::path(sc.workpieces[0].mesh).is_absolute());
  EXPECT_TRUE(std::filesystem::exists(sc.workpieces[0].mesh));
}

TEST(ScenarioTest, MalformedFileNamesTheFile) {
  const std::string path = testing::TempDir() + "/broken_scenario.json";
  std::ofstream(path) << "{\"bin\": {";
  try {
    LoadScenario(path);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken_scenario.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadScenario(testing::TempDir() + "/missing_scenario.json"), core::InputError);
}

TEST(ScenarioTest, SectionsOfOtherStagesAreValidatedToo) {
  ExpectError({{"sensor", {{"spot_diameter", -1}}}}, {"sensor.spot_diameter"});
  ExpectError({{"gripper", {{"grip_force", "strong"}}}}, {"gripper.grip_force"});
}

// Parts that cannot fit the bin are rejected at load, naming the fields and the values.
TEST(ScenarioTest, PartsWiderThanTheBinAreErrors) {
  // The case: twenty 18 cm T-bars in a 1 cm bin (every trial: no_workpiece).
  ExpectError(
      {{"bin", {{"inner_size", {0.01, 0.01}}}},
       {"workpieces", {{{"model", "t_bar"}, {"count", 20}}}}},
      {"test.json", "workpieces[0]", "'t_bar'", "bin.inner_size [0.01, 0.01] m", "smallest width"});
  // The narrower side of the bin decides.
  ExpectError({{"bin", {{"inner_size", {0.5, 0.02}}}},
               {"workpieces", {{{"model", "gear_blank"}, {"count", 1}}}}},
              {"workpieces[0]", "'gear_blank'", "bin.inner_size [0.5, 0.02] m"});
  // Defaults name the default workpieces too.
  ExpectError({{"bin", {{"inner_size", {0.02, 0.02}}}}}, {"workpieces[", "cannot fit"});
}

TEST(ScenarioTest, PartsThatFitOnlyUprightOrDiagonallyAreAccepted) {
  // A 20 cm connecting rod, 1.8 cm thick, stands or leans in a 5 cm bin: its bounding
  // sphere does not fit, its smallest width does.
  EXPECT_NO_THROW(ParseScenario({{"bin", {{"inner_size", {0.05, 0.05}}}},
                                 {"workpieces", {{{"model", "connecting_rod"}, {"count", 1}}}}},
                                "test.json"));
  // Count 0 adds nothing and is not checked.
  EXPECT_NO_THROW(ParseScenario(
      {{"bin", {{"inner_size", {0.05, 0.05}}}},
       {"workpieces",
        {{{"model", "dowel_pin"}, {"count", 1}}, {{"model", "flange"}, {"count", 0}}}}},
      "test.json"));
}

// A 20 x 20 x 4 cm plate, tilted in its mesh frame so that its bounding box is 17 cm thick
// or more along every axis: only the search over orientations finds its 4 cm width.
std::string WriteTiltedPlate() {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.785398, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const std::string path = testing::TempDir() + "/tilted_plate.obj";
  std::ofstream out(path);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? 0.1 : -0.1, (k & 2) ? 0.1 : -0.1,
                                 (k & 4) ? 0.02 : -0.02);
    const Eigen::Vector3d v = R * corner;
    out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  // Corners by bits (x, y, z); OBJ indices from 1; counter-clockwise seen from outside.
  const int faces[12][3] = {{1, 3, 4}, {1, 4, 2}, {5, 6, 8}, {5, 8, 7}, {1, 2, 6}, {1, 6, 5},
                            {3, 7, 8}, {3, 8, 4}, {1, 5, 7}, {1, 7, 3}, {2, 4, 8}, {2, 8, 6}};
  for (const auto& f : faces) out << "f " << f[0] << " " << f[1] << " " << f[2] << "\n";
  return path;
}

TEST(ScenarioTest, SmallestWidthIsSearchedOverOrientations) {
  const std::string plate = WriteTiltedPlate();
  const json accepted = {{"bin", {{"inner_size", {0.05, 0.3}}}},
                         {"workpieces", {{{"mesh", plate}, {"count", 1}}}}};
  EXPECT_NO_THROW(ParseScenario(accepted, "test.json"));
  ExpectError(
      {{"bin", {{"inner_size", {0.03, 0.3}}}}, {"workpieces", {{{"mesh", plate}, {"count", 1}}}}},
      {"workpieces[0]", "'tilted_plate'", "bin.inner_size [0.03, 0.3] m", "at least 0.03"});
}

TEST(ScenarioTest, PartsWhoseVolumeExceedsTheBinAreErrors) {
  // 1000 dowel pins (16 cm^3 each) in a 10 x 10 cm bin filled up to 20 cm: 2000 cm^3.
  ExpectError({{"bin", {{"inner_size", {0.1, 0.1}}, {"height", 0.1}}},
               {"drop", {{"height", {0.05, 0.2}}}},
               {"workpieces", {{{"model", "dowel_pin"}, {"count", 1000}}}}},
              {"test.json", "workpieces", "1000 parts", "bin.inner_size [0.1, 0.1] m",
               "bin.height 0.1", "drop.height[1] 0.2", "0.002 m^3"});
  // A hundred of them fit (1600 cm^3).
  EXPECT_NO_THROW(ParseScenario({{"bin", {{"inner_size", {0.1, 0.1}}, {"height", 0.1}}},
                                 {"drop", {{"height", {0.05, 0.2}}}},
                                 {"workpieces", {{{"model", "dowel_pin"}, {"count", 100}}}}},
                                "test.json"));
}

}  // namespace
}  // namespace binpick::sim
