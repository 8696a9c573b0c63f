#include "sim/pick/hold_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace binpick::sim {

HoldGrip HoldGripOf(const GripperDef& def) {
  // The fingertips go insertion_depth below the part's top; the pads cannot press higher
  // than the fingers reach.
  return {def.grip_force, def.pad_friction, std::min(def.insertion_depth, def.finger_depth)};
}

double HoldTorqueLimit(const HoldGrip& grip, double opening, double load) {
  const double pressure = grip.grip_force * grip.contact_height;
  const double spare_friction = std::max(0.0, 2.0 * grip.pad_friction * grip.grip_force - load);
  return pressure + spare_friction * 0.5 * std::max(0.0, opening);
}

double TiltTorque(const HandSensing& hand, double theta) {
  const auto& t = hand.wrist_torque;
  return std::abs(std::cos(theta) * t[0] + std::sin(theta) * t[1]);
}

HoldReading ReadHold(const HandSensing& hand, double theta, const HoldGrip& grip) {
  return {TiltTorque(hand, theta), HoldTorqueLimit(grip, hand.opening, hand.wrist_force)};
}

HoldVerdict JudgeHold(const HoldReading& reading) {
  return reading.torque <= reading.limit ? HoldVerdict::kHold : HoldVerdict::kPutBack;
}

std::string HoldCheckReason(const HoldReading& reading) {
  char text[160];
  std::snprintf(text, sizeof text,
                "hold check: the wrist felt %.3f N m about the fingers' edges, above the "
                "%.3f N m the pads can hold; put back",
                reading.torque, reading.limit);
  return text;
}

}  // namespace binpick::sim
