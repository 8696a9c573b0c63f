#include "core/depth/depth_image.h"

#include <algorithm>

namespace binpick::core {

Eigen::Vector3d DepthImage::RayC(double u, double v) const {
  return {(u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy, 1.0};
}

bool DepthImage::Project(const Eigen::Vector3d& p_W, double* u, double* v, double* z) const {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  if (!(p_C.z() > 0.0)) return false;
  *u = intrinsics.cx + intrinsics.fx * p_C.x() / p_C.z();
  *v = intrinsics.cy + intrinsics.fy * p_C.y() / p_C.z();
  *z = p_C.z();
  return true;
}

int DepthImage::ReturnCount() const {
  int n = 0;
  for (const double d : depth) n += d > 0.0 ? 1 : 0;
  return n;
}

DepthImage MakeDepthImage(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC) {
  DepthImage image;
  image.intrinsics = intrinsics;
  image.X_WC = X_WC;
  image.depth.assign(static_cast<size_t>(std::max(0, intrinsics.width)) *
                         static_cast<size_t>(std::max(0, intrinsics.height)),
                     0.0);
  return image;
}

std::vector<Eigen::Vector3d> DepthImagePointsW(const DepthImage& image) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<size_t>(image.ReturnCount()));
  for (int v = 0; v < image.height(); ++v) {
    for (int u = 0; u < image.width(); ++u) {
      const double z = image.At(u, v);
      if (z > 0.0) points.push_back(image.PointW(u, v, z));
    }
  }
  return points;
}

}  // namespace binpick::core
