#include "sim/sensor/sensor_def.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace binpick::sim {
namespace {

using nlohmann::json;

std::string ErrorOf(const json& j) {
  try {
    ParseSensorDef(j, "scene.json", "sensor");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SensorDef, DefaultsArePaperGeometry) {
  const SensorDef def = ParseSensorDef(json::object(), "scene.json", "sensor");
  EXPECT_DOUBLE_EQ(def.laser_pivot.z(), 4.0);
  EXPECT_DOUBLE_EQ(def.spot_diameter, 0.0007);
  EXPECT_EQ(def.interpolation_steps, 8);
  ASSERT_EQ(def.cameras.size(), 3u);
  for (const LineCameraDef& cam : def.cameras) {
    EXPECT_EQ(cam.diodes, 1024);
    EXPECT_NEAR(cam.position.head<2>().norm(), 0.375, 1e-12);
    EXPECT_DOUBLE_EQ(cam.position.z(), 4.0);
  }
  // Stereo angle between two cameras seen from the bin floor centre: about 12 degrees
  // in the paper (two cameras 75 cm apart at 3.6 m).
  const Eigen::Vector3d p(0, 0, 0.4);
  const Eigen::Vector3d a = (def.cameras[0].position - p).normalized();
  const Eigen::Vector3d b = (def.cameras[1].position - p).normalized();
  const double angle = std::acos(a.dot(b)) * 180.0 / 3.14159265358979;
  EXPECT_GT(angle, 9.0);
  EXPECT_LT(angle, 13.0);
}

TEST(SensorDef, ParsesValuesAndRoundTrips) {
  const json j = {{"spot_diameter", 0.001},
                  {"spot_rays", 12},
                  {"min_cameras", 3},
                  {"cameras",
                   {{{"position", {0.3, 0, 4}}, {"diodes", 2048}},
                    {{"position", {-0.3, 0, 4}}},
                    {{"position", {0, 0.3, 4}}, {"field_of_view", 0.2}}}}};
  const SensorDef def = ParseSensorDef(j, "scene.json", "sensor");
  EXPECT_DOUBLE_EQ(def.spot_diameter, 0.001);
  EXPECT_EQ(def.spot_rays, 12);
  EXPECT_EQ(def.cameras[0].diodes, 2048);
  EXPECT_DOUBLE_EQ(def.cameras[2].field_of_view, 0.2);
  const SensorDef again = ParseSensorDef(SensorDefToJson(def), "x", "");
  EXPECT_EQ(SensorDefToJson(again), SensorDefToJson(def));
}

// `diodes` sets every camera's array, the default cameras or given ones, over their own
// `diodes`; the record keeps the per-camera values.
TEST(SensorDef, DiodesSetsEveryCamera) {
  const SensorDef defaults = ParseSensorDef({{"diodes", 256}}, "scene.json", "sensor");
  ASSERT_EQ(defaults.cameras.size(), 3u);
  for (const LineCameraDef& cam : defaults.cameras) EXPECT_EQ(cam.diodes, 256);
  const json given = {{"diodes", 128},
                      {"cameras",
                       {{{"position", {0.3, 0, 4}}, {"diodes", 2048}},
                        {{"position", {-0.3, 0, 4}}}}}};
  const SensorDef def = ParseSensorDef(given, "scene.json", "sensor");
  ASSERT_EQ(def.cameras.size(), 2u);
  EXPECT_EQ(def.cameras[0].diodes, 128);
  EXPECT_EQ(def.cameras[1].diodes, 128);
  const json record = SensorDefToJson(def);
  EXPECT_FALSE(record.contains("diodes"));
  EXPECT_EQ(record["cameras"][0]["diodes"], 128);
  EXPECT_EQ(SensorDefToJson(ParseSensorDef(record, "x", "")), record);
}

TEST(SensorDef, ErrorsNameFilePathAndValue) {
  EXPECT_NE(ErrorOf({{"diodes", 4}}).find(
                "scene.json: sensor.diodes: expected an integer in [8, 1048576], got 4"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"diodes", 512.5}}).find("sensor.diodes: expected an integer, got 512.5"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"diodes", "1024"}}).find("sensor.diodes: expected an integer"),
            std::string::npos);
  EXPECT_EQ(ErrorOf({{"spot_diamter", 1}}).rfind("scene.json: sensor.spot_diamter: unknown key", 0),
            0u);
  EXPECT_NE(
      ErrorOf({{"spot_rays", 0}}).find("sensor.spot_rays: expected an integer in [1, 64], got 0"),
      std::string::npos);
  EXPECT_NE(ErrorOf({{"spot_rays", 2.5}}).find("expected an integer, got 2.5"), std::string::npos);
  EXPECT_NE(ErrorOf({{"spot_diameter", -1}}).find("sensor.spot_diameter"), std::string::npos);
  EXPECT_NE(ErrorOf({{"noise", "yes"}}).find("sensor.noise: expected true or false, got \"yes\""),
            std::string::npos);
  EXPECT_NE(
      ErrorOf({{"cameras", {{{"position", {0, 0, "a"}}}}}}).find("sensor.cameras[0].position[2]"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf({{"cameras", {{{"look_at", {0, 0.375, 4}}}}}}).find("sensor.cameras[0].look_at"),
      std::string::npos);
  EXPECT_NE(ErrorOf({{"cameras", {{{"fov", 1}}}}}).find("sensor.cameras[0].fov: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"min_cameras", 4}}).find("sensor.min_cameras: exceeds"), std::string::npos);
  EXPECT_NE(ErrorOf({{"min_cameras", 1}}).find("beam_triangulation"), std::string::npos);
  EXPECT_EQ(ErrorOf({{"min_cameras", 1}, {"beam_triangulation", true}}), "");
  EXPECT_NE(ErrorOf({{"aim_height", 5}}).find("sensor.aim_height"), std::string::npos);
  EXPECT_NE(ErrorOf({{"visible_geom_groups", {0, 6}}}).find("sensor.visible_geom_groups[1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(json::array()).find("sensor: expected an object"), std::string::npos);
  EXPECT_NE(ErrorOf({{"cameras", {{{"position", {0, 0, 4}}}}},
                     {"min_cameras", 1},
                     {"beam_triangulation", true}})
                .find("sensor.cameras[0].array_direction: required"),
            std::string::npos);
}

}  // namespace
}  // namespace binpick::sim
