// One complete pick trial of the paper's cell: settle a pile, extract the topmost part's
// silhouette with the simulated laser sensor (break-point following), plan and rank
// grasps, check the fingers' landing zones with a few more measurements, execute the best
// admissible grasp, and record how it ended.
//
// Paired design: the pile, the silhouette and the grasps are shared by every ranking
// criterion; each criterion then ranks, checks and executes on its own copy of the
// settled pile (its landing measurements use their own noise stream).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/breakpoint_follower.h"
#include "core/grasp.h"
#include "core/ranking.h"
#include "sim/gripper_model.h"
#include "sim/mujoco_handles.h"
#include "sim/pick_execution.h"
#include "sim/pick_outcome.h"
#include "sim/pile.h"
#include "sim/scenario.h"
#include "sim/scene.h"

namespace binpick::sim {

/// Parts tried per pick: when the topmost part has no stable grasp whose landing zones
/// are free, the search runs again with it excluded, as a real cell would.
inline constexpr int kMaxPartsTried = 3;

/// Grasps whose landing zones are measured per part, best first, before moving on to the
/// next part (grasps ruled out by known geometry, e.g. the bin wall, do not count).
inline constexpr int kMaxGraspsTried = 5;

/// How one criterion's pick ended.
struct PickTrialResult {
  std::string criterion;
  PickOutcome outcome = PickOutcome::kPhysicsFailure;
  std::string detail;  ///< one line: why this outcome.
  /// The pile's status ("settled", "not_settled", "exploded", "lost_parts").
  std::string pile_status;
  /// The executed grasp (with this criterion's score), if one was executed.
  std::optional<core::Grasp> grasp;
  int grasps_found = 0;    ///< stable grasps on the silhouette.
  int grasps_skipped = 0;  ///< rejected (bin wall, landing zones) before the executed one.
  int parts_tried = 0;     ///< silhouettes extracted for this pick (the topmost part first).
  /// The measured heights around the executed grasp: the part's top (highest reading at
  /// its centre and contacts) and the highest point of its landing zones (world z, m).
  double part_top_z = 0.0;
  double landing_max_z = 0.0;
  /// The lowest height measured just inside the two contacts: the fingertips descend
  /// insertion_depth below it (world z, m).
  double grip_z = 0.0;
  int target_part = -1;      ///< index into Scene::parts() of the intended part, -1 if none.
  std::string target_model;  ///< its workpiece model's name, "" if none.
  /// The silhouette search's origin (the highest random point), world frame; NaN if none.
  Eigen::Vector3d origin_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::optional<PickResult> execution;  ///< the physical pick, if one ran.
  std::int64_t points = 0;              ///< range measurements: silhouette + checks.
  double sensing_time_s = 0.0;          ///< simulated sensor time of those points.
  double planning_time_s = 0.0;         ///< wall-clock planning + ranking time.
  double simulated_time_s = 0.0;        ///< sensor time + simulated pick time.
  double wall_time_s = 0.0;             ///< wall-clock time of the whole trial / criteria.
};

/// Runs trials on one thread: owns the compiled scene (with the gripper and the table)
/// and a working mjData.
class PickTrial {
 public:
  /// Builds the scene of `scenario` with the gripper of scenario.gripper. Throws
  /// core::InputError for bad workpieces, MujocoError if MuJoCo rejects the model.
  explicit PickTrial(const Scenario& scenario);

  /// Trial `index` of a run with master `seed`: one result per criterion, in order.
  /// Throws core::InputError for an unknown criterion name.
  std::vector<PickTrialResult> Run(std::uint64_t seed, std::int64_t index,
                                   const std::vector<std::string>& criteria);

  /// One pick with `criterion` from the settled state `data` (a pile, or what an earlier
  /// pick left: the hand anywhere, parts already placed removed by the caller), in place:
  /// `data` ends in the state after the pick. As in Run, the state first runs briefly
  /// under the pick physics; sensing, checks and execution are as in Run; every random
  /// stream derives from `stream_seed`. Throws core::InputError for an
  /// unknown criterion name. `data` must belong to scene().model().
  PickTrialResult PickFrom(mjData* data, std::uint64_t stream_seed, const std::string& criterion);

  /// The pile of trial `index` as a pick senses it: GeneratePile, then kResettleTime under
  /// the pick physics (physics.pick), ground truth from that state. A blow-up in either
  /// phase is status kExploded with the reason in detail.
  PileResult SettledPile(std::uint64_t seed, std::int64_t index);

  const Scene& scene() const { return scene_; }

 private:
  /// Runs the settled pile kResettleTime under the pick physics (in place); the reason
  /// if it blew up, else "".
  std::string Resettle(mjData* pile);
  struct Sensed;
  Sensed Sense(const mjData& state, std::uint64_t sensor_seed, std::uint64_t search_seed,
               const std::vector<core::SearchRegion::Disc>& excluded) const;
  static std::vector<core::SearchRegion::Disc> Exclusions(const std::vector<Sensed>& parts);
  /// Part k of a pick, sensed on demand after parts 0..k-1 (which its search excludes);
  /// `stream` maps a stream number to its seed.
  const Sensed& SensePart(const mjData& state,
                          const std::function<std::uint64_t(std::uint64_t)>& stream, int k,
                          std::vector<Sensed>* parts) const;
  /// Adds one part's points and times; sets origin, target and the no_workpiece /
  /// no_grasp outcomes.
  void Record(const Sensed& sensed, PickTrialResult* result) const;
  /// Tries the parts sensed_at(0), sensed_at(1), ... (at most kMaxPartsTried) until a
  /// grasp is executed on `data` (after prepare()); true if one was.
  bool PickOnParts(const std::function<const Sensed&(int)>& sensed_at,
                   const core::Criterion& criterion,
                   const std::function<std::uint64_t(int)>& check_seed,
                   const std::function<void()>& prepare, mjData* data, PickTrialResult* result);
  void RankCheckExecute(const Sensed& sensed, const core::Criterion& criterion,
                        std::uint64_t check_seed, mjData* data, PickTrialResult* result);

  Scene scene_;
  /// The scene's model with the solver settings of physics.pick (same sizes, so the
  /// settled pile's mjData runs on it unchanged).
  ModelPtr pick_model_;
  GripperIds ids_;
  DataPtr work_;
};

/// The record `binpick pick` prints: outcome, slip, points, times, the grasp, details.
nlohmann::ordered_json PickTrialResultToJson(const PickTrialResult& result);

}  // namespace binpick::sim
