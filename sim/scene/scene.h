// A compiled MuJoCo scene: the bin, and every part of a scenario as a free body made of
// its convex pieces. Built once per scenario; the mjModel is then shared read-only by any
// number of threads, each with its own mjData (MakeData).
//
// Conventions: world z up, bin inner floor at z = 0, bin axis x = y = 0. Geom groups:
// parts kPartGeomGroup, bin and ground kBinGeomGroup; later stages (gripper, table) add
// theirs through SceneExtras. The bin's floor is the ground: a plane at z = 0 (a plane,
// not a box, because MuJoCo gives mesh-plane pairs several contacts but mesh-box pairs
// one). The four walls are boxes standing on it outside the inner rectangle.
// Body names: parts "part<i>" (i = 0..n-1, in scenario order), their geoms
// "part<i>_g<k>", free joints "part<i>_joint"; bin geoms "ground", "bin_wall_xneg",
// "bin_wall_xpos", "bin_wall_yneg", "bin_wall_ypos".
#pragma once

#include <string>
#include <vector>

#include "sim/scene/mujoco_handles.h"
#include "sim/scene/scenario.h"
#include "sim/scene/workpiece.h"

namespace binpick::sim {

inline constexpr int kPartGeomGroup = 0;
inline constexpr int kBinGeomGroup = 1;

/// MJCF fragments added to the generated model (for grippers, tables, cameras). Each is
/// inserted verbatim inside the element named; bodies must not use names starting with
/// "part" or "bin_".
struct SceneExtras {
  std::string asset;      ///< inside <asset>.
  std::string worldbody;  ///< inside <worldbody>.
  std::string actuator;   ///< inside <actuator>.
  std::string equality;   ///< inside <equality>.
  std::string contact;    ///< inside <contact>.
  std::string sensor;     ///< inside <sensor>.
  /// Extra free bodies' worth of contacts/constraints to reserve in the buffers.
  int extra_bodies = 0;
};

/// One part in the scene.
struct ScenePart {
  int workpiece = 0;    ///< index into Scene::workpieces() (= scenario.workpieces index).
  int body_id = -1;     ///< MuJoCo body id.
  int qpos_adr = -1;    ///< first of its 7 free-joint qpos (x y z qw qx qy qz).
  int dof_adr = -1;     ///< first of its 6 dofs (linear, then angular in body frame).
  int first_geom = -1;  ///< its geoms are first_geom .. first_geom + geom_count - 1.
  int geom_count = 0;
};

struct MjcfExport;

class Scene {
 public:
  /// Loads every workpiece of the scenario and compiles the model. Throws
  /// core::InputError for bad meshes/models, MujocoError if MuJoCo rejects the model.
  static Scene Build(const Scenario& scenario, const SceneExtras& extras = {});

  Scene(Scene&&) = default;
  Scene& operator=(Scene&&) = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const mjModel& model() const { return *model_; }
  const Scenario& scenario() const { return scenario_; }
  /// One per scenario.workpieces entry (same index).
  const std::vector<Workpiece>& workpieces() const { return workpieces_; }
  const std::vector<ScenePart>& parts() const { return parts_; }
  /// The MJCF text the model was compiled from, and the mesh files it references.
  const std::string& mjcf() const { return mjcf_; }
  const std::vector<VirtualFile>& mesh_files() const { return mesh_files_; }
  /// Warnings gathered while loading the workpieces (e.g. convex hull used).
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// A fresh mjData at the model's initial state (parts at their qpos0 poses).
  DataPtr MakeData() const;
  /// Puts `data` (made by MakeData) back into the state MakeData gives, without
  /// allocating: a fresh mjData of a heap-sized model costs more to allocate and touch
  /// than the rest of a trial's own work.
  void ResetData(mjData* data) const;

  /// Pose of part i in `data` (after mj_kinematics/mj_forward): X_WP.
  core::Vec3 PartPosition(const mjData& data, int part) const;
  Eigen::Quaterniond PartOrientation(const mjData& data, int part) const;

 private:
  Scene() = default;
  friend MjcfExport ExportMjcf(const Scene& scene, const mjData& data, const std::string& mesh_dir);
  Scenario scenario_;
  SceneExtras extras_;
  std::vector<int> part_workpiece_;
  std::vector<Workpiece> workpieces_;
  std::vector<ScenePart> parts_;
  std::string mjcf_;
  std::vector<VirtualFile> mesh_files_;
  std::vector<std::string> warnings_;
  ModelPtr model_;
};

/// The scene's MJCF as a standalone file set: the model text with every part placed at
/// its pose in `data` (as the bodies' initial poses), and the mesh files it references
/// under `mesh_dir` (relative to the XML file). Opens in `mujoco-simulate`.
struct MjcfExport {
  std::string xml;
  std::vector<VirtualFile> files;  ///< names relative to the XML's folder.
};
MjcfExport ExportMjcf(const Scene& scene, const mjData& data, const std::string& mesh_dir);

}  // namespace binpick::sim
