// The lift check at the end of the slow first guarded_height of the lift: whether the
// part the pick is for came up with the hand.
//
// The search's origin lies on that part: it is the highest point of the heap, and the
// silhouette was traced around it. A silhouette that merged the part with a neighbour
// touching it at about its height can give a grasp on the neighbour: the hand then lifts
// the wrong part, and nothing the hand feels tells the two apart. The random-access sensor
// can. The trace's readings on the part's top next to the origin, measured again once the
// hand has lifted, must have risen with it; if most of them stayed where they were, the
// part is put back (as the hold check does) and the next one tried.
//
// Readings under the hand's footprint are not taken: the hand hides them from the sensor
// head. Every input is a laser reading, the trace or the grasp's geometry: no body id
// (sim/pick/hand_sensing.h's rule). See docs/pick.md, "Lift check".
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/silhouette/breakpoint_follower.h"
#include "sim/pick/execution.h"
#include "sim/pick/grasp_verification.h"
#include "sim/sensor/laser_sensor.h"

namespace binpick::sim {

/// The hand seen from above: a rectangle centred on the grasp, half_extents along
/// u = (cos, sin)(theta) and n (the palm: sim/pick/gripper_model.h's PalmHalfExtents).
struct HandFootprint {
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  double theta = 0.0;
  Eigen::Vector2d half_extents = Eigen::Vector2d::Zero();
  /// Within `margin` of the rectangle, or inside it.
  bool Covers(const Eigen::Vector2d& p_W, double margin) const;
};

/// A point on the part's top measured by the search, to be measured again after the lift.
struct LiftProbe {
  Eigen::Vector2d xy_W = Eigen::Vector2d::Zero();
  double z_before = 0.0;
};

/// How the probes are chosen (none when the hand's footprint, grown by `hand_margin`,
/// covers the origin: the check is about the part there): the search's readings within
/// `dz` of the origin's height; farther than `outline_tolerance` from the outline and on
/// the origin's side of its closed contours (inside them, or outside them all when the
/// outline's outer boundary stayed open round closed holes, or when the contour that
/// closed is a neighbour's, traced beside the origin); outside the hand's footprint grown
/// by `hand_margin`; within `max_distance` of the origin; the `count` nearest the origin,
/// no two closer than `spacing`.
struct LiftProbeOptions {
  double dz = 0.02;
  double outline_tolerance = 0.003;
  double hand_margin = 0.01;
  double max_distance = 0.03;
  double spacing = 0.01;
  int count = 6;
};

std::vector<LiftProbe> SelectLiftProbes(const core::BreakpointResult& search,
                                        const core::Silhouette& outline,
                                        const HandFootprint& hand,
                                        const LiftProbeOptions& options);

/// The probes measured again after the hand rose by `lift` (m). A probe
///  - rose: its new reading is at least kRoseFraction of the lift above its old one (the
///    part is in the hand);
///  - left: as far below it (the part has gone from there, and the beam now reaches what
///    it lay on: it slid off a neighbour the hand lifted from under it, or swung in the
///    fingers);
///  - stayed: within kStayedTolerance of it (a few times the sensor's sigma_z: nothing
///    there moved);
///  - moved otherwise (a part lifted at one end pivots on the pile; a neighbour dragged).
/// No return counts as unread.
struct LiftReading {
  int rose = 0;
  int left = 0;
  int stayed = 0;
  int moved = 0;
  int unread = 0;
  double lift = 0.0;
  int moved_up = 0;  ///< of `moved`, those that rose (by more than kStayedTolerance).
  int rose_fully = 0;  ///< of `rose`, those that rose by kFullRiseFraction of the lift.
  /// Of the read probes within kTopBand of the highest one's old height (the top of the
  /// part at the origin, beside lower readings that may lie on what it rests on), how
  /// many were read, and how many sank by more than kStayedTolerance.
  int top_read = 0;
  int top_sank = 0;
  /// The probes that gave a reading.
  int Read() const { return rose + left + stayed + moved; }
};
inline constexpr double kRoseFraction = 0.5;
inline constexpr double kFullRiseFraction = 0.8;
inline constexpr double kStayedTolerance = 0.003;
inline constexpr double kTopBand = 0.005;

LiftReading ReadLift(const std::vector<LiftProbe>& probes, double lift,
                     const HeightReading& height);

/// At least this many probes must be read for the check to decide.
inline constexpr int kMinLiftProbesRead = 2;

/// Put back when at least kMinLiftProbesRead probes were read and fewer than half of them
/// rose: the part next to the origin did not come up with the hand. A probe that left says
/// only that the part has gone from there: it may hang from the fingers, or it slid off
/// the neighbour the grasp lifted from under it. Only a rise says the hand has it (a part
/// put back from the hand is tried again later; a wrong part ends the trial).
/// Before the last look, two readings ask for another look higher up (kLookAgain): one
/// that would put back but has probes that rose part of the way (a long part lifted at
/// one end pivots on the pile, and its readings next to the origin rise by less than half
/// the lift until it hangs from the fingers), and one that would hold but where fewer than
/// half of the probes rose by kFullRiseFraction of the lift (a part riding on the
/// neighbour the hand lifted rises part of the way, then slides off).
/// More than half of the probes read at the top (at least kMinLiftProbesRead of them)
/// sunk also put back, however many others rose: a part in the hand cannot go down while
/// the hand goes up. The hand lifted what the part at the origin lay on (the risen probes
/// are lower readings on that), and the part slides off it.
LiftVerdict JudgeLift(const LiftReading& reading, bool last_look = true);

/// The check a pick runs (PickRequest::lift_check): `probes` measured again with `sensor`
/// (built on the pick's mjData; not owned, must outlive the pick) at each look, judged by
/// JudgeLift.
std::function<LiftAnswer(const mjData&, double lift, bool last_look)> MakeLiftCheck(
    std::vector<LiftProbe> probes, LaserSensor* sensor);

/// "lift check: 1 of the 5 readings next to the origin rose with the hand or left (lifted
/// 50 mm); put back" for a record's detail.
std::string LiftCheckReason(const LiftReading& reading);

}  // namespace binpick::sim
