#include "sim/sensor/capture_io.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "tests/sim/sensor/sensor_test_scene.h"
#include "sim/sensor/depth_camera.h"

// An independent PNG reader for the round trip (stb_image, as eval/heightmap_io.cc uses).
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace binpick::sim {
namespace {

namespace fs = std::filesystem;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// An empty bin's floor seen by a tilted camera: a plane at a known depth per pixel.
struct Capture {
  testing::SensorTestScene scene =
      testing::LoadScene(R"(<geom type="plane" size="5 5 0.1" group="1"/>)");
  DepthCameraDef def;
  core::DepthImage image;
  Capture() {
    def.width = 160;
    def.height = 120;
    def.fx = def.fy = 131.25;
    def.cx = 79.5;
    def.cy = 59.5;
    def.position = {0.1, -0.2, 1.2};
    def.look_at = {0.0, 0.0, 0.0};
    def.noise.gamma_shape = 0.0;
    def.noise.gaussian_sigma = 0.0;
    def.noise.correlated_sigma = 0.0;
    def.noise.edge_dropout = 0.0;
    image = DepthCamera(*scene.model, def).CaptureIdeal(*scene.data);
  }
};

TEST(CaptureIoTest, FilesLoadBackWithTheDocumentedIntrinsics) {
  Capture c;
  ASSERT_EQ(c.image.ReturnCount(), 160 * 120);
  const std::string dir = ::testing::TempDir() + "binpick_capture_io";
  fs::remove_all(dir);
  const CaptureFiles files = WriteCapture(dir, c.image, {{"seed", 4}});
  for (const std::string& f : {files.depth_png, files.camera_json, files.ply, files.pcd}) {
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
    EXPECT_FALSE(fs::exists(f + ".partial"));
  }
  // camera.json read with nothing but a JSON parser, the PNG with stb_image.
  const nlohmann::json cam = nlohmann::json::parse(Read(files.camera_json));
  EXPECT_EQ(cam["seed"], 4);
  EXPECT_EQ(cam["files"]["depth_png"], "depth.png");
  const double fx = cam["fx"], fy = cam["fy"], cx = cam["cx"], cy = cam["cy"],
               unit = cam["depth_unit_m"];
  EXPECT_DOUBLE_EQ(unit, 1e-4);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int a = 0; a < 3; ++a) {
    t[a] = cam["X_WC"]["position"][a];
    for (int b = 0; b < 3; ++b) R(a, b) = cam["X_WC"]["rotation"][a][b];
  }
  const Eigen::Quaterniond q(cam["X_WC"]["quaternion_wxyz"][0].get<double>(),
                             cam["X_WC"]["quaternion_wxyz"][1].get<double>(),
                             cam["X_WC"]["quaternion_wxyz"][2].get<double>(),
                             cam["X_WC"]["quaternion_wxyz"][3].get<double>());
  EXPECT_TRUE(q.toRotationMatrix().isApprox(R, 1e-12));
  EXPECT_TRUE(t.isApprox(Eigen::Vector3d(0.1, -0.2, 1.2)));
  const std::string png = Read(files.depth_png);
  int w = 0, h = 0, channels = 0;
  stbi_us* pixels = stbi_load_16_from_memory(reinterpret_cast<const stbi_uc*>(png.data()),
                                             static_cast<int>(png.size()), &w, &h, &channels, 1);
  ASSERT_NE(pixels, nullptr);
  ASSERT_EQ(w, 160);
  ASSERT_EQ(h, 120);
  EXPECT_EQ(channels, 1);
  double worst = 0.0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double z = unit * pixels[v * w + u];
      const Eigen::Vector3d p_W = R * Eigen::Vector3d((u - cx) / fx * z, (v - cy) / fy * z, z) + t;
      worst = std::max(worst, std::abs(p_W.z()));  // the floor: z = 0
      EXPECT_NEAR(z, c.image.At(u, v), 0.5e-4 + 1e-12);
    }
  }
  stbi_image_free(pixels);
  EXPECT_LT(worst, 2e-4);  // 0.1 mm quantisation, magnified a little by the tilt
  // ReadCapture gives the quantised image back exactly.
  const core::DepthImage back = ReadCapture(files.camera_json);
  EXPECT_EQ(back.depth, QuantizeDepth(c.image).depth);
  EXPECT_TRUE(back.X_WC.isApprox(c.image.X_WC));
  EXPECT_EQ(back.intrinsics.width, 160);
}

TEST(CaptureIoTest, PointCloudsHoldEveryReturn) {
  Capture c;
  c.image.At(0, 0) = 0.0;  // one pixel without a return
  const std::string dir = ::testing::TempDir() + "binpick_capture_clouds";
  const CaptureFiles files = WriteCapture(dir, c.image);
  const std::string pcd = Read(files.pcd);
  const size_t data = pcd.find("DATA binary\n");
  ASSERT_NE(data, std::string::npos);
  EXPECT_NE(pcd.find("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                     "19199\nHEIGHT 1\n"),
            std::string::npos);
  EXPECT_NE(pcd.find("POINTS 19199\n"), std::string::npos);
  const size_t body = data + std::strlen("DATA binary\n");
  ASSERT_EQ(pcd.size() - body, 19199u * 12u);
  for (size_t i = 0; i < 19199; i += 997) {
    float xyz[3];
    std::memcpy(xyz, pcd.data() + body + 12 * i, sizeof xyz);
    EXPECT_NEAR(xyz[2], 0.0f, 2e-4f);
  }
  const std::string ply = Read(files.ply);
  EXPECT_NE(ply.find("format binary_little_endian 1.0\n"), std::string::npos);
  EXPECT_NE(ply.find("element vertex 19199\n"), std::string::npos);
  EXPECT_EQ(ply.size() - (ply.find("end_header\n") + 11), 19199u * 12u);
  // World points: the viewpoint is the identity (PCL would apply it as the sensor pose).
  EXPECT_NE(pcd.find("\nVIEWPOINT 0 0 0 1 0 0 0\n"), std::string::npos);
  // The organised cloud: one point per pixel, NaN for pixel (0, 0), row-major.
  const std::string org = Read(files.pcd_organized);
  EXPECT_NE(org.find("WIDTH 160\nHEIGHT 120\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 19200\n"),
            std::string::npos);
  const size_t org_body = org.find("DATA binary\n") + std::strlen("DATA binary\n");
  ASSERT_EQ(org.size() - org_body, 19200u * 12u);
  float first[3], second[3], flat_first[3];
  std::memcpy(first, org.data() + org_body, sizeof first);
  std::memcpy(second, org.data() + org_body + 12, sizeof second);
  std::memcpy(flat_first, pcd.data() + body, sizeof flat_first);
  EXPECT_TRUE(std::isnan(first[0]) && std::isnan(first[1]) && std::isnan(first[2]));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(second[a], flat_first[a]);
}

TEST(CaptureIoTest, BadFilesAreInputErrors) {
  Capture c;
  EXPECT_THROW(DecodeDepthPng("not a png", c.image.intrinsics, c.image.X_WC, "x.png"),
               core::InputError);
  core::CameraIntrinsics wrong = c.image.intrinsics;
  wrong.width = 10;
  EXPECT_THROW(DecodeDepthPng(EncodeDepthPng(c.image), wrong, c.image.X_WC, "x.png"),
               core::InputError);
  core::CameraIntrinsics k;
  Eigen::Isometry3d X;
  EXPECT_THROW(ParseCaptureCamera(nlohmann::json::parse(R"({"width": 2})"), "c.json", &k, &X),
               core::InputError);
  // Nothing is written into a path that is a file.
  const std::string file = ::testing::TempDir() + "binpick_capture_not_a_dir";
  std::ofstream(file) << "x";
  EXPECT_THROW(WriteCapture(file, c.image), std::runtime_error);
}

}  // namespace
}  // namespace binpick::sim
