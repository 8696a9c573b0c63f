// One complete pick trial of the paper's cell: settle a pile, extract the topmost part's
// silhouette with the simulated laser sensor (break-point following), plan and rank
// grasps, check the fingers' landing zones with a few more measurements, execute the best
// admissible grasp, and record how it ended.
//
// Paired design: the pile, the silhouette and the grasps are shared by every ranking
// criterion; each criterion then ranks, checks and executes on its own copy of the
// settled pile (its landing measurements use their own noise stream).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/grasp.h"
#include "sim/gripper_model.h"
#include "sim/pick_execution.h"
#include "sim/pick_outcome.h"
#include "sim/scenario.h"
#include "sim/scene.h"

namespace binpick::sim {

/// Grasps tried per criterion, best first, before the trial gives up (no_grasp).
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
  int grasps_skipped = 0;  ///< rejected by the landing-zone check before the executed one.
  /// The measured heights that set the descent: the part's top and the highest point of
  /// the landing zones of the executed grasp (world z, m).
  double part_top_z = 0.0;
  double landing_max_z = 0.0;
  int target_part = -1;  ///< index into Scene::parts() of the intended part, -1 if none.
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

  const Scene& scene() const { return scene_; }

 private:
  Scene scene_;
  GripperIds ids_;
  DataPtr work_;
};

/// The record `binpick pick` prints: outcome, slip, points, times, the grasp, details.
nlohmann::ordered_json PickTrialResultToJson(const PickTrialResult& result);

}  // namespace binpick::sim
