// Definition of the simulated laser-spot range sensor (paper section I and IV): where the
// galvanometer head and the three line cameras are, the optics of laser and cameras, the
// diode model and noise, and the timing. Filled from the scenario's `sensor` section,
// validated once, then passed by value.
//
// Units: metres, seconds, radians, photoelectrons. World frame: right-handed, z up, the
// floor at z = 0 by default; the vertical line through `laser_pivot` is the sensor axis.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace binpick::sim {

/// One line-array camera. A pinhole at `position` with optical axis towards `look_at`;
/// the cylindrical optics collapse the direction across the array, so the camera reads
/// one coordinate: the angle of the spot about the axis `optical axis x array direction`.
/// A reading therefore defines a plane through `position` containing the lit spot.
struct LineCameraDef {
  /// Optical centre in world coordinates.
  Eigen::Vector3d position = Eigen::Vector3d(0.0, 0.375, 4.0);
  /// Point the optical axis passes through.
  Eigen::Vector3d look_at = Eigen::Vector3d(0.0, 0.0, 0.0);
  /// Direction of the diode array in the world; only its part perpendicular to the
  /// optical axis counts. Zero (the default) means "radial": the horizontal direction from
  /// the sensor axis (vertical through laser_pivot) towards the camera, which makes the
  /// reading depth-sensitive.
  Eigen::Vector3d array_direction = Eigen::Vector3d::Zero();
  /// Number of photodiodes of the array (paper: 1024).
  int diodes = 1024;
  /// Full angular field covered by the array, centred on the optical axis [rad]. The
  /// default (16 degrees) covers a 75 cm bin, floor and rim, from 37.5 cm off the axis
  /// at 4 m with the optical axis on the floor centre.
  double field_of_view = 0.28;
};

/// Everything the sensor model needs. Defaults: the paper's geometry (section IV).
struct SensorDef {
  // --- Laser and galvanometers ---
  /// Pivot of the two galvanometer mirrors (idealised as one point): every beam is the
  /// ray from here through the aimed point. Paper: sensor head 4 m above the floor.
  Eigen::Vector3d laser_pivot = Eigen::Vector3d(0.0, 0.0, 4.0);
  /// Height of the reference plane a requested (x, y) is aimed at (the beam passes
  /// through (x, y, aim_height)). Default: the floor.
  double aim_height = 0.0;
  /// Largest mechanical mirror angle on either axis [rad]; the beam deflection is twice
  /// it. Requests beyond it give no return (status kOutOfField).
  double max_mirror_angle = 0.1;
  /// Laser spot diameter, constant over the bin (paper: 0.7 mm).
  double spot_diameter = 0.0007;
  /// Sub-rays sampling the spot disc (equal-area sunflower pattern; 1 = centre only).
  int spot_rays = 7;
  /// Beam hits farther than this from the pivot are no return.
  double max_range = 10.0;

  // --- Cameras ---
  /// The line cameras (paper: three, within 37.5 cm of the bin axis, at 4 m).
  std::vector<LineCameraDef> cameras = DefaultCameras();

  // --- Diode model and noise ---
  /// Centroid output quantised to 1/interpolation_steps of a diode (paper: 8).
  int interpolation_steps = 8;
  /// Gaussian blur of the camera optics, standard deviation in diodes, added to the
  /// geometric image of the spot. 0: the image is the geometric projection alone.
  double optics_blur_diodes = 0.0;
  /// Photoelectrons collected from the whole spot on a surface facing the camera at
  /// `reference_distance`; scales with 1/distance^2 and the cosine of the view angle.
  double signal_electrons = 2.0e5;
  /// Distance at which `signal_electrons` holds.
  double reference_distance = 3.6;
  /// Diode full well: charges above it are clipped (saturation).
  double full_well_electrons = 1.0e6;
  /// Readout noise per diode, standard deviation in electrons (added to photon noise).
  double readout_noise_electrons = 50.0;
  /// Diodes whose charge is below this many readout sigmas are not "significantly lit".
  double diode_threshold_sigmas = 5.0;
  /// A camera whose total lit charge is below this sees no spot (signal too weak).
  double min_signal_electrons = 2000.0;
  /// Whether photon and readout noise are simulated (quantisation always is).
  bool noise = true;

  // --- Triangulation ---
  /// Fewest cameras that must see the spot. With 3+ the planes alone give the point;
  /// with 2 the line of the two planes is intersected with the known beam line.
  int min_cameras = 2;
  /// Also use the known beam line in the least squares, allowing min_cameras = 1 (the
  /// paper's sensor uses the planes only).
  bool beam_triangulation = false;

  // --- Timing ---
  /// Sensor time per measured point (paper: about 1 ms).
  double point_time = 1.0e-3;
  /// Galvanometer slew: extra time per radian of the larger mechanical mirror step.
  double slew_time_per_radian = 0.01;
  /// Galvanometer settling time added whenever the mirrors move.
  double settle_time = 0.0;

  // --- Scene visibility ---
  /// MuJoCo geom groups the beam and the cameras see (geomgroup of mj_ray); planes and
  /// height fields are always seen (MuJoCo 2.2.2 ignores groups for them).
  std::vector<int> visible_geom_groups = {0, 1, 2};

  static std::vector<LineCameraDef> DefaultCameras();
};

/// Parses the `sensor` section of a scenario. `j` must be an object; every key is
/// optional (default above); unknown keys, wrong types, non-finite numbers and values out
/// of range throw core::InputError "<file>: <json_path>.<key>: <what>, got <value>".
/// Besides the fields above, the key `diodes` (an integer in [8, 2^20]) sets the diodes of
/// every camera (the default three or the given `cameras`), overriding their own
/// `cameras[i].diodes`; SensorDefToJson writes the per-camera values only.
SensorDef ParseSensorDef(const nlohmann::json& j, const std::string& file,
                         const std::string& json_path);

/// The definition as JSON (every key, so a run records the sensor it used). Round-trips
/// through ParseSensorDef.
nlohmann::json SensorDefToJson(const SensorDef& def);

}  // namespace binpick::sim
