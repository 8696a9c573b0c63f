// The hold check at the start of the lift: whether the pads can hold the part's moment.
//
// A grip across a thin feature far from the part's centre of mass carries the weight
// W = m g at a lever r_n along the closing axis n: the moment W r_n about u (the fingers'
// contact edges, horizontal, perpendicular to n) tilts the part out of the fingers. The
// wrist feels it (HandSensing::wrist_torque); the pads can resist
//
//   M_max = F h + max(0, 2 mu F - W) a / 2
//
// with F the grip force of each pad, h their contact height (the insertion depth, at most
// the fingers' depth), mu the pad friction, a the opening between the pads and W the
// carried load (the wrist force):
//  - pressure couple: each pad presses F spread over its contact height; the centre of
//    pressure can move at most h / 2 from its middle, one pad up and the other down: F h;
//  - friction couple: the pads' vertical friction forces f1 + f2 = W, each at most mu F,
//    sit a / 2 either side of the midpoint: (f1 - f2) a / 2 <= (2 mu F - W) a / 2.
// Every input is the gripper's own parameter or a reading of the hand: no number tuned
// to a pile, no body id (sim/pick/hand_sensing.h's rule). See docs/pick.md, "Hold check".
#pragma once

#include <string>

#include "sim/pick/gripper_def.h"
#include "sim/pick/hand_sensing.h"

namespace binpick::sim {

/// What the pads can do: the grip force of each pad (N), their friction coefficient and
/// the height over which they press on the part (m).
struct HoldGrip {
  double grip_force = 0.0;
  double pad_friction = 0.0;
  double contact_height = 0.0;
};

/// The gripper's pads: grip_force, pad_friction, min(insertion_depth, finger_depth).
HoldGrip HoldGripOf(const GripperDef& def);

/// M_max above, N m, for an opening `opening` (m) carrying `load` (N).
double HoldTorqueLimit(const HoldGrip& grip, double opening, double load);

/// The wrist torque's component about u = (cos theta, sin theta, 0), the fingers' contact
/// edges (the moment that tilts the part out of the pads), absolute, N m.
double TiltTorque(const HandSensing& hand, double theta);

/// The check's reading: the tilt torque felt and the limit for this grip, N m.
struct HoldReading {
  double torque = 0.0;
  double limit = 0.0;
};

/// The reading of `hand` for a grasp at `theta` with these pads.
HoldReading ReadHold(const HandSensing& hand, double theta, const HoldGrip& grip);

enum class HoldVerdict { kHold, kPutBack };

/// A torque above the limit cannot be held: put the part back. (NaN torque: put back.)
HoldVerdict JudgeHold(const HoldReading& reading);

/// "hold check: the wrist felt ... N m about the fingers' edges, above the ... N m the
/// pads can hold; put back" for a record's detail.
std::string HoldCheckReason(const HoldReading& reading);

}  // namespace binpick::sim
