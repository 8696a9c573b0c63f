#include "sim/sensor/depth_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "tests/sim/sensor/sensor_test_scene.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

using testing::LoadScene;

// A floor plane (bin group), a 10 cm cube whose top is at z = 0.1 (part group), a
// "gripper" box in group 3 and a "table_top" box in the bin group, both above the cube.
const char* kScene = R"(
  <geom name="ground" type="plane" size="5 5 0.1" group="1"/>
  <geom name="cube" type="box" pos="0 0 0.05" size="0.05 0.05 0.05" group="0"/>
  <geom name="gripper" type="box" pos="0.2 0 0.5" size="0.05 0.05 0.05" group="3"/>
  <geom name="table_top" type="box" pos="-0.2 0 0.5" size="0.05 0.05 0.05" group="1"/>
)";

DepthCameraDef NoiseFree() {
  DepthCameraDef def;
  def.fx = def.fy = 525.0;
  def.position = {0.0, 0.0, 1.6};
  def.noise.gamma_shape = 0.0;
  def.noise.gaussian_sigma = 0.0;
  def.noise.correlated_sigma = 0.0;
  def.noise.max_incidence = 1.5707963267948966;
  def.noise.edge_dropout = 0.0;
  return def;
}

TEST(DepthCameraTest, DefaultPoseLooksStraightDown) {
  const Eigen::Isometry3d X_WC =
      DepthCameraPose(ParseScenario(nlohmann::json::object(), "s.json").depth_camera);
  EXPECT_TRUE(X_WC.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(X_WC.linear().col(0).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(X_WC.linear().col(1).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, 1e-12);
}

TEST(DepthCameraTest, FloorAndCubeAtKnownDepths) {
  auto s = LoadScene(kScene);
  const DepthCamera camera(*s.model, NoiseFree());
  const core::DepthImage im = camera.CaptureIdeal(*s.data);
  ASSERT_EQ(im.width(), 640);
  ASSERT_EQ(im.height(), 480);
  int floor = 0, top = 0;
  for (int v = 0; v < im.height(); ++v) {
    for (int u = 0; u < im.width(); ++u) {
      const double z = im.At(u, v);
      ASSERT_GT(z, 0.0) << u << "," << v;
      const Eigen::Vector3d p = im.PointW(u, v, z);
      // Neither the group-3 box nor the table is seen: only the floor and the cube.
      if (std::abs(p.z()) < 1e-9) {
        ++floor;
        EXPECT_NEAR(z, 1.6, 1e-9);
      } else {
        ++top;
        EXPECT_NEAR(p.z(), 0.1, 1e-9);
        EXPECT_LE(std::abs(p.x()), 0.05 + 1e-9);
        EXPECT_LE(std::abs(p.y()), 0.05 + 1e-9);
      }
    }
  }
  // The cube's top covers (0.1 * 525 / 1.5)^2 = 1225 pixels.
  EXPECT_NEAR(top, 1225, 80);
  EXPECT_EQ(floor + top, 640 * 480);
  // Projection inverts unprojection.
  double u = 0, v = 0, z = 0;
  ASSERT_TRUE(im.Project(Eigen::Vector3d(0.3, -0.2, 0.0), &u, &v, &z));
  EXPECT_TRUE(im.PointW(u, v, z).isApprox(Eigen::Vector3d(0.3, -0.2, 0.0)));
  EXPECT_NEAR(u, 319.5 + 525 * 0.3 / 1.6, 1e-9);
  EXPECT_NEAR(v, 239.5 + 525 * 0.2 / 1.6, 1e-9);  // rows run along -y
}

TEST(DepthCameraTest, RangeLimitsGiveNoReturn) {
  auto s = LoadScene(kScene);
  DepthCameraDef def = NoiseFree();
  def.max_range = 1.55;  // the floor (1.6) is out of range, the cube's top (1.5) is not
  const core::DepthImage im = DepthCamera(*s.model, def).CaptureIdeal(*s.data);
  EXPECT_NEAR(im.ReturnCount(), 1225, 80);
}

TEST(DepthCameraTest, NoiseIsSeededAndHasTheConfiguredSpread) {
  auto s = LoadScene(kScene);
  DepthCameraDef def = NoiseFree();
  def.noise.gaussian_sigma = 0.001;
  const DepthCamera camera(*s.model, def);
  const DepthFrame a = camera.Capture(*s.data, 7), b = camera.Capture(*s.data, 7),
                   c = camera.Capture(*s.data, 8);
  EXPECT_EQ(a.image.depth, b.image.depth);
  EXPECT_NE(a.image.depth, c.image.depth);
  EXPECT_EQ(a.points, 640 * 480);
  EXPECT_DOUBLE_EQ(a.sensing_time_s, def.frame_time);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int v = 0; v < 100; ++v) {
    for (int u = 0; u < 100; ++u) {  // a corner of floor only
      const double e = a.image.At(u, v) - 1.6;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 5e-5);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.001, 5e-5);
}

TEST(DepthCameraTest, GammaFactorScalesTheWholeFrame) {
  auto s = LoadScene(kScene);
  DepthCameraDef def = NoiseFree();
  def.noise.gamma_shape = 1000.0;
  const DepthFrame f = DepthCamera(*s.model, def).Capture(*s.data, 3);
  EXPECT_NE(f.gamma_factor, 1.0);
  EXPECT_NEAR(f.gamma_factor, 1.0, 5.0 / std::sqrt(1000.0));
  EXPECT_NEAR(f.image.At(0, 0), 1.6 * f.gamma_factor, 1e-12);
  EXPECT_NEAR(f.image.At(319, 239), 1.5 * f.gamma_factor, 1e-12);
  // Mean one over many frames (std 1/sqrt(1000) each).
  double sum = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    core::DepthImage one = core::MakeDepthImage({1, 1, 1, 1, 0, 0}, Eigen::Isometry3d::Identity());
    one.depth[0] = 1.0;
    ApplyDepthNoise(def.noise, seed, &one);
    sum += one.depth[0];
  }
  EXPECT_NEAR(sum / 200, 1.0, 4.0 * 0.0316 / std::sqrt(200.0));
}

TEST(DepthCameraTest, EdgesAndGrazingIncidenceLoseReturns) {
  auto s = LoadScene(kScene);
  DepthCameraDef def = NoiseFree();
  def.noise.edge_dropout = 1.0;
  DepthFrame f = DepthCamera(*s.model, def).Capture(*s.data, 1);
  // The cube's outline (a 35 x 35 pixel square) loses a ring on both sides of the jump.
  EXPECT_GT(f.dropped_edges, 200);
  EXPECT_LT(f.dropped_edges, 320);
  EXPECT_EQ(f.image.ReturnCount(), 640 * 480 - f.dropped_edges);
  // A floor tilted by 80 degrees about x is seen at more than 75 degrees of incidence
  // near the image centre.
  auto tilted =
      LoadScene(R"(<geom type="plane" size="5 5 0.1" group="1" pos="0 0 1.0" euler="80 0 0"/>)");
  def = NoiseFree();
  def.noise.max_incidence = 75.0 * 3.14159265358979323846 / 180.0;
  f = DepthCamera(*tilted.model, def).Capture(*tilted.data, 1);
  EXPECT_GT(f.dropped_incidence, 0);
  EXPECT_FALSE(f.image.Valid(320, 240));
}

TEST(DepthCameraTest, ScenarioSectionDefaultsAndErrors) {
  using nlohmann::json;
  const Scenario d = ParseScenario(json::object(), "s.json");
  EXPECT_EQ(d.depth_camera.width, 640);
  EXPECT_EQ(d.depth_camera.height, 480);
  EXPECT_DOUBLE_EQ(d.depth_camera.position[2], 0.75 + 1.25);
  EXPECT_DOUBLE_EQ(d.depth_camera.fx, 1000.0);
  const Scenario small = ParseScenario(
      json::parse(R"({"depth_camera": {"width": 320, "height": 240}, "bin": {"height": 0.3}})"),
      "s.json");
  EXPECT_DOUBLE_EQ(small.depth_camera.fx, 500.0);
  EXPECT_DOUBLE_EQ(small.depth_camera.cx, 159.5);
  EXPECT_DOUBLE_EQ(small.depth_camera.position[2], 1.55);
  EXPECT_EQ(ScenarioToJson(ParseScenario(ScenarioToJson(small), "again.json")),
            ScenarioToJson(small));
  const auto error = [](const std::string& text) {
    try {
      ParseScenario(json::parse(text), "s.json");
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"({"depth_camera": {"fov": 1}})").find("fov"), std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"width": 0}})").find("depth_camera.width"),
            std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"right": [0, 0, 1]}})").find("depth_camera.right"),
            std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"look_at": [0, 0, 2.0]}})").find("depth_camera.look_at"),
            std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"min_range": 5, "max_range": 4}})").find("max_range"),
            std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"noise": {"gamma_shape": 0.5}}})").find("gamma_shape"),
            std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"noise": {"sigma": 0.5}}})").find("sigma"),
            std::string::npos);
  EXPECT_NE(error(R"({"depth_camera": {"max_range": 7}})").find("max_range"), std::string::npos);
}

}  // namespace
}  // namespace binpick::sim
