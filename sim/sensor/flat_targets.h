// Flat-target precision study of the laser sensor (`binpick sensor-precision`): horizontal
// plates at several heights inside the bin, a grid of measurements across each, errors
// against the ray-cast ground truth, and the analytic expectation at the same points.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/sensor/laser_sensor.h"
#include "sim/sensor/sensor_def.h"

namespace binpick::sim {

struct FlatTargetOptions {
  double inner_x = 0.75;  ///< bin inner size, m
  double inner_y = 0.75;
  double wall_height = 0.75;  ///< bin walls (they can hide the spot from a camera), m
  double wall_thickness = 0.02;
  std::vector<double> heights = {0.0, 0.375, 0.75};  ///< plate tops, m above the floor
  int grid = 15;                                     ///< grid x grid aims per plate
  double margin = 0.02;                              ///< aims keep this far from the walls, m
  std::uint64_t seed = 1;
  bool record_points = false;  ///< keep every returned point (PLY export)
};

/// Errors at one plate height (or over all, `height` NaN). sigma_* are RMS errors about
/// the ground truth over the returns seen by every camera; expected_* are the RMS of the
/// analytic sigma at the same points (sensor_precision.h).
struct FlatTargetLevel {
  double height = 0.0;
  int requests = 0;
  int returns = 0;
  int points = 0;  ///< returns seen by every camera: the points the sigmas use
  double sigma_z = 0.0, sigma_xy = 0.0;
  double mean_z_error = 0.0, max_abs_z_error = 0.0;
  double expected_sigma_z = 0.0, expected_sigma_xy = 0.0;
  double quantisation_sigma_z = 0.0, quantisation_sigma_xy = 0.0;
  double mean_centroid_error_diodes = 0.0;  ///< analytic RMS centroid error
};

struct FlatTargetResult {
  std::vector<FlatTargetLevel> levels;
  FlatTargetLevel overall;
  LaserStats stats;  ///< summed over the plates
  std::vector<RecordedPoint> points;
};

/// Builds one scene per plate (bin walls + plate), measures the grid with a LaserSensor
/// seeded from (seed, plate index), and compares. Throws core::InputError for options out
/// of range (grid < 1, heights outside [0, wall_height + 1]).
FlatTargetResult MeasureFlatTargets(const SensorDef& def, const FlatTargetOptions& options);

}  // namespace binpick::sim
