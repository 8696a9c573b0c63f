// Files of one depth capture (written by `binpick capture` and for external planners):
//   depth.png    16-bit greyscale PNG, one sample per pixel: depth (z along the optical
//                axis) in units of kDepthPngUnit (0.1 mm), 0 = no return; row 0 is the
//                image's top. Read it as raw 16-bit values (it carries gAMA 1.0, linear).
//   camera.json  intrinsics, pose and units (CaptureCameraJson), plus what made it.
//   cloud.ply    every return as a point, world frame W, binary_little_endian float x y z.
//   cloud.pcd    the same points, PCD v0.7 binary (float x y z, WIDTH = points, HEIGHT 1),
//                VIEWPOINT identity (the points are already in W; the pose is in
//                camera.json).
//   cloud_organized.pcd  every pixel as a world point, row by row (WIDTH x HEIGHT of the
//                image), NaN x y z where there is no return; VIEWPOINT identity.
// The point clouds are made from the quantised depths of depth.png, so all three agree.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/depth/depth_image.h"

namespace binpick::sim {

/// Metres per unit of depth.png (0.1 mm: depths up to 6.5535 m).
inline constexpr double kDepthPngUnit = 1e-4;

/// The image with every depth rounded to a multiple of kDepthPngUnit (what the PNG holds);
/// depths beyond 65535 units become no return.
core::DepthImage QuantizeDepth(const core::DepthImage& image);

/// The PNG bytes of the image (quantised as QuantizeDepth). Throws std::runtime_error if
/// libpng fails.
std::string EncodeDepthPng(const core::DepthImage& image);

/// Decodes a 16-bit greyscale PNG into depths (value * kDepthPngUnit), with the given
/// intrinsics and pose. Throws core::InputError naming `name` for a PNG that is not
/// 16-bit greyscale or not of the intrinsics' size.
core::DepthImage DecodeDepthPng(const std::string& bytes, const core::CameraIntrinsics& intrinsics,
                                const Eigen::Isometry3d& X_WC, const std::string& name);

/// {"width", "height", "fx", "fy", "cx", "cy"}: the intrinsics as camera.json and the Python
/// frames give them.
nlohmann::ordered_json IntrinsicsJson(const core::CameraIntrinsics& k);

/// {"width", "height", "fx", "fy", "cx", "cy", "depth_unit_m", "depth",
///  "camera_frame", "world_frame", "X_WC": {"position", "quaternion_wxyz", "rotation"}}:
/// rotation is row-major, its columns the camera's axes in W.
nlohmann::ordered_json CaptureCameraJson(const core::DepthImage& image);

/// Intrinsics and pose from a camera.json document. Throws core::InputError naming `name`.
void ParseCaptureCamera(const nlohmann::json& j, const std::string& name,
                        core::CameraIntrinsics* intrinsics, Eigen::Isometry3d* X_WC);

std::string PointsToPly(const std::vector<Eigen::Vector3d>& points_W,
                        const std::vector<std::string>& comments = {});
std::string PointsToPcd(const std::vector<Eigen::Vector3d>& points_W,
                        const Eigen::Isometry3d& X_WC);

/// Absolute paths of the five files.
struct CaptureFiles {
  std::string depth_png, camera_json, ply, pcd, pcd_organized;
};

/// Writes depth.png, camera.json (CaptureCameraJson merged with `extra`), cloud.ply,
/// cloud.pcd and cloud_organized.pcd into `dir` (created if missing). Every file is encoded before the first is
/// written, and each is written to a temporary name and renamed: on an error no file is
/// left half-written. Throws std::runtime_error naming a path that cannot be written.
CaptureFiles WriteCapture(const std::string& dir, const core::DepthImage& image,
                          const nlohmann::json& extra = nlohmann::json::object());

/// Reads camera.json and the depth.png it names (its "files.depth_png", relative to it).
core::DepthImage ReadCapture(const std::string& camera_json_path);

}  // namespace binpick::sim
