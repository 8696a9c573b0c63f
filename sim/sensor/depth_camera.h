// A simulated dense depth camera over the bin: one ray per pixel cast into the MuJoCo
// scene (the parts, the bin and its floor; not the gripper, not the table), then the
// noise model of sim::DepthNoiseDef (scenario.h): a per-frame gamma factor, correlated and
// per-pixel Gaussian noise, no returns at grazing incidence and, at random, on depth
// edges.
//
// Geometry: core/depth_image.h (OpenCV pinhole, depth = z along the optical axis, 0 = no
// return); the pose comes from DepthCameraDef (position, look_at, right).
// Cost: one frame costs DepthCameraDef::frame_time of sensor time and counts as
// width * height points (307,200 at 640 x 480) against the laser's point-by-point count.
// Ray casting uses sim::RayScene (its results equal mj_ray's for the same geoms) with one
// broad phase per 8 x 8 pixel tile.
// Determinism: the noise of pixel i of a frame depends only on (seed, i); the same state
// and seed give bit-identical frames. Thread safety: Capture is const and keeps no state;
// one DepthCamera may serve several threads, each with its own mjData.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/depth/depth_image.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {

/// Stream of a trial's depth frame of its settled pile: TrialStreamSeed(seed, index,
/// kDepthCameraStream) (sim/silhouette_trial.h); `binpick capture` uses it.
inline constexpr std::uint64_t kDepthCameraStream = 3;

/// One captured frame and what it cost.
struct DepthFrame {
  core::DepthImage image;     ///< with noise (what the camera returns).
  std::int64_t points = 0;    ///< width * height: pixels measured.
  double sensing_time_s = 0;  ///< sensor time: DepthCameraDef::frame_time.
  double wall_time_s = 0;     ///< wall-clock time of the simulation of the frame.
  double gamma_factor = 1.0;  ///< this frame's multiplicative factor g.
  int dropped_incidence = 0;  ///< returns lost at grazing incidence.
  int dropped_edges = 0;      ///< returns lost on depth edges.
};

/// The camera's pose X_WC (OpenCV axes: z towards look_at, x along `right` projected
/// orthogonal to z, y = z x x). def must be valid (as ParseScenario checks).
Eigen::Isometry3d DepthCameraPose(const DepthCameraDef& def);

/// The intrinsics of def.
core::CameraIntrinsics DepthCameraIntrinsics(const DepthCameraDef& def);

/// Applies the noise model to a noise-free image in place (see DepthNoiseDef). Surface
/// normals for the incidence test come from the noise-free image's neighbouring points.
/// Fills frame statistics when `frame` is not null.
void ApplyDepthNoise(const DepthNoiseDef& noise, std::uint64_t seed, core::DepthImage* image,
                     DepthFrame* frame = nullptr);

class DepthCamera {
 public:
  /// `model` must outlive the camera. It sees the geoms of groups kPartGeomGroup and
  /// kBinGeomGroup (parts, bin walls, floor) except the table ("table_top", if present)
  /// and the geoms of `exclude_bodies`.
  DepthCamera(const mjModel& model, DepthCameraDef def, std::vector<int> exclude_bodies = {});

  /// The noise-free depth image of `data` (after mj_kinematics or mj_forward).
  core::DepthImage CaptureIdeal(const mjData& data) const;

  /// A frame with noise from `seed`.
  DepthFrame Capture(const mjData& data, std::uint64_t seed) const;

  const DepthCameraDef& def() const { return def_; }

 private:
  const mjModel& model_;
  DepthCameraDef def_;
  std::vector<int> exclude_bodies_;
  std::vector<int> exclude_geoms_;
};

}  // namespace binpick::sim
