// Records a pick trial for a 3D replay: the poses of every moving body (parts, hand,
// fingers) over time, at about `fps` frames per simulated second, with each phase's first
// frame; the laser points in the order measured and the silhouettes; each criterion's
// ranked grasps; and, once, the geometry of every geom (meshes once per mesh, simplified
// when large). eval/report/replay_html.h writes it as a self-contained viewer.
//
// A ReplayRecorder is a PickTrialObserver: set it on a PickTrial (set_observer) for the
// trials to record; it changes nothing the trial computes. Off (no observer), a trial
// pays one null-pointer test per step.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/step_observer.h"

namespace binpick::sim {

/// Meshes with more faces than this are simplified (vertex clustering) for the replay.
inline constexpr int kReplayMaxMeshFaces = 2000;

/// A triangle mesh in its mesh frame: xyz per vertex, three vertex indices per face.
struct ReplayMesh {
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces;
};

/// One geom, posed in its body's frame. `type` is MuJoCo's mjtGeom; size as geom_size.
struct ReplayGeom {
  int body = 0;  ///< index into ReplayScene::bodies.
  int type = 0;
  int mesh = -1;  ///< index into ReplayScene::meshes for mesh geoms, else -1.
  int group = 0;
  std::array<float, 3> size{}, pos{};
  std::array<float, 4> quat{}, rgba{};
};

/// The geometry of the scene, once per trial.
struct ReplayScene {
  std::vector<std::string> bodies;  ///< the moving bodies, named (pose order of frames).
  /// Geoms of moving bodies are posed in their body's frame; the others (bin, ground,
  /// table) have body -1 and are posed in the world frame.
  std::vector<ReplayGeom> geoms;
  std::vector<ReplayMesh> meshes;
};

/// Frames of one timeline: the pile's settling ("") or one criterion's picks.
struct ReplayTrack {
  /// Per frame: simulated seconds since the track's first step.
  std::vector<float> times;
  /// Per frame, per body of ReplayScene::bodies: x y z qw qx qy qz (world frame).
  std::vector<float> poses;
  /// Phases in order: name and first frame.
  std::vector<std::pair<std::string, int>> phases;
  int frames() const { return static_cast<int>(times.size()); }
};

/// One part the sensor traced (k = 0: the topmost).
struct ReplayPart {
  int k = 0;
  std::vector<float> points;        ///< xyz of every measurement that returned, in order.
  std::vector<std::uint8_t> kinds;  ///< core::MeasurementKind of each point.
  int misses = 0;                   ///< measurements without a return.
  double sensor_time = 0.0;         ///< simulated seconds of the measurements.
  double top_z = 0.0;               ///< the search's origin height (world z).
  core::Silhouette silhouette;      ///< normalised, world xy.
};

struct Replay {
  double fps = 30.0;
  ReplayScene scene;
  ReplayTrack pile;                           ///< settle.
  std::map<std::string, ReplayTrack> picks;   ///< per criterion: approach ... place.
  std::vector<ReplayPart> parts;              ///< in the order sensed.
  /// Per criterion: the ranked grasps of each part it ranked (part k, best first).
  std::map<std::string, std::vector<std::pair<int, std::vector<core::Grasp>>>> ranked;
};

class ReplayRecorder : public PickTrialObserver {
 public:
  /// `model`: the trial's scene model (PickTrial::scene().model()); it must outlive the
  /// recorder. Throws std::invalid_argument for fps outside (0, 1000].
  explicit ReplayRecorder(const mjModel& model, double fps = 30.0);
  ~ReplayRecorder() override;

  /// Starts a new recording (the next trial).
  void Begin();
  const Replay& replay() const { return replay_; }

  void OnPart(int k, const SensedPart& part) override;
  void OnRanked(const std::string& criterion, int k,
                const std::vector<core::Grasp>& ranked) override;
  StepObserver* StepsOf(const std::string& criterion) override;

  /// Grasps kept per ranking.
  static constexpr size_t kMaxGrasps = 10;

 private:
  class Track;
  const mjModel& model_;
  Replay replay_;
  std::vector<int> moving_;  ///< body ids of ReplayScene::bodies.
  std::map<std::string, std::unique_ptr<Track>> tracks_;
};

/// The geometry of `model` for a replay (meshes simplified above kReplayMaxMeshFaces);
/// `moving` receives the ids of the bodies that move (not welded to the world).
ReplayScene ReplaySceneOf(const mjModel& model, std::vector<int>* moving);

/// Vertex clustering on a grid fine enough that at most about `max_faces` faces remain;
/// faces that collapse are dropped. Returns `mesh` itself when it is small enough.
ReplayMesh SimplifyMesh(const ReplayMesh& mesh, int max_faces);

}  // namespace binpick::sim
