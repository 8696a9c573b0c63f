#include "sim/pick/hand_sensing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace binpick::sim {

bool Touches(const HandSensing& hand) {
  return hand.fingers[0].force > 0.0 || hand.fingers[1].force > 0.0 || hand.palm.force > 0.0;
}

double HighestContactZ(const HandSensing& hand) {
  double z = std::numeric_limits<double>::quiet_NaN();
  for (const ContactSensing* c : {&hand.fingers[0], &hand.fingers[1], &hand.palm}) {
    // NaN (no contact) loses every comparison: std::isnan(z) picks the first real one.
    if (c->force > 0.0 && (std::isnan(z) || c->high_z > z)) z = c->high_z;
  }
  return z;
}

LandingVerdict JudgeLanding(const HandSensing& hand, const LandingPlan& plan) {
  const double z = HighestContactZ(hand);
  if (std::isnan(z)) return LandingVerdict::kClose;  // nothing touched: nothing in the way.
  return z <= plan.contact_top_z + plan.tolerance ? LandingVerdict::kClose : LandingVerdict::kAbort;
}

bool OriginAboveFloor(const OriginReading& origin) {
  return origin.origin_z > origin.floor_z + kFloorNoiseSigmas * origin.sigma_z;
}

std::string OriginOnFloorReason(const OriginReading& origin) {
  char text[160];
  std::snprintf(text, sizeof text,
                "the silhouette's origin (z = %.4f m) is within %.0f sigma_z (%.4f m) of the "
                "bin floor (z = %.4f m)",
                origin.origin_z, kFloorNoiseSigmas, kFloorNoiseSigmas * origin.sigma_z,
                origin.floor_z);
  return text;
}

}  // namespace binpick::sim
