// Grasp sources other than the paper's silhouette pipeline: planners that look at a dense
// depth frame of the pile and return a ranked list of grasps, which sim::PickTrial then
// executes with its own gripper, outcomes, slippage and statistics.
//
//   "dense-antipodal"  the built-in dense baseline (core/dense_antipodal.h) on a frame of
//                      the scenario's depth camera;
//   "exec:COMMAND"     an external planner: COMMAND (run by /bin/sh -c) gets a JSON request
//                      on its standard input and replies with JSON on its standard output
//                      (sim/external_planner.h; README "External planners").
//
// A planned grasp (world frame W, z up, metres):
//   position_W  the hand's tool centre point at the end of the descent: the midpoint
//               between the two fingertips (the hand frame H's origin, sim/gripper_model.h)
//               when the fingers are down. Its z is the fingertip height tip_z.
//   approach_W  unit direction the hand travels in to reach the grasp ((0, 0, -1) top-down).
//   closing_W   unit direction the fingers close along (either sign; orthogonal to the
//               approach).
//   opening     the distance between the two contact faces the planner expects when the
//               fingers close (the part's width across the grasp), m.
//   score       the planner's own, higher is better; the list order is the ranking.
//
// Execution (ToPickRequest): binpick's gripper approaches top-down only. A grasp is
// executable when approach_W is within kMaxApproachTilt of straight down, closing_W within
// kMaxApproachTilt of horizontal, and 0 < opening, with the opened fingers clearing the
// contact faces by kMinOpeningClearance each side within max_opening. It becomes
//   center_W = position_W.xy, theta such that closing = (-sin theta, cos theta),
//   aperture = opening, tip_z = position_W.z, pre_opening = pre_grasp_opening (NaN: the
//   default; given, it must lie in [opening + 2 kMinOpeningClearance, max_opening]),
//   part_top_z = the highest depth-frame point between the two fingers' contact lines
//                (PartTopFromDepth; tip_z + insertion_depth when that strip has no
//                return), at least tip_z.
// A grasp that is not executable is skipped and counted, and the next one is tried.
#pragma once

#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/depth/dense_antipodal.h"
#include "core/depth/depth_image.h"
#include "sim/pick/gripper_def.h"
#include "sim/pick/execution.h"
#include "sim/scene/scenario.h"
#include "sim/scene/scene.h"

namespace binpick::sim {

/// Largest tilt of an executable approach from straight down (and of the closing
/// direction from horizontal), rad (10 degrees).
inline constexpr double kMaxApproachTilt = 0.17453292519943295;
/// The opened fingers must clear the contact faces by this much on each side (as for the
/// paper's grasps), m.
inline constexpr double kMinOpeningClearance = 0.004;

struct PlannedGrasp {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d approach_W = Eigen::Vector3d(0.0, 0.0, -1.0);
  Eigen::Vector3d closing_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  double opening = 0.0;
  double score = 0.0;
  /// How wide the fingers open before the descent (distance between the faces), m; NaN:
  /// min(opening + 2 approach_margin, max_opening). Protocol 2's optional field.
  double pre_grasp_opening = std::numeric_limits<double>::quiet_NaN();
};

/// What a grasp source returns for one pick.
struct SourcePlan {
  std::vector<PlannedGrasp> grasps;  ///< ranked, best first; empty: no grasp found.
  /// Non-empty: the planner failed (timeout, crash, malformed reply): outcome
  /// planner_error with this one-line detail.
  std::string error;
  std::int64_t points = 0;       ///< points sensed: width * height of the frame.
  double sensing_time_s = 0.0;   ///< sensor time: the depth camera's frame_time.
  double planning_time_s = 0.0;  ///< wall-clock planning time (the external process's).
  /// CPU time of the external planner process (user + system), s; nullopt for others.
  std::optional<double> planning_cpu_time_s;
  nlohmann::json info;       ///< the reply's "info" object (protocol 2), or null.
  std::string reply_protocol;  ///< the protocol the reply was read by ("" if none).
  /// The request's protocol: kPlannerProtocol, or kPlannerProtocolV1 when the planner
  /// refused the protocol-2 request (non-zero exit, no reply) and replied to it in v1.
  std::string request_protocol = "binpick-planner/2";
  std::string stderr_log;    ///< the tail of the planner's standard error.
  /// The depth frame the plan was made on (for PartTopFromDepth); empty pixels if none.
  core::DepthImage depth;
};

class GraspSource {
 public:
  virtual ~GraspSource() = default;
  /// The name it was made from ("dense-antipodal", "exec:...").
  virtual const std::string& name() const = 0;
  /// Senses `state` (of scene.model(), after mj_forward; the gripper is not seen) and
  /// plans. The depth frame's noise comes from `seed` itself (so TrialStreamSeed(S, I,
  /// kDepthCameraStream) gives the frame `binpick capture --seed S --index I` writes),
  /// the sampler's choices from a stream derived from it. Never throws for a planner
  /// failure (that is SourcePlan::error).
  virtual SourcePlan Plan(const Scene& scene, const mjData& state, std::uint64_t seed) = 0;
};

/// The dense-antipodal sampler's parameters for a scenario: its gripper (sizes, opening,
/// insertion depth, palm), friction min(0.5, pad_friction) (Dex-Net's 0.5), grasp centres
/// inside the bin's inner walls; the rest core::DenseAntipodalParams' defaults.
core::DenseAntipodalParams DenseAntipodalParamsFor(const Scenario& scenario);

/// True for "dense-antipodal", "exec:" followed by a command, and "NAME=exec:COMMAND"
/// (NAME: letters, digits, '_', '-', '.'; it names the source).
bool IsGraspSourceName(const std::string& name);

/// The name a source spec is known by: NAME for "NAME=exec:COMMAND", else the spec.
std::string GraspSourceLabel(const std::string& spec);

/// The source `name`, or nullptr if it is not a source name (a ranking criterion of the
/// paper's pipeline, say); its name() is GraspSourceLabel(name). Throws core::InputError
/// for "exec:" with an empty command.
/// `timeout_s` bounds an external planner's reply (default 30 s).
std::unique_ptr<GraspSource> MakeGraspSource(const std::string& name, const Scenario& scenario,
                                             double timeout_s = 30.0);

/// The highest point of `depth` between the two contact lines of the grasp (a rectangle
/// of finger_length along the contact direction by `opening` across, at the grasp's xy);
/// NaN when none of its pixels has a return.
double PartTopFromDepth(const core::DepthImage& depth, const PlannedGrasp& grasp,
                        const GripperDef& gripper);

/// The top-down pick request for an executable grasp (see the file comment), with
/// target_body, part_bodies, rim_z and floor_z left for the caller; nullopt, with the
/// reason in *why_not when given, for a grasp binpick's gripper cannot execute.
/// `part_top_z`: from PartTopFromDepth (NaN: tip_z + insertion_depth).
std::optional<PickRequest> ToPickRequest(const PlannedGrasp& grasp, const GripperDef& gripper,
                                         double part_top_z, std::string* why_not = nullptr);

/// The scene part a top-down grasp aims at (ground truth, for the trial's intended part):
/// vertical rays from high above the bin through 11 points of the closing line between
/// the two contacts (centre +- opening / 2); the part most of them meet first (ties: the
/// higher hit), or -1 if they meet none (index into scene.parts()). Rays at the contacts
/// as well as the centre, so that a ring grasped from outside (a nut) is found although
/// its centre is a hole.
int TargetPartAt(const Scene& scene, const mjData& state, const PlannedGrasp& grasp);

}  // namespace binpick::sim
