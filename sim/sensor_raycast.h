// Ray casting for the laser sensor with a broad phase. MuJoCo 2.2.2's mj_ray tests every
// geom (and every triangle of every mesh) for every ray; the sensor casts ~30 rays per
// measurement, nearly all within a millimetre-thin bundle. RayScene keeps each geom's
// world bounding sphere (geom_xpos, geom_rbound), selects the candidates of a bundle once,
// and runs MuJoCo's exact per-geom tests (mju_rayGeom, mj_rayMesh, mj_rayHfield) on those
// candidates only. Results equal mj_ray's for the same visible geoms.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

namespace binpick::sim {

/// Which geoms a RayScene sees.
struct RayVisibility {
  /// Geom groups seen (0..5). A geom of another group is ignored, planes included (unlike
  /// mj_ray in 2.2.2, which always sees planes and height fields).
  std::vector<int> groups = {0, 1, 2};
  /// Bodies whose geoms are ignored (e.g. the gripper).
  std::vector<int> exclude_bodies;
};

/// A ray hit: distance along the unit direction (metres) and the geom, or geom = -1.
struct RayHit {
  double distance = -1.0;
  int geom = -1;
  bool Hit() const { return geom >= 0; }
};

/// Broad phase over a model's geoms at one mjData state. Thread safety: the model and data
/// are read only; one RayScene may be used from one thread at a time (scratch lists), or
/// copied per thread. The model and data must outlive it.
class RayScene {
 public:
  /// `data` must have current geom_xpos/geom_xmat (after mj_kinematics or mj_forward).
  /// Invisible geoms are skipped as mj_ray does (rgba alpha 0, of geom or material).
  RayScene(const mjModel& model, const mjData& data, RayVisibility visibility);

  /// Re-reads geom positions (call after `data` changed).
  void Update();

  /// Collects into `candidates` the geoms whose bounding sphere comes within `radius` of
  /// the segment origin + t * dir, t in [0, max_distance] (`dir` a unit vector). Planes
  /// and height fields are always candidates.
  void Candidates(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double radius,
                  double max_distance, std::vector<int>& candidates) const;

  /// Nearest hit of the ray among `candidates` with distance <= max_distance.
  RayHit CastAmong(const std::vector<int>& candidates, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& dir, double max_distance) const;

  /// True if any of `candidates` is hit with distance in [0, max_distance].
  bool AnyHitAmong(const std::vector<int>& candidates, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& dir, double max_distance) const;

  /// Nearest hit among all visible geoms (broad phase + exact test of one ray).
  RayHit Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_distance) const;

  /// Exact distance from MuJoCo's per-geom test, or -1.
  double GeomDistance(int geom, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

  /// The same visibility as an mj_ray geomgroup array (for comparisons with mj_ray).
  const mjtByte* geomgroup() const { return geomgroup_; }
  const mjModel& model() const { return model_; }
  const mjData& data() const { return data_; }
  /// Visible geoms taken into account.
  int VisibleGeomCount() const { return static_cast<int>(geoms_.size()); }
  /// Total triangles of the visible mesh geoms.
  long long VisibleTriangleCount() const;

 private:
  struct GeomBound {
    int id;
    bool always;  // plane or height field: no bounding sphere test
    Eigen::Vector3d center;
    double radius;
  };
  const mjModel& model_;
  const mjData& data_;
  RayVisibility visibility_;
  mjtByte geomgroup_[mjNGROUP] = {};
  std::vector<GeomBound> geoms_;
  mutable std::vector<int> scratch_;
};

}  // namespace binpick::sim
