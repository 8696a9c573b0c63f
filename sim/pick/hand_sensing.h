// What a cell senses during a pick, and the decisions taken from it.
//
// A real hand knows its own pose (kinematics), its finger opening and the forces on its
// fingers and wrist; its contact sensing cannot tell which part it touched. The decisions
// of a pick are therefore functions of these readings and of the plan alone: the types
// below hold plain numbers (heights, forces, positions) and no body ids, so the code that
// decides has no handle on the scene's parts. Which part was touched or lifted is ground
// truth: it labels the outcome afterwards (sim/pick/execution_phases.cc, Classify), never
// steers the pick.
#pragma once

#include <array>
#include <limits>
#include <string>

namespace binpick::sim {

/// The contact sensing of one finger (or of the hand's palm and body): the total normal
/// force of its contacts, N, and the highest and lowest contact points' heights (world z;
/// NaN when it touches nothing).
struct ContactSensing {
  double force = 0.0;
  double high_z = std::numeric_limits<double>::quiet_NaN();
  double low_z = std::numeric_limits<double>::quiet_NaN();
};

/// One reading of the hand. Fingertip positions are world xyz; `opening` is the distance
/// between the pads, m; `wrist_force` the magnitude of the contact forces' sum on the
/// hand, N; `wrist_torque` the moment of those forces (fingers and palm) about the point
/// midway between the fingertips (the pads' lower ends), world frame, N m.
struct HandSensing {
  std::array<std::array<double, 3>, 2> fingertip_W{};
  double opening = 0.0;
  std::array<ContactSensing, 2> fingers{};
  ContactSensing palm{};
  double wrist_force = 0.0;
  std::array<double, 3> wrist_torque{};
};

/// Whether the hand touches anything: a contact on a finger or on the palm.
bool Touches(const HandSensing& hand);

/// Highest point of contact over the fingers and the palm; NaN when nothing is touched.
double HighestContactZ(const HandSensing& hand);

/// What the guarded descent knows of the planned grasp: the measured top of the part near
/// its contacts (world z) and how far above it a contact still counts as "at the
/// contacts' height" (the laser's noise and the top's slope over the fingers' width).
struct LandingPlan {
  double contact_top_z = 0.0;
  double tolerance = 0.0;
};

/// The guarded descent stopped on a contact: close from here, or abort.
enum class LandingVerdict { kClose, kAbort };

/// A contact at or below contact_top_z + tolerance is where the fingers meet the planned
/// part (its side, its top edge, or what it lies on): close. One higher means something
/// stands above the planned contacts in the fingers' way, whatever it is: abort.
LandingVerdict JudgeLanding(const HandSensing& hand, const LandingPlan& plan);

/// Default LandingPlan::tolerance, m: a few times the laser's sigma_z at the paper's
/// geometry plus the slope of a part's top across a finger's thickness.
inline constexpr double kLandingHeightTolerance = 0.005;

/// What a trial knows of a silhouette's origin before it picks: its measured height, the
/// bin floor's height (the scenario's bin geometry) and the laser's sigma_z there.
struct OriginReading {
  double origin_z = 0.0;
  double floor_z = 0.0;
  double sigma_z = 0.0;
};

/// Standard deviations of the laser's noise within which a reading is the floor.
inline constexpr double kFloorNoiseSigmas = 4.0;

/// Whether the origin stands clear of the floor: origin_z > floor_z + kFloorNoiseSigmas
/// sigma_z. An origin within the floor's noise band is the floor seen through a gap
/// (nothing to pick there); any other is a workpiece's surface, as far as a cell can tell.
bool OriginAboveFloor(const OriginReading& origin);

/// "z = ... m is within ... of the floor" for a record's detail.
std::string OriginOnFloorReason(const OriginReading& origin);

}  // namespace binpick::sim
