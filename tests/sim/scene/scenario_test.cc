#include "sim/scene/scenario.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace binpick::sim
