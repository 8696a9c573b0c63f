// Ray casting for the laser sensor with a broad phase. MuJoCo 2.2.2's mj_ray tests every
// geom (and every triangle of every mesh) for every ray; the sensor casts ~30 rays per
// measurement, nearly all within a millimetre-thin bundle. RayScene keeps each geom's
// world bounding sphere (geom_xpos, geom_rbound) and, per mesh, a bounding-volume
// hierarchy of its triangles in the mesh frame. Candidates() selects, once per bundle (a
// segment fattened by a radius), the geoms and mesh triangles the bundle can touch; the
// bundle's rays are then tested against those only: MuJoCo's exact tests for primitives
// (mju_rayGeom) and height fields (mj_rayHfield), a ray-triangle test for mesh triangles.
// Results equal mj_ray's for the same visible geoms (distances to rounding).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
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

/// What a ray bundle may hit: whole geoms (primitives, planes, height fields) and, for
/// meshes, the triangles near the bundle. Filled by RayScene::Candidates; reusable.
struct RayCandidates {
  struct MeshTriangles {
    int geom;
    int mesh_slot;     // index into the scene's mesh BVHs
    int first, count;  // range in `triangles`
  };
  std::vector<int> geoms;
  std::vector<MeshTriangles> meshes;
  std::vector<int> triangles;  // triangle indices of the mesh, grouped per MeshTriangles
  void Clear() {
    geoms.clear();
    meshes.clear();
    triangles.clear();
  }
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

  /// Collects the geoms whose bounding sphere comes within `radius` of the segment
  /// origin + t * dir, t in [0, max_distance] (`dir` a unit vector), and of those that are
  /// meshes the triangles whose bounding boxes do. Planes and height fields always come.
  /// Every ray lying within `radius` of that segment is then answered exactly by
  /// CastAmong/AnyHitAmong over the candidates.
  void Candidates(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double radius,
                  double max_distance, RayCandidates& candidates) const;

  /// Nearest hit of the ray among `candidates` with distance <= max_distance.
  RayHit CastAmong(const RayCandidates& candidates, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& dir, double max_distance) const;

  /// True if any of `candidates` is hit with distance in [0, max_distance].
  bool AnyHitAmong(const RayCandidates& candidates, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& dir, double max_distance) const;

  /// Nearest hit among all visible geoms (broad phase + exact test of one ray).
  RayHit Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_distance) const;

  /// Exact distance from MuJoCo's per-geom test (mj_rayMesh for meshes), or -1.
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
    bool always;    // plane or height field: no bounding sphere test
    int mesh_slot;  // >= 0 for meshes: index into meshes_
    Eigen::Vector3d center;
    double radius;
    Eigen::Vector3d half_extent;  // box in the geom frame (primitives)
  };
  // Triangles of one mesh in its frame and a binary BVH over them (leaves <= 4 triangles).
  struct MeshBvh {
    struct Node {
      Eigen::Vector3d lo, hi;
      int left = -1, right = -1;  // children; -1 for leaves
      int first = 0, count = 0;   // leaf: range in `order`
    };
    std::vector<Eigen::Vector3d> a, b, c;  // triangle corners
    std::vector<int> order;
    std::vector<Node> nodes;
  };
  static MeshBvh BuildBvh(const mjModel& model, int mesh);
  double MeshTriangleDistance(const MeshBvh& bvh, int triangle, const Eigen::Vector3d& o,
                              const Eigen::Vector3d& d) const;
  // Ray in the frame of geom `geom`.
  void ToLocal(int geom, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
               Eigen::Vector3d& lo, Eigen::Vector3d& ld) const;
  const mjModel& model_;
  const mjData& data_;
  RayVisibility visibility_;
  mjtByte geomgroup_[mjNGROUP] = {};
  std::vector<GeomBound> geoms_;
  std::vector<MeshBvh> meshes_;
  mutable RayCandidates scratch_;
  mutable std::vector<int> stack_;
};

}  // namespace binpick::sim
