// The simulated laser-spot range sensor of the paper (section I): a laser deflected by two
// galvanometer mirrors lights one spot; line-array cameras each read one coordinate of
// the spot's image, i.e. one plane through the camera containing the spot; the planes
// meet at the measured point.
//
// One measurement at a requested (x, y):
//  1. mirror angles aiming the beam from the pivot through (x, y, aim_height);
//  2. the spot (diameter spot_diameter) as spot_rays parallel sub-rays cast into the scene,
//     so that a spot on an edge splits between surfaces (mixed returns);
//  3. per sub-spot and camera: an occlusion ray towards the camera's optical centre, the
//     Lambertian signal (cos of the view angle / distance^2), the sub-spot image (a box of
//     the sub-spot's projected width, optionally blurred by the optics) integrated over
//     the diodes, photon and readout noise, saturation;
//  4. per camera: the significantly lit diodes (threshold), their intensity-weighted
//     centroid quantised to 1/interpolation_steps diode, and the plane it defines;
//  5. the least-squares intersection of the planes (plus the beam line when only two
//     cameras see the spot, or always in beam_triangulation mode).
// No return when the aim is outside the mirrors' range, the beam hits nothing, or fewer
// than min_cameras cameras see a strong enough spot.
//
// Frames and units: world frame W (z up), metres, seconds, radians. Mirror angles are
// mechanical (the beam turns by twice the mirror angle).
// Thread safety: reads a const mjModel and a const mjData (after mj_kinematics); keeps
// its own scratch, noise stream and statistics: one LaserSensor per thread.
// Determinism: the noise of measurement k comes from splitmix64(seed, k); the same seed and
// the same sequence of requests give bit-identical results.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/silhouette/range_sensor.h"
#include "sim/sensor/sensor_def.h"
#include "sim/sensor/raycast.h"

namespace binpick::sim {

/// Outcome of one measurement. Every value but kOk is a "no return".
enum class LaserStatus {
  kOk,
  kOutOfField,     ///< the aim needs a mirror angle beyond max_mirror_angle
  kNoHit,          ///< the beam hits nothing within max_range
  kTooFewCameras,  ///< fewer than min_cameras cameras see the spot (occlusion, field)
  kWeakSignal,     ///< the cameras that see it get too little light
  kIllConditioned  ///< the cameras' planes do not fix a point
};
/// "ok", "out_of_field", "no_hit", "too_few_cameras", "weak_signal", "ill_conditioned".
const char* LaserStatusName(LaserStatus status);

/// Mechanical angles of the two galvanometer mirrors (radians).
struct MirrorAngles {
  double x = 0.0;  ///< turns the beam in the x-z plane (by 2x)
  double y = 0.0;  ///< then out of it, towards y (by 2y)
};

constexpr int kMaxCameras = 16;

/// One camera's view of one measurement.
struct CameraReading {
  int visible_sub_spots = 0;     ///< sub-spots with a free line of sight and inside the field
  double signal = 0.0;           ///< charge of the significantly lit diodes, electrons
  bool used = false;             ///< reading entered the triangulation
  double coordinate = 0.0;       ///< quantised centroid, diodes (0 = array start)
  double true_coordinate = 0.0;  ///< noise-free image of the central sub-ray, diodes
};

/// Everything about one measurement (Measure returns only `p_WS`).
struct LaserMeasurement {
  LaserStatus status = LaserStatus::kNoHit;
  core::Vec2 target_W = core::Vec2::Zero();
  MirrorAngles mirrors;
  core::Vec3 beam_origin_W = core::Vec3::Zero();  ///< the mirror pivot
  core::Vec3 beam_dir_W = core::Vec3::Zero();     ///< unit
  /// The measured point (valid when status == kOk).
  core::Vec3 p_WS = core::Vec3::Zero();
  /// Ground truth: where the central sub-ray hits the scene, and the geom (-1: none).
  core::Vec3 truth_W = core::Vec3::Zero();
  int truth_geom = -1;
  int sub_rays_hit = 0;        ///< sub-rays that hit something
  int distinct_geoms_hit = 0;  ///< > 1: the spot is split between geoms
  /// Largest minus smallest sub-ray hit distance along the beam, m. On a flat surface it is
  /// spot_diameter * tan(tilt); much more means the spot straddles a step (mixed return).
  double depth_spread = 0.0;
  int cameras_used = 0;
  int camera_count = 0;
  std::array<CameraReading, kMaxCameras> cameras{};
  double time = 0.0;  ///< sensor time of this point, s (point time + slew)
};

/// Accumulated over a run.
struct LaserStats {
  std::int64_t points = 0;                  ///< measurements requested (each costs sensor time)
  std::int64_t returns = 0;                 ///< status kOk
  std::array<std::int64_t, 6> by_status{};  ///< indexed by LaserStatus
  std::int64_t reduced_returns = 0;         ///< returns seen by fewer cameras than exist
  double sensor_time = 0.0;                 ///< s: point_time per point + galvanometer slew
  double slew_time = 0.0;                   ///< s, part of sensor_time
};

/// A returned point kept for export (see eval/ply_writer.h).
struct RecordedPoint {
  core::Vec3 p_WS = core::Vec3::Zero();
  core::Vec2 target_W = core::Vec2::Zero();
  int cameras_used = 0;
  double depth_spread = 0.0;  ///< see LaserMeasurement::depth_spread
};

class LaserSensor : public core::RangeSensor {
 public:
  /// `data` must be after mj_kinematics (or mj_forward) and stay unchanged while measuring
  /// (call UpdateScene() after it moves). `exclude_bodies`: bodies the sensor does not see
  /// (e.g. the gripper), in addition to def.visible_geom_groups. `model` and `data` must
  /// outlive the sensor.
  LaserSensor(const mjModel& model, const mjData& data, SensorDef def, std::uint64_t seed,
              std::vector<int> exclude_bodies = {});

  /// core::RangeSensor: the measured point or std::nullopt (no return). Throws
  /// core::InputError for a non-finite target.
  std::optional<core::Vec3> Measure(const core::Vec2& target_W) override;

  /// The same measurement with all details. Counts in stats() like Measure.
  LaserMeasurement MeasureDetailed(const core::Vec2& target_W);

  /// Re-reads geom poses from the mjData (after the scene moved).
  void UpdateScene() { scene_.Update(); }

  const LaserStats& stats() const { return stats_; }
  void ResetStats() { stats_ = LaserStats(); }

  /// Keep every returned point (for PLY export); off by default.
  void set_recording(bool on) { recording_ = on; }
  const std::vector<RecordedPoint>& recorded() const { return recorded_; }
  void ClearRecorded() { recorded_.clear(); }

  const SensorDef& def() const { return def_; }
  const RayScene& scene() const { return scene_; }

  // ---- Geometry, exposed for tests and the precision analysis ----

  /// Mirror angles aiming the beam through (x, y, aim_height).
  MirrorAngles AimMirrors(const core::Vec2& target_W) const;
  /// Unit beam direction for mirror angles (inverse of AimMirrors).
  static core::Vec3 BeamDirection(const MirrorAngles& mirrors);

  /// Continuous (noise-free) image coordinate of world point p on camera i, in diodes
  /// from the array start; the spot is in the field when it lies in [0, diodes].
  double ImageCoordinate(int camera, const core::Vec3& p_W) const;
  /// Focal length of camera i in diode widths.
  double FocalLengthDiodes(int camera) const { return cams_[camera].focal_diodes; }
  /// Unit normal n and offset c of the plane {p : n.p = c} of camera i's reading
  /// `coordinate` (diodes).
  std::pair<core::Vec3, double> ReadingPlane(int camera, double coordinate) const;

 private:
  struct Camera {
    core::Vec3 center, axis, array_dir;  // unit axis and array direction (perpendicular)
    double focal_diodes;
    double half_diodes;
    int diodes;
  };
  struct SubSpot {
    core::Vec3 hit;
    int geom;
    double weight;
  };

  // The beam of one measurement: origin, direction, a basis of its cross-section, and
  // the disc offsets (m) of the sub-rays that hit, in the order of spots_.
  struct Beam {
    core::Vec3 origin, d, e1, e2;
    std::array<Eigen::Vector2d, 64> offsets;
  };

  // The steps of MeasureDetailed, in order. Mirrors and timing; false when out of field.
  bool AimMirrorsAndTime(LaserMeasurement& out);
  // The beam and its sub-rays (spots_, the truth, the depth spread).
  Beam CastSubRays(LaserMeasurement& out);
  // A normal per sub-spot (normals_).
  void FitSubSpotNormals(const Beam& beam, LaserMeasurement& out);
  // Every camera's view and reading; returns the number of cameras that see the spot.
  int ReadCameras(std::uint64_t& rng, LaserMeasurement& out);
  // The measured point from the readings used; the measurement's status.
  LaserStatus Triangulate(const Beam& beam, int cameras_seeing, LaserMeasurement& out);
  // Simulated image on camera `c` of the visible sub-spots; fills `reading`.
  void ImageOnCamera(int c, std::uint64_t& rng, CameraReading& reading);

  SensorDef def_;
  std::uint64_t seed_;
  RayScene scene_;
  std::vector<Camera> cams_;
  std::vector<Eigen::Vector2d> spot_pattern_;  // sub-ray offsets in units of the radius
  std::uint64_t measurement_index_ = 0;
  MirrorAngles last_mirrors_;
  LaserStats stats_;
  bool recording_ = false;
  std::vector<RecordedPoint> recorded_;
  // Scratch reused across measurements.
  RayCandidates candidates_;
  std::vector<SubSpot> spots_;
  std::vector<std::array<bool, kMaxCameras>> visible_;
  std::vector<core::Vec3> normals_;
  std::vector<double> diode_charge_;
};

}  // namespace binpick::sim
