#include "sim/sensor/flat_targets.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.h"
#include "sim/sensor/precision.h"
#include "sim/sensor/study_scenes.h"

namespace binpick::sim {
namespace {

std::uint64_t Mix(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::string PlateScene(const FlatTargetOptions& o, double height) {
  std::ostringstream xml;
  xml.precision(17);
  const double hx = 0.5 * o.inner_x, hy = 0.5 * o.inner_y, t = o.wall_thickness;
  const double hz = 0.5 * o.wall_height;
  xml << "<mujoco><worldbody>"
      // Walls (group 1, like the bin of a scenario).
      << "<geom type='box' group='1' size='" << hx + t << " " << 0.5 * t << " " << hz << "' pos='0 "
      << hy + 0.5 * t << " " << hz << "'/>"
      << "<geom type='box' group='1' size='" << hx + t << " " << 0.5 * t << " " << hz << "' pos='0 "
      << -hy - 0.5 * t << " " << hz << "'/>"
      << "<geom type='box' group='1' size='" << 0.5 * t << " " << hy << " " << hz << "' pos='"
      << hx + 0.5 * t << " 0 " << hz << "'/>"
      << "<geom type='box' group='1' size='" << 0.5 * t << " " << hy << " " << hz << "' pos='"
      << -hx - 0.5 * t << " 0 " << hz
      << "'/>"
      // The plate: its top at `height`, filling the bin.
      << "<geom type='box' group='1' size='" << hx << " " << hy << " 0.005' pos='0 0 "
      << height - 0.005 << "'/>"
      << "</worldbody></mujoco>";
  return xml.str();
}

// Accumulates errors of one set of points.
struct Accumulator {
  int requests = 0, returns = 0, points = 0;
  double sq_z = 0, sq_xy = 0, sum_z = 0, max_z = 0;
  double exp_z = 0, exp_xy = 0, q_z = 0, q_xy = 0, centroid = 0;
  void Add(const LaserMeasurement& m, const ExpectedPrecision& ex) {
    const core::Vec3 e = m.p_WS - m.truth_W;
    sq_z += e.z() * e.z();
    sq_xy += 0.5 * e.head<2>().squaredNorm();
    sum_z += e.z();
    max_z = std::max(max_z, std::abs(e.z()));
    exp_z += ex.sigma_z * ex.sigma_z;
    exp_xy += ex.sigma_xy * ex.sigma_xy;
    q_z += ex.sigma_z_quantisation * ex.sigma_z_quantisation;
    q_xy += ex.sigma_xy_quantisation * ex.sigma_xy_quantisation;
    centroid += ex.mean_centroid_error * ex.mean_centroid_error;
    ++points;
  }
  void Merge(const Accumulator& a) {
    requests += a.requests, returns += a.returns, points += a.points;
    sq_z += a.sq_z, sq_xy += a.sq_xy, sum_z += a.sum_z, max_z = std::max(max_z, a.max_z);
    exp_z += a.exp_z, exp_xy += a.exp_xy, q_z += a.q_z, q_xy += a.q_xy;
    centroid += a.centroid;
  }
  FlatTargetLevel Level(double height) const {
    FlatTargetLevel l;
    l.height = height;
    l.requests = requests;
    l.returns = returns;
    l.points = points;
    if (points == 0) return l;
    const double n = points;
    l.sigma_z = std::sqrt(sq_z / n);
    l.sigma_xy = std::sqrt(sq_xy / n);
    l.mean_z_error = sum_z / n;
    l.max_abs_z_error = max_z;
    l.expected_sigma_z = std::sqrt(exp_z / n);
    l.expected_sigma_xy = std::sqrt(exp_xy / n);
    l.quantisation_sigma_z = std::sqrt(q_z / n);
    l.quantisation_sigma_xy = std::sqrt(q_xy / n);
    l.mean_centroid_error_diodes = std::sqrt(centroid / n);
    return l;
  }
};

}  // namespace

FlatTargetResult MeasureFlatTargets(const SensorDef& def, const FlatTargetOptions& options) {
  core::ThrowUnless(
      options.grid >= 1 && options.grid <= 1000,
      "sensor-precision: grid must be in [1, 1000], got " + std::to_string(options.grid));
  core::ThrowUnless(2 * options.margin < std::min(options.inner_x, options.inner_y),
                    "sensor-precision: margin leaves no area to measure");
  FlatTargetResult result;
  Accumulator all;
  for (size_t level = 0; level < options.heights.size(); ++level) {
    const double height = options.heights[level];
    core::ThrowUnless(height >= 0.0 && height <= options.wall_height + 1.0,
                      "sensor-precision: plate height outside the bin: " + std::to_string(height));
    const SensorScene scene = CompileSensorScene(PlateScene(options, height));
    LaserSensor sensor(*scene.model, *scene.data, def, Mix(options.seed, level));
    sensor.set_recording(options.record_points);
    Accumulator acc;
    const double x0 = -0.5 * options.inner_x + options.margin;
    const double y0 = -0.5 * options.inner_y + options.margin;
    const int n = options.grid;
    const double dx = n > 1 ? (options.inner_x - 2 * options.margin) / (n - 1) : 0.0;
    const double dy = n > 1 ? (options.inner_y - 2 * options.margin) / (n - 1) : 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        // Aim so that the beam meets the plate (not the aim plane) at the grid point.
        const core::Vec2 on_plate(n > 1 ? x0 + i * dx : 0.0, n > 1 ? y0 + j * dy : 0.0);
        const core::Vec3 pivot = def.laser_pivot;
        const double s = (pivot.z() - def.aim_height) / (pivot.z() - height);
        const core::Vec2 aim = pivot.head<2>() + s * (on_plate - pivot.head<2>());
        const LaserMeasurement m = sensor.MeasureDetailed(aim);
        ++acc.requests;
        if (m.status != LaserStatus::kOk) continue;
        ++acc.returns;
        if (m.cameras_used < m.camera_count) continue;
        const ExpectedPrecision ex = ExpectedPrecisionAt(sensor, m.truth_W);
        if (!ex.valid) continue;
        acc.Add(m, ex);
      }
    }
    result.levels.push_back(acc.Level(height));
    all.Merge(acc);
    const LaserStats& s = sensor.stats();
    result.stats.points += s.points;
    result.stats.returns += s.returns;
    for (size_t k = 0; k < s.by_status.size(); ++k) result.stats.by_status[k] += s.by_status[k];
    result.stats.reduced_returns += s.reduced_returns;
    result.stats.sensor_time += s.sensor_time;
    result.stats.slew_time += s.slew_time;
    result.points.insert(result.points.end(), sensor.recorded().begin(), sensor.recorded().end());
  }
  result.overall = all.Level(std::numeric_limits<double>::quiet_NaN());
  return result;
}

}  // namespace binpick::sim
