#include "sim/pick/execution_phases.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/pick/hold_check.h"

namespace binpick::sim::pick_internal {
namespace {

// A part body named by its index in request.part_bodies (the scene's part number, as the
// records name parts), or "body N" for another body.
std::string PartIndexName(const PickRequest& request, int body) {
  const auto it = std::find(request.part_bodies.begin(), request.part_bodies.end(), body);
  if (it == request.part_bodies.end()) return "body " + std::to_string(body);
  return std::to_string(it - request.part_bodies.begin());
}

// "part N", "the bin or the table (body N)" or "nothing": what a contact was with, for a
// record's detail (ground truth, after the fact).
std::string BodyName(const PickRequest& request, int body) {
  if (body < 0) return "nothing";
  const auto it = std::find(request.part_bodies.begin(), request.part_bodies.end(), body);
  if (it == request.part_bodies.end())
    return "the bin or the table (body " + std::to_string(body) + ")";
  return "part " + std::to_string(it - request.part_bodies.begin());
}

// "12.3 mm".
std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1e3);
  return text;
}

bool Contains(const std::vector<int>& v, int b) {
  return std::find(v.begin(), v.end(), b) != v.end();
}

// The simulation failed: physics_failure with the runner's reason.
bool Failed(PickState& s) { return Finish(s, PickOutcome::kPhysicsFailure, s.run.failure()); }

// Lets the checkpoint observer, if any, see the state.
void Observe(const PickState& s, PickCheckpoint checkpoint) {
  if (s.request.on_checkpoint) s.request.on_checkpoint(checkpoint, *s.data);
}

// Steps until the finger set point reached its target; false if the simulation failed.
bool StepUntilClosingReached(PickRunner& run) {
  while (!run.ClosingReached()) {
    if (!run.Step()) return false;
  }
  return true;
}

PartInHand PoseInHand(const PickRunner& run, int b) {
  PartInHand pose;
  const Eigen::Quaterniond q_WH = run.HandOrientation();
  pose.p_HP = q_WH.conjugate() * (run.BodyPosition(b) - run.HandPosition());
  pose.q_HP = q_WH.conjugate() * run.BodyOrientation(b);
  return pose;
}

// The target's pose in the hand now, and its slip since the grip closed.
PartInHand TargetSlip(const PickState& s) {
  PartInHand pose = PoseInHand(s.run, s.request.target_body);
  pose.slip_mm = (pose.p_HP - s.close_pose.p_HP).norm() * 1e3;
  pose.slip_deg = RotationDegrees(s.close_pose.q_HP, pose.q_HP);
  return pose;
}

// Parts whose displacement since closing followed the hand's (within half of it).
std::vector<int> CarriedBodies(const PickState& s) {
  std::vector<int> bodies;
  const Eigen::Vector3d hand_move = s.run.HandPosition() - s.hand_close;
  for (size_t i = 0; i < s.request.part_bodies.size(); ++i) {
    const int b = s.request.part_bodies[i];
    const Eigen::Vector3d move = s.run.BodyCom(b) - s.com_close[i];
    if ((move - hand_move).norm() < 0.5 * hand_move.norm()) bodies.push_back(b);
  }
  return bodies;
}

// Parts whose centre of mass is over the table, above its top.
std::vector<int> TableBodies(const PickState& s) {
  const GripperDef& def = s.def;
  std::vector<int> bodies;
  for (int b : s.request.part_bodies) {
    const Eigen::Vector3d c = s.run.BodyCom(b);
    if (std::abs(c.x() - def.table_center.x()) <= 0.5 * def.table_size.x() &&
        std::abs(c.y() - def.table_center.y()) <= 0.5 * def.table_size.y() &&
        c.z() > def.table_height && c.z() < def.table_height + def.table_size.norm()) {
      bodies.push_back(b);
    }
  }
  return bodies;
}

// Steps one kRestWindow and sets s.still to the table parts that held still over it;
// false if the simulation failed.
bool WatchRestWindow(PickState& s) {
  PickRunner& run = s.run;
  const std::vector<int> bodies = TableBodies(s);
  std::vector<Eigen::Vector3d> com0;
  std::vector<Eigen::Quaterniond> q0;
  for (int b : bodies) {
    com0.push_back(run.BodyCom(b));
    q0.push_back(run.BodyOrientation(b));
  }
  // Largest excursion from the window's first pose, over every step of the window.
  std::vector<double> moved(bodies.size(), 0.0), turned(bodies.size(), 0.0);
  const auto track = [&]() {
    for (size_t i = 0; i < bodies.size(); ++i) {
      moved[i] = std::max(moved[i], (run.BodyCom(bodies[i]) - com0[i]).norm());
      turned[i] = std::max(
          turned[i], RotationDegrees(q0[i], run.BodyOrientation(bodies[i])) * core::kPi / 180.0);
    }
    return false;
  };
  if (run.Idle(kRestWindow, track) == MoveEnd::kFailed) return false;
  s.still.clear();
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (moved[i] < kRestSpeed * kRestWindow && turned[i] < kRestAngularSpeed * kRestWindow) {
      s.still.push_back(bodies[i]);
    }
  }
  return true;
}

}  // namespace

PickState::PickState(const mjModel& m, mjData* d, const GripperIds& gripper_ids,
                     const GripperDef& gripper_def, const PickRequest& req,
                     std::chrono::steady_clock::time_point start)
    : model(m),
      data(d),
      ids(gripper_ids),
      def(gripper_def),
      request(req),
      wall_start(start),
      t0(d->time),
      run(m, d, gripper_ids, gripper_def, req) {
  const double half_max = 0.5 * def.max_opening;
  const double opening =
      std::isfinite(request.pre_opening)
          ? std::min(request.pre_opening, def.max_opening)
          : std::min(request.aperture + 2.0 * def.approach_margin, def.max_opening);
  open_closing = half_max - 0.5 * opening;  // closing command of that opening.
  z_high = std::max(request.rim_z, def.table_height) + def.lift_height;
  yaw = run.cmd_yaw() + WrapPi(2.0 * (request.theta - run.cmd_yaw())) / 2.0;
  above = Eigen::Vector3d(request.center_W.x(), request.center_W.y(), z_high);
  z_guard = std::max(request.tip_z, request.part_top_z + def.guarded_height);
}

bool Finish(PickState& s, PickOutcome outcome, const std::string& detail) {
  s.result.outcome = outcome;
  s.result.detail = detail;
  s.result.steps = s.run.steps();
  if (s.request.sleep != nullptr) s.result.asleep_fraction = s.request.sleep->AsleepFraction();
  s.result.sim_time = s.data->time - s.t0;
  s.result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.wall_start).count();
  return false;
}

// 1. Approach: up, over the grasp, turned to the yaw; any contact felt on the way (the
// hand moves through free space) is an approach collision.
bool Approach(PickState& s) {
  s.Phase("approach");
  PickRunner& run = s.run;
  const auto felt = [&]() { return Touches(run.SenseHand()); };
  run.SetClosing(s.open_closing, s.def.closing_speed);
  MoveEnd end = MoveEnd::kDone;
  if (run.cmd_pos().z() < s.z_high) {
    Eigen::Vector3d up = run.cmd_pos();
    up.z() = s.z_high;
    end = run.MoveHand(up, run.cmd_yaw(), s.def.transport_speed, felt);
  }
  if (end == MoveEnd::kDone) end = run.MoveHand(s.above, s.yaw, s.def.transport_speed, felt);
  while (end == MoveEnd::kDone && !run.ClosingReached()) {
    end = run.Step() ? MoveEnd::kDone : MoveEnd::kFailed;
  }
  if (end == MoveEnd::kFailed) return Failed(s);
  if (end == MoveEnd::kStopped) {
    return Finish(s, PickOutcome::kApproachCollision,
                  "the gripper touched " + BodyName(s.request, run.BodyAtHighestContact()) +
                      " while approaching");
  }
  return true;
}

// Up to guarded_height above the part's top (or stay, if higher), over the grasp: false
// if the simulation failed on the way.
bool BackOff(PickState& s) {
  PickRunner& run = s.run;
  const Eigen::Vector3d clear(s.above.x(), s.above.y(), std::max(run.cmd_pos().z(), s.z_guard));
  return run.MoveHand(clear, s.yaw, s.def.lift_speed) != MoveEnd::kFailed;
}

// 2. Descent: fast to guarded_height above the part's top, then guarded; stop on the
// first contact felt. Where it was felt decides (JudgeLanding): at the planned contacts'
// height the fingers close from there; well above it the pick aborts, whatever was
// touched.
bool Descend(PickState& s) {
  PickRunner& run = s.run;
  const auto felt = [&]() { return Touches(run.SenseHand()); };
  MoveEnd end = MoveEnd::kDone;
  if (s.z_guard < run.cmd_pos().z()) {
    end = run.MoveHand(Eigen::Vector3d(s.above.x(), s.above.y(), s.z_guard), s.yaw,
                       s.def.transport_speed, felt);
  }
  if (end == MoveEnd::kDone) {
    end = run.MoveHand(Eigen::Vector3d(s.above.x(), s.above.y(), s.request.tip_z), s.yaw,
                       s.def.descent_speed, felt);
  }
  if (end == MoveEnd::kFailed) return Failed(s);
  if (end == MoveEnd::kStopped) {
    const HandSensing hand = run.SenseHand();
    s.result.descent_stopped = true;
    s.result.descent_contact_z = HighestContactZ(hand);
    s.result.descent_contact_body = run.BodyAtHighestContact();  // the record's label only.
    const LandingPlan plan{s.request.part_top_z, s.request.landing_tolerance};
    if (JudgeLanding(hand, plan) == LandingVerdict::kAbort) {
      const std::string landed =
          "a finger landed " + Millimetres(s.result.descent_contact_z - plan.contact_top_z) +
          " above the part's measured top (on " +
          BodyName(s.request, s.result.descent_contact_body) + ")";
      if (!s.request.back_off_on_abort) return Finish(s, PickOutcome::kApproachCollision, landed);
      if (!BackOff(s)) return Failed(s);
      s.result.backed_off = true;
      return Finish(s, PickOutcome::kApproachCollision, landed + "; backed off");
    }
  }
  if (run.Idle(0.05) == MoveEnd::kFailed) return Failed(s);  // let the weld catch up.
  s.result.tip_z_reached = run.HandPosition().z();
  return true;
}

// 3. Close: until both fingers touch, then up to the force limit, then settle.
bool Close(PickState& s) {
  s.Phase("close");
  PickRunner& run = s.run;
  const GripperDef& def = s.def;
  // The target (ground truth; -1: the origin lay on no part) only labels what happens.
  const int target = s.request.target_body;
  const bool labelled = target >= 0;
  const Eigen::Vector3d p_target_open =
      labelled ? run.BodyPosition(target) : Eigen::Vector3d::Zero();
  const Eigen::Quaterniond q_target_open =
      labelled ? run.BodyOrientation(target) : Eigen::Quaterniond::Identity();
  run.SetClosing(run.MaxClosing(), def.closing_speed);
  bool both = false;
  const double close_start = s.data->time;
  while (s.data->time - close_start < def.close_timeout) {
    if (!run.Step()) return Failed(s);
    both = run.FingerTouches(0) && run.FingerTouches(1);
    if (both || run.ClosingReached()) break;
  }
  if (both) {
    const double extra = kGripOvershoot * def.grip_force / def.finger_stiffness;
    run.SetClosing(run.closing() + extra, extra / kGripRampTime);
    if (run.Idle(kGripRampTime + kGripSettleTime) == MoveEnd::kFailed) return Failed(s);
  } else if (run.Idle(kGripSettleTime) == MoveEnd::kFailed) {
    return Failed(s);
  }
  s.result.grip_opening = run.Opening();
  if (labelled) {
    s.result.target_gripped = run.FingerTouches(0, target) && run.FingerTouches(1, target);
    s.result.closing_push_mm = (run.BodyPosition(target) - p_target_open).norm() * 1e3;
    s.result.closing_push_deg = RotationDegrees(q_target_open, run.BodyOrientation(target));
  }
  Observe(s, PickCheckpoint::kClosed);
  return true;
}

// A check turned the grasp down with the part in the fingers: open, back off above the
// part and end as missed with `detail`, so that the caller can try another grasp.
bool ReleaseAndBackOff(PickState& s, const std::string& detail) {
  PickRunner& run = s.run;
  run.SetClosing(s.open_closing, s.def.closing_speed);
  if (!StepUntilClosingReached(run)) return Failed(s);
  if (!BackOff(s)) return Failed(s);
  return Finish(s, PickOutcome::kMissed, detail);
}

// Grip check (when asked for): fingers that closed far inside the planned aperture are
// not on the planned contacts (the part is narrower at the fingertips than its outline:
// they slid over a sloping face, or past a thin edge). Release, back off above the part,
// and report it, so that the caller can try another grasp.
bool CheckGrip(PickState& s) {
  const PickRequest& request = s.request;
  if (!(request.grip_check_tolerance >= 0.0 &&
        s.result.grip_opening < request.aperture - request.grip_check_tolerance)) {
    return true;
  }
  s.result.grip_check_failed = true;
  return ReleaseAndBackOff(
      s, "grip check: the fingers closed to " + std::to_string(s.result.grip_opening) +
             " m on a grasp planned at " + std::to_string(request.aperture) + " m; released");
}

// Hold check (when asked for), watched at every step of the slow first part of the lift:
// a wrist torque about the fingers' edges beyond what the pads can hold (JudgeHold) turns
// the part out of the fingers as it comes up. The reading nearest to (or past) the limit
// is recorded; the lift stops on the first one past it.
MoveEnd GuardedLift(PickState& s, const Eigen::Vector3d& target) {
  PickRunner& run = s.run;
  if (!s.request.hold_check) return run.MoveHand(target, s.yaw, s.def.lift_speed);
  const HoldGrip grip = HoldGripOf(s.def);
  PickResult& r = s.result;
  const auto too_much = [&]() {
    const HoldReading reading = ReadHold(run.SenseHand(), s.request.theta, grip);
    const bool nearer = reading.torque - reading.limit > r.hold_torque - r.hold_limit;
    if (std::isnan(r.hold_torque) || nearer) {
      r.hold_torque = reading.torque;
      r.hold_limit = reading.limit;
    }
    return JudgeHold(reading) == HoldVerdict::kPutBack;
  };
  return run.MoveHand(target, s.yaw, s.def.lift_speed, too_much);
}

// A check stopped the lift: lower the part back the way it came, open, back off
// above it, and report it, so that the caller can try another grasp.
bool PutBack(PickState& s, const Eigen::Vector3d& lift_start, const std::string& reason) {
  if (s.run.MoveHand(lift_start, s.yaw, s.def.lift_speed) == MoveEnd::kFailed) return Failed(s);
  return ReleaseAndBackOff(s, reason);
}

// One look of the lift check (when asked for) after the hand has risen from lift_start.
LiftAnswer CheckLift(PickState& s, const Eigen::Vector3d& lift_start, bool last_look) {
  if (!s.request.lift_check) return {};
  ++s.result.lift_check_looks;
  return s.request.lift_check(*s.data, s.run.HandPosition().z() - lift_start.z(), last_look);
}

// Reference poses after closing, for slip and for "moved with the hand".
void RecordGrip(PickState& s) {
  const PickRunner& run = s.run;
  const int target = s.request.target_body;
  if (target >= 0) {
    s.close_pose = PoseInHand(run, target);
    if (run.FingerTouches(0, target) || run.FingerTouches(1, target))
      s.result.after_close = s.close_pose;
  }
  s.hand_close = run.HandPosition();
  s.com_close.clear();
  for (int b : s.request.part_bodies) s.com_close.push_back(run.BodyCom(b));
}

// 4. Lift (slowly over guarded_height, then at transport speed), hold, shake; the target
// must be among the lifted parts.
bool Lift(PickState& s) {
  s.Phase("lift");
  PickRunner& run = s.run;
  const GripperDef& def = s.def;
  const int target = s.request.target_body;
  const Eigen::Vector3d lift_start = run.cmd_pos();
  // The slow first guarded_height (k = 1), or a second one for another look of the lift
  // check (k = 2): nullopt when the hand got there, else what Lift returns.
  const auto guarded = [&](int k) -> std::optional<bool> {
    const MoveEnd end =
        GuardedLift(s, lift_start + Eigen::Vector3d(0.0, 0.0, k * def.guarded_height));
    if (end == MoveEnd::kFailed) return Failed(s);
    if (end == MoveEnd::kStopped) {
      s.result.hold_check_failed = true;
      return PutBack(s, lift_start, HoldCheckReason({s.result.hold_torque, s.result.hold_limit}));
    }
    return std::nullopt;
  };
  if (lift_start.z() + def.guarded_height < s.above.z()) {
    if (const std::optional<bool> stop = guarded(1)) return *stop;
    const bool room = def.lift_check_looks >= 2 &&
                      lift_start.z() + 2.0 * def.guarded_height < s.above.z();
    LiftAnswer look = CheckLift(s, lift_start, !room);
    if (look.verdict == LiftVerdict::kLookAgain) {
      if (const std::optional<bool> stop = guarded(2)) return *stop;
      look = CheckLift(s, lift_start, true);
    }
    if (look.verdict == LiftVerdict::kPutBack) {
      s.result.lift_check_failed = true;
      return PutBack(s, lift_start, look.reason);
    }
  }
  if (run.MoveHand(s.above, s.yaw, def.transport_speed) == MoveEnd::kFailed) return Failed(s);
  if (run.Idle(def.hold_time) == MoveEnd::kFailed) return Failed(s);
  if (run.Shake(def.shake) == MoveEnd::kFailed) return Failed(s);
  s.result.lifted_bodies = CarriedBodies(s);
  Observe(s, PickCheckpoint::kLifted);
  if (s.result.lifted_bodies.empty()) {
    return s.result.target_gripped
               ? Finish(s, PickOutcome::kDroppedLift, "the gripped part was not lifted")
               : Finish(s, PickOutcome::kMissed, "the fingers closed without lifting a part");
  }
  if (!Contains(s.result.lifted_bodies, target)) {
    return Finish(
        s, PickOutcome::kWrongPart,
        "lifted part " + PartIndexName(s.request, s.result.lifted_bodies[0]) +
            (target >= 0 ? " instead of the target part " + PartIndexName(s.request, target)
                         : " where the silhouette's origin lay on no part"));
  }
  s.result.after_lift = TargetSlip(s);
  return true;
}

// 5. Transport over the table.
bool Transport(PickState& s) {
  s.Phase("transport");
  s.over_table = Eigen::Vector3d(s.def.table_center.x(), s.def.table_center.y(), s.z_high);
  if (s.run.MoveHand(s.over_table, s.yaw, s.def.transport_speed) == MoveEnd::kFailed) {
    return Failed(s);
  }
  s.result.carried_bodies = CarriedBodies(s);
  if (Contains(s.result.carried_bodies, s.request.target_body))
    s.result.after_transport = TargetSlip(s);
  return true;
}

// Place: lower (guarded) until a carried part or a finger touches the table, release,
// retreat.
bool Place(PickState& s) {
  s.Phase("place");
  PickRunner& run = s.run;
  const GripperDef& def = s.def;
  const auto on_table = [&]() {
    return run.TableTouchedBy([&](int b) { return run.IsPart(b) || s.ids.IsGripperBody(b); });
  };
  const double hang = std::max(0.0, s.result.tip_z_reached - s.request.floor_z) + kHangSlack;
  const double z_fast = def.table_height + hang + def.guarded_height;
  MoveEnd end = MoveEnd::kDone;
  if (z_fast < run.cmd_pos().z()) {
    end = run.MoveHand(Eigen::Vector3d(s.over_table.x(), s.over_table.y(), z_fast), s.yaw,
                       def.transport_speed, on_table);
  }
  if (end == MoveEnd::kDone) {
    end = run.MoveHand(
        Eigen::Vector3d(s.over_table.x(), s.over_table.y(), def.table_height + def.place_clearance),
        s.yaw, def.place_speed, on_table);
  }
  if (end == MoveEnd::kFailed) return Failed(s);
  run.SetClosing(s.open_closing, def.closing_speed);
  if (!StepUntilClosingReached(run)) return Failed(s);
  if (run.Idle(0.1) == MoveEnd::kFailed) return Failed(s);
  Eigen::Vector3d retreat = run.cmd_pos();
  retreat.z() += kRetreat;
  if (run.MoveHand(retreat, s.yaw, def.transport_speed) == MoveEnd::kFailed) return Failed(s);
  return true;
}

// Settle for settle_time, its last kRestWindow watched; then more windows (up to
// max_extra_settle_time) until every part on the table held still over one.
bool Settle(PickState& s) {
  const GripperDef& def = s.def;
  if (s.run.Idle(std::max(0.0, def.settle_time - kRestWindow)) == MoveEnd::kFailed) {
    return Failed(s);
  }
  const int extra_windows =
      static_cast<int>(std::ceil(def.max_extra_settle_time / kRestWindow - 1e-9));
  for (int w = 0; w <= extra_windows; ++w) {
    if (!WatchRestWindow(s)) return Failed(s);
    if (s.still == TableBodies(s)) break;
  }
  s.result.table_bodies = TableBodies(s);
  Observe(s, PickCheckpoint::kPlaced);
  return true;
}

// Classify: alone on the table and at rest is a success.
void Classify(PickState& s) {
  const PickResult& r = s.result;
  const int target = s.request.target_body;
  bool other_out = false;
  for (const auto* set : {&r.lifted_bodies, &r.carried_bodies, &r.table_bodies}) {
    for (int b : *set) other_out = other_out || b != target;
  }
  if (other_out) {
    Finish(s, PickOutcome::kDoublePick, "another part left the bin with the target");
  } else if (!Contains(r.table_bodies, target)) {
    Finish(s, PickOutcome::kDroppedTransport,
           Contains(r.carried_bodies, target) ? "the part did not stay on the table"
                                              : "the part fell during the transport");
  } else if (!Contains(s.still, target)) {
    Finish(s, PickOutcome::kDroppedTransport, "the part did not come to rest on the table");
  } else {
    Finish(s, PickOutcome::kSuccess, "the part rests alone on the table");
  }
}

}  // namespace binpick::sim::pick_internal
