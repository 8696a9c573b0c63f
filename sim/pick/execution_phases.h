// The phases of a pick (sim/pick/execution.h lists them), one function each over the
// state they share; ExecutePick calls them in order (internal to sim/pick/execution*.cc).
//
// Each phase returns true when the pick goes on, false when it has ended: the phase then
// set PickState::result (outcome, detail, steps, times) through Finish.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "sim/pick/execution.h"
#include "sim/pick/pick_runner.h"

namespace binpick::sim::pick_internal {

struct PickState {
  /// Starts the pick on `data` (mj_forward already called on it).
  PickState(const mjModel& model, mjData* data, const GripperIds& ids, const GripperDef& def,
            const PickRequest& request, std::chrono::steady_clock::time_point wall_start);

  const mjModel& model;
  mjData* data;
  const GripperIds& ids;
  const GripperDef& def;
  const PickRequest& request;
  const std::chrono::steady_clock::time_point wall_start;
  const double t0;  ///< simulated time at the start, s.
  PickRunner run;
  PickResult result;

  /// Tells the request's step observer (replays), if any, that the phase `name` begins.
  void Phase(const char* name) const {
    if (request.step_observer != nullptr) request.step_observer->OnPhase(name);
  }

  // Fixed by the request: the opened fingers' closing command, the transport height, the
  // hand's yaw (theta or theta + pi, whichever is nearer) and the point above the grasp.
  double open_closing = 0.0;
  double z_high = 0.0;
  double yaw = 0.0;
  Eigen::Vector3d above = Eigen::Vector3d::Zero();
  /// Height where the guarded descent starts.
  double z_guard = 0.0;

  // References taken once the grip closed (RecordGrip): slip and "moved with the hand".
  PartInHand close_pose;
  Eigen::Vector3d hand_close = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> com_close;  ///< per request.part_bodies.
  /// Where the transport ends, above the table.
  Eigen::Vector3d over_table = Eigen::Vector3d::Zero();
  /// Table parts that held still over the last watched window (Settle).
  std::vector<int> still;
};

/// Sets the outcome and the counters of the ended pick; returns false (the phases'
/// "ended").
bool Finish(PickState& s, PickOutcome outcome, const std::string& detail);

bool Approach(PickState& s);
bool Descend(PickState& s);
bool Close(PickState& s);
bool CheckGrip(PickState& s);
void RecordGrip(PickState& s);
MoveEnd GuardedLift(PickState& s, const Eigen::Vector3d& target);
bool PutBack(PickState& s, const Eigen::Vector3d& lift_start);
bool Lift(PickState& s);
bool Transport(PickState& s);
bool Place(PickState& s);
bool Settle(PickState& s);
void Classify(PickState& s);

}  // namespace binpick::sim::pick_internal
