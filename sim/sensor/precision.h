// Analytic precision of the laser sensor, derived from the geometry and the diode model
// only (no simulation): the check the simulated precision is compared against.
//
// Per camera: the spot's line image is the projection of a uniformly lit disc of diameter
// spot_diameter (a semicircle profile of width w = spot_diameter * f / D diodes, f the
// focal length in diodes, D the distance), blurred by the optics. The intensity-weighted
// centroid over the diodes, quantised to 1/interpolation_steps diode, errs by an amount
// that depends on where the image falls on a diode (its sub-diode phase): for an image
// narrower than a diode the centroid "locks" to diode centres. CentroidRmsError averages
// that error over a uniform phase. Photon and readout noise are left out: at the default
// signal they move the centroid by < 1e-3 diode, against ~0.1 diode from the phase.
// The point's covariance then follows from linearising each camera's coordinate s_c(p):
// C = (sum_c grad s_c grad s_c^T / sigma_c^2)^-1.
#pragma once

#include <Eigen/Core>

#include "sim/sensor/laser_sensor.h"

namespace binpick::sim {

/// RMS error (diodes) of the quantised centroid of a disc's line image of width `width`
/// diodes, Gaussian optics blur `blur` (sigma, diodes), output step 1/steps, averaged over
/// `phases` uniformly spaced sub-diode positions.
double CentroidRmsError(double width, double blur, int steps, int phases = 1000);

/// Expected precision at a surface point seen by every camera.
struct ExpectedPrecision {
  bool valid = false;                ///< false if fewer than 3 cameras have p in their field
  Eigen::Matrix3d covariance;        ///< of the measured point, m^2
  double sigma_z = 0.0;              ///< m
  double sigma_xy = 0.0;             ///< m, per horizontal axis: sqrt((Cxx + Cyy) / 2)
  double mean_centroid_error = 0.0;  ///< diodes, RMS over cameras
  /// The same with the centroid error of quantisation alone, 1/(steps sqrt 12) diode (an
  /// image several diodes wide, no pixel locking).
  double sigma_z_quantisation = 0.0;
  double sigma_xy_quantisation = 0.0;
};

/// Analytic precision of `sensor` at the world point `p_W` (a point on a surface facing
/// up; occlusion is not considered).
ExpectedPrecision ExpectedPrecisionAt(const LaserSensor& sensor, const core::Vec3& p_W);

}  // namespace binpick::sim
