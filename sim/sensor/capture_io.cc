#include "sim/sensor/capture_io.h"

#include <png.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "core/file_io.h"

namespace binpick::sim {
namespace {

namespace fs = std::filesystem;

void AppendFloatLe(std::string& out, float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

std::uint16_t Units(double z) {
  if (!(z > 0.0)) return 0;
  const double units = std::round(z / kDepthPngUnit);
  return units >= 1.0 && units <= 65535.0 ? static_cast<std::uint16_t>(units) : 0;
}

}  // namespace

core::DepthImage QuantizeDepth(const core::DepthImage& image) {
  core::DepthImage out = image;
  for (double& z : out.depth) z = Units(z) * kDepthPngUnit;
  return out;
}

std::string EncodeDepthPng(const core::DepthImage& image) {
  std::vector<std::uint16_t> samples(image.depth.size());
  for (size_t i = 0; i < samples.size(); ++i) samples[i] = Units(image.depth[i]);
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_LINEAR_Y;  // 16-bit grey, written as is
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, samples.data(), 0, nullptr)) {
    throw std::runtime_error(std::string("PNG encoding failed: ") + png.message);
  }
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, &bytes[0], &size, 0, samples.data(), 0, nullptr)) {
    throw std::runtime_error(std::string("PNG encoding failed: ") + png.message);
  }
  bytes.resize(size);
  return bytes;
}

core::DepthImage DecodeDepthPng(const std::string& bytes, const core::CameraIntrinsics& intrinsics,
                                const Eigen::Isometry3d& X_WC, const std::string& name) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    throw core::InputError(name + ": not a PNG (" + png.message + ")");
  }
  if (png.format != PNG_FORMAT_LINEAR_Y) {
    png_image_free(&png);
    throw core::InputError(name + ": expected a 16-bit greyscale PNG");
  }
  if (static_cast<int>(png.width) != intrinsics.width ||
      static_cast<int>(png.height) != intrinsics.height) {
    png_image_free(&png);
    throw core::InputError(name + ": the image is " + std::to_string(png.width) + " x " +
                           std::to_string(png.height) + ", the camera " +
                           std::to_string(intrinsics.width) + " x " +
                           std::to_string(intrinsics.height));
  }
  png.format = PNG_FORMAT_LINEAR_Y;
  std::vector<std::uint16_t> samples(static_cast<size_t>(png.width) * png.height);
  if (!png_image_finish_read(&png, nullptr, samples.data(), 0, nullptr)) {
    throw core::InputError(name + ": cannot decode the PNG (" + png.message + ")");
  }
  core::DepthImage image = core::MakeDepthImage(intrinsics, X_WC);
  for (size_t i = 0; i < samples.size(); ++i) image.depth[i] = samples[i] * kDepthPngUnit;
  return image;
}

nlohmann::ordered_json IntrinsicsJson(const core::CameraIntrinsics& k) {
  return {{"width", k.width}, {"height", k.height}, {"fx", k.fx},
          {"fy", k.fy},       {"cx", k.cx},         {"cy", k.cy}};
}

nlohmann::ordered_json CaptureCameraJson(const core::DepthImage& image) {
  const core::CameraIntrinsics& k = image.intrinsics;
  const Eigen::Matrix3d R = image.X_WC.linear();
  const Eigen::Vector3d p = image.X_WC.translation();
  const Eigen::Quaterniond q(R);
  nlohmann::ordered_json j = IntrinsicsJson(k);
  j["depth_unit_m"] = kDepthPngUnit;
  j["depth"] =
      "depth.png value * depth_unit_m = z along the optical axis (m); 0 = no return; row 0 "
      "at the top; pixel (u, v) centred at integer coordinates";
  j["camera_frame"] = "OpenCV: x right (u), y down (v), z along the optical axis";
  j["world_frame"] = "z up, metres; bin inner floor at z = 0, bin axis x = y = 0";
  j["X_WC"] = {
      {"position", {p.x(), p.y(), p.z()}},
      {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
      {"rotation",
       {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}}};
  return j;
}

void ParseCaptureCamera(const nlohmann::json& j, const std::string& name,
                        core::CameraIntrinsics* intrinsics, Eigen::Isometry3d* X_WC) {
  const auto number = [&](const nlohmann::json& v, const std::string& path) {
    core::ThrowUnless(v.is_number() && std::isfinite(v.get<double>()),
                      name + ": " + path + ": expected a finite number, got " + v.dump());
    return v.get<double>();
  };
  const auto field = [&](const char* key) -> const nlohmann::json& {
    core::ThrowUnless(j.is_object() && j.contains(key),
                      name + ": missing \"" + std::string(key) + "\"");
    return j.at(key);
  };
  const auto size = [&](const char* key) {
    const nlohmann::json& v = field(key);
    core::ThrowUnless(
        v.is_number_integer() && v.get<long long>() >= 1 && v.get<long long>() <= 65535,
        name + ": " + key + ": expected a positive integer, got " + v.dump());
    return static_cast<int>(v.get<long long>());
  };
  intrinsics->width = size("width");
  intrinsics->height = size("height");
  intrinsics->fx = number(field("fx"), "fx");
  intrinsics->fy = number(field("fy"), "fy");
  intrinsics->cx = number(field("cx"), "cx");
  intrinsics->cy = number(field("cy"), "cy");
  core::ThrowUnless(intrinsics->fx > 0.0 && intrinsics->fy > 0.0, name + ": fx, fy: expected > 0");
  const nlohmann::json& pose = field("X_WC");
  core::ThrowUnless(pose.is_object() && pose.contains("position") && pose.contains("rotation"),
                    name + ": X_WC: expected {\"position\", \"rotation\"}");
  const nlohmann::json& t = pose.at("position");
  const nlohmann::json& r = pose.at("rotation");
  core::ThrowUnless(t.is_array() && t.size() == 3, name + ": X_WC.position: expected 3 numbers");
  core::ThrowUnless(r.is_array() && r.size() == 3, name + ": X_WC.rotation: expected 3 rows of 3");
  *X_WC = Eigen::Isometry3d::Identity();
  for (int a = 0; a < 3; ++a) {
    X_WC->translation()[a] = number(t[static_cast<size_t>(a)], "X_WC.position");
    const nlohmann::json& row = r[static_cast<size_t>(a)];
    core::ThrowUnless(row.is_array() && row.size() == 3,
                      name + ": X_WC.rotation: expected 3 rows of 3");
    for (int b = 0; b < 3; ++b)
      X_WC->linear()(a, b) = number(row[static_cast<size_t>(b)], "X_WC.rotation");
  }
}

std::string PointsToPly(const std::vector<Eigen::Vector3d>& points_W,
                        const std::vector<std::string>& comments) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& c : comments) {
    core::ThrowUnless(c.find_first_of("\r\n") == std::string::npos,
                      "PLY comment contains a line break");
    header << "comment " << c << "\n";
  }
  header << "element vertex " << points_W.size()
         << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  std::string out = header.str();
  out.reserve(out.size() + 12 * points_W.size());
  for (const Eigen::Vector3d& p : points_W) {
    for (int a = 0; a < 3; ++a) AppendFloatLe(out, static_cast<float>(p[a]));
  }
  return out;
}

namespace {

// A PCD v0.7 binary header for float x y z; the points are in the world frame, so the
// viewpoint is the identity (PCL's reader takes it as the sensor pose and pcl_viewer
// applies it: the camera pose would move the points).
std::string PcdHeader(std::size_t width, std::size_t height) {
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
         << "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << width << "\nHEIGHT " << height
         << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << width * height << "\nDATA binary\n";
  return header.str();
}

}  // namespace

std::string PointsToPcd(const std::vector<Eigen::Vector3d>& points_W) {
  std::string out = PcdHeader(points_W.size(), 1);
  out.reserve(out.size() + 12 * points_W.size());
  for (const Eigen::Vector3d& p : points_W) {
    for (int a = 0; a < 3; ++a) AppendFloatLe(out, static_cast<float>(p[a]));
  }
  return out;
}

std::string OrganizedPcd(const core::DepthImage& image) {
  const std::size_t w = static_cast<std::size_t>(image.width()),
                    h = static_cast<std::size_t>(image.height());
  std::string out = PcdHeader(w, h);
  out.reserve(out.size() + 12 * w * h);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < image.height(); ++v) {
    for (int u = 0; u < image.width(); ++u) {
      const double z = image.At(u, v);
      const Eigen::Vector3d p = z > 0.0 ? image.PointW(u, v, z) : Eigen::Vector3d::Zero();
      for (int a = 0; a < 3; ++a) AppendFloatLe(out, z > 0.0 ? static_cast<float>(p[a]) : nan);
    }
  }
  return out;
}

CaptureFiles WriteCapture(const std::string& dir, const core::DepthImage& image,
                          const nlohmann::json& extra) {
  // Everything is encoded first: a failure here leaves nothing behind.
  const core::DepthImage quantized = QuantizeDepth(image);
  const std::vector<Eigen::Vector3d> points = core::DepthImagePointsW(quantized);
  const std::string png = EncodeDepthPng(quantized);
  nlohmann::ordered_json camera = CaptureCameraJson(quantized);
  camera["returns"] = points.size();
  camera["files"] = {{"depth_png", "depth.png"},
                     {"ply", "cloud.ply"},
                     {"pcd", "cloud.pcd"},
                     {"pcd_organized", "cloud_organized.pcd"}};
  for (const auto& [key, value] : extra.items()) camera[key] = value;
  const std::string camera_text = camera.dump(2) + "\n";
  const std::string ply = PointsToPly(points, {"binpick capture", "world frame, metres, z up"});
  const std::string pcd = PointsToPcd(points);
  const std::string organized = OrganizedPcd(quantized);

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error("cannot create the folder '" + dir + "'");
  const fs::path base = fs::absolute(dir, ec).lexically_normal();
  CaptureFiles files{(base / "depth.png").string(), (base / "camera.json").string(),
                     (base / "cloud.ply").string(), (base / "cloud.pcd").string(),
                     (base / "cloud_organized.pcd").string()};
  core::WriteFileAtomically(files.depth_png, png);
  core::WriteFileAtomically(files.ply, ply);
  core::WriteFileAtomically(files.pcd, pcd);
  core::WriteFileAtomically(files.pcd_organized, organized);
  core::WriteFileAtomically(files.camera_json, camera_text);  // last: it names the others
  return files;
}

core::DepthImage ReadCapture(const std::string& camera_json_path) {
  const std::string text = core::ReadFileOrThrow(camera_json_path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(camera_json_path + ": not JSON (" + e.what() + ")");
  }
  core::CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC;
  ParseCaptureCamera(j, camera_json_path, &intrinsics, &X_WC);
  std::string png = "depth.png";
  if (j.contains("files") && j["files"].is_object() && j["files"].contains("depth_png") &&
      j["files"]["depth_png"].is_string()) {
    png = j["files"]["depth_png"].get<std::string>();
  }
  const fs::path png_path = fs::path(camera_json_path).parent_path() / png;
  return DecodeDepthPng(core::ReadFileOrThrow(png_path.string()), intrinsics, X_WC,
                        png_path.string());
}

}  // namespace binpick::sim
