#include "core/checks.h"
#include "sim/sensor/precision.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

namespace binpick::sim {
namespace {

// Cumulative of the semicircle profile sqrt(1 - x^2) normalised to unit area, x in [-1, 1].
double SemicircleCdf(double x) {
  x = std::clamp(x, -1.0, 1.0);
  return (x * std::sqrt(1.0 - x * x) + std::asin(x)) / core::kPi + 0.5;
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Centres (in units of the radius) of 128 equal-charge slices of the semicircle profile,
// found by bisection on its CDF.
const std::vector<double>& SliceCentres() {
  static const std::vector<double> centres = [] {
    constexpr int kSlices = 128;
    std::vector<double> out;
    for (int k = 0; k < kSlices; ++k) {
      const double target = (k + 0.5) / kSlices;
      double a = -1.0, b = 1.0;
      for (int it = 0; it < 50; ++it) {
        const double m = 0.5 * (a + b);
        (SemicircleCdf(m) < target ? a : b) = m;
      }
      out.push_back(0.5 * (a + b));
    }
    return out;
  }();
  return centres;
}

// Charge fractions on diodes [first, first + n) of a disc image of width w centred at c.
void DiodeCharges(double c, double w, double blur, int first, std::vector<double>& q) {
  const double r = 0.5 * w;
  for (size_t i = 0; i < q.size(); ++i) {
    const double lo = first + static_cast<double>(i);
    if (blur <= 0.0) {
      q[i] = SemicircleCdf((lo + 1.0 - c) / r) - SemicircleCdf((lo - c) / r);
      continue;
    }
    // Blurred: the disc image as equal-charge slices, each a Gaussian.
    const std::vector<double>& slices = SliceCentres();
    double sum = 0.0;
    for (const double slice : slices) {
      const double x = c + r * slice;
      sum += NormalCdf((lo + 1.0 - x) / blur) - NormalCdf((lo - x) / blur);
    }
    q[i] = sum / static_cast<double>(slices.size());
  }
}

}  // namespace

double CentroidRmsError(double width, double blur, int steps, int phases) {
  const int margin = 3 + static_cast<int>(std::ceil(width + 5.0 * blur));
  std::vector<double> q(static_cast<size_t>(2 * margin + 1));
  double sum_sq = 0.0;
  for (int k = 0; k < phases; ++k) {
    const double c = (k + 0.5) / phases;  // image centre within diode 0
    DiodeCharges(c, width, blur, -margin, q);
    double total = 0.0, moment = 0.0;
    for (size_t i = 0; i < q.size(); ++i) {
      total += q[i];
      moment += q[i] * (-margin + static_cast<double>(i) + 0.5);
    }
    const double centroid = std::round(moment / total * steps) / steps;
    sum_sq += (centroid - c) * (centroid - c);
  }
  return std::sqrt(sum_sq / phases);
}

ExpectedPrecision ExpectedPrecisionAt(const LaserSensor& sensor, const core::Vec3& p_W) {
  const SensorDef& def = sensor.def();
  ExpectedPrecision out;
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d info_q = Eigen::Matrix3d::Zero();
  const double sigma_q = 1.0 / (def.interpolation_steps * std::sqrt(12.0));
  int cameras = 0;
  double sum_sq = 0.0;
  for (size_t c = 0; c < def.cameras.size(); ++c) {
    const int ci = static_cast<int>(c);
    const double s = sensor.ImageCoordinate(ci, p_W);
    if (!std::isfinite(s) || s < 0.0 || s > def.cameras[c].diodes) continue;
    // Gradient of the image coordinate by central differences (s is smooth).
    Eigen::Vector3d grad;
    constexpr double kH = 1e-4;
    for (int a = 0; a < 3; ++a) {
      core::Vec3 dp = core::Vec3::Zero();
      dp[a] = kH;
      grad[a] =
          (sensor.ImageCoordinate(ci, p_W + dp) - sensor.ImageCoordinate(ci, p_W - dp)) / (2 * kH);
    }
    const double distance = (def.cameras[c].position - p_W).norm();
    const double width = def.spot_diameter * sensor.FocalLengthDiodes(ci) / distance;
    const double sigma = CentroidRmsError(width, def.optics_blur_diodes, def.interpolation_steps);
    info += grad * grad.transpose() / (sigma * sigma);
    info_q += grad * grad.transpose() / (sigma_q * sigma_q);
    sum_sq += sigma * sigma;
    ++cameras;
  }
  if (cameras < 3) return out;
  out.valid = true;
  out.covariance = info.inverse();
  const Eigen::Matrix3d cov_q = info_q.inverse();
  out.sigma_z = std::sqrt(out.covariance(2, 2));
  out.sigma_xy = std::sqrt(0.5 * (out.covariance(0, 0) + out.covariance(1, 1)));
  out.sigma_z_quantisation = std::sqrt(cov_q(2, 2));
  out.sigma_xy_quantisation = std::sqrt(0.5 * (cov_q(0, 0) + cov_q(1, 1)));
  out.mean_centroid_error = std::sqrt(sum_sq / cameras);
  return out;
}

}  // namespace binpick::sim
