// The outcome of one pick trial: exactly one per trial. The names are the strings written
// in trial records and reports.
//
// Decided before execution by the trial:
//   no_workpiece        the sensor found no part in the bin (nothing to pick).
//   no_grasp            the planner found no admissible grasp (or every grasp's landing
//                       zones were occupied, or the aperture exceeds the maximum opening).
// Decided by the pick execution (sim/pick_execution.h):
//   success             the intended part rests alone and at rest on the table.
//   approach_collision  while the hand approached or descended, the gripper touched a part
//                       other than the intended one (the descent is aborted).
//   missed              the fingers closed without lifting any part.
//   dropped_lift        the intended part was gripped by both fingers after closing but
//                       was not carried out by the lift, hold and shake.
//   dropped_transport   the intended part was carried out of the bin but did not end at
//                       rest on the table (fell during transport or placing, or rolled
//                       off or kept moving).
//   wrong_part          a part other than the intended one was carried to the table (and
//                       not the intended one).
//   double_pick         the intended part and at least one other ended on the table.
//   physics_failure     the simulation became unstable (NaN, huge velocities or
//                       accelerations, any MuJoCo warning). Never a success, never a crash.
// Decided by an external or built-in planner before execution:
//   planner_error       the planner timed out, crashed or replied with something that is
//                       not a valid grasp list (the detail says which).
#pragma once

#include <array>
#include <optional>
#include <string>

namespace binpick::sim {

enum class PickOutcome {
  kSuccess,
  kNoWorkpiece,
  kNoGrasp,
  kApproachCollision,
  kMissed,
  kDroppedLift,
  kDroppedTransport,
  kWrongPart,
  kDoublePick,
  kPhysicsFailure,
  kPlannerError,
};

/// Every outcome, in the order above (for tallies and reports).
inline constexpr std::array<PickOutcome, 11> kAllPickOutcomes = {
    PickOutcome::kSuccess,           PickOutcome::kNoWorkpiece, PickOutcome::kNoGrasp,
    PickOutcome::kApproachCollision, PickOutcome::kMissed,      PickOutcome::kDroppedLift,
    PickOutcome::kDroppedTransport,  PickOutcome::kWrongPart,   PickOutcome::kDoublePick,
    PickOutcome::kPhysicsFailure,    PickOutcome::kPlannerError};

/// "success", "no_workpiece", "no_grasp", "approach_collision", "missed", "dropped_lift",
/// "dropped_transport", "wrong_part", "double_pick", "physics_failure", "planner_error".
inline const char* PickOutcomeName(PickOutcome outcome) {
  switch (outcome) {
    case PickOutcome::kSuccess:
      return "success";
    case PickOutcome::kNoWorkpiece:
      return "no_workpiece";
    case PickOutcome::kNoGrasp:
      return "no_grasp";
    case PickOutcome::kApproachCollision:
      return "approach_collision";
    case PickOutcome::kMissed:
      return "missed";
    case PickOutcome::kDroppedLift:
      return "dropped_lift";
    case PickOutcome::kDroppedTransport:
      return "dropped_transport";
    case PickOutcome::kWrongPart:
      return "wrong_part";
    case PickOutcome::kDoublePick:
      return "double_pick";
    case PickOutcome::kPhysicsFailure:
      return "physics_failure";
    case PickOutcome::kPlannerError:
      return "planner_error";
  }
  return "unknown";
}

/// The outcome named `name` (as PickOutcomeName writes it), or nullopt.
inline std::optional<PickOutcome> PickOutcomeFromName(const std::string& name) {
  for (PickOutcome o : kAllPickOutcomes) {
    if (name == PickOutcomeName(o)) return o;
  }
  return std::nullopt;
}

}  // namespace binpick::sim
