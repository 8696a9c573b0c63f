// A depth image with its pinhole camera: what a dense depth sensor returns and what the
// dense planners read.
//
// Camera frame C (OpenCV): x to the image's right (columns u), y down (rows v), z along the
// optical axis, away from the camera. Pixel (u, v) has its centre at integer coordinates;
// row 0 is the image's top. The ray through pixel (u, v) is ((u - cx)/fx, (v - cy)/fy, 1)
// in C. X_WC is the camera's pose in the world frame W (z up, metres).
// Depth is the z coordinate in C (distance along the optical axis, not along the ray), in
// metres; 0 means no return.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace binpick::core {

/// Pinhole intrinsics, pixels.
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

struct DepthImage {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// width * height depths, row-major (index v * width + u), metres; 0 = no return.
  std::vector<double> depth;

  int width() const { return intrinsics.width; }
  int height() const { return intrinsics.height; }
  bool Inside(int u, int v) const { return u >= 0 && v >= 0 && u < width() && v < height(); }
  /// Depth at pixel (u, v), which must be inside; 0 = no return.
  double At(int u, int v) const {
    return depth[static_cast<size_t>(v) * static_cast<size_t>(width()) + static_cast<size_t>(u)];
  }
  double& At(int u, int v) {
    return depth[static_cast<size_t>(v) * static_cast<size_t>(width()) + static_cast<size_t>(u)];
  }
  /// Inside and with a return.
  bool Valid(int u, int v) const { return Inside(u, v) && At(u, v) > 0.0; }
  /// Unit-depth ray through the (sub)pixel (u, v), camera frame: ((u-cx)/fx, (v-cy)/fy, 1).
  Eigen::Vector3d RayC(double u, double v) const;
  /// The point at depth z (camera z) on the ray through (u, v): camera and world frame.
  Eigen::Vector3d PointC(double u, double v, double z) const { return z * RayC(u, v); }
  Eigen::Vector3d PointW(double u, double v, double z) const { return X_WC * PointC(u, v, z); }
  /// Projects a world point: its subpixel (u, v) and camera depth z. False (outputs
  /// unset) when the point is not in front of the camera (z <= 0).
  bool Project(const Eigen::Vector3d& p_W, double* u, double* v, double* z) const;
  /// Pixels with a return.
  int ReturnCount() const;
};

/// An image of `intrinsics` at pose X_WC, every pixel without a return.
DepthImage MakeDepthImage(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC);

/// Every return as a world point, row by row (rows top to bottom, columns left to right).
std::vector<Eigen::Vector3d> DepthImagePointsW(const DepthImage& image);

}  // namespace binpick::core
