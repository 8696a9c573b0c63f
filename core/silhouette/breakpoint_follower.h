// Break-point following (paper section II): the silhouette of a workpiece on top of the
// heap from a few hundred single range measurements.
//
//   i)   measure n random points of the search region; the highest is the origin;
//   ii)  choose a direction (seeded, random);
//   iii) march from the origin in that direction until a jump larger than dz; a break
//        farther than d from the origin counts as "no break in this direction";
//   iv)  follow the break both ways, measuring top and bottom points alternately and
//        locating each break point by bisection, until no break is found (or the chain
//        closes, or leaves the disc of radius d around the origin);
//   v)   record the angular sector, seen from the origin, that the chain covers (a
//        single angle when iii) failed);
//   vi)  stop when the observed directions are enough (see the stopping rule in
//        BreakpointParams); otherwise march along the bisector of the largest
//        unobserved sector and go to iii).
//
// Frame and units: world frame, x and y horizontal, z up; metres and radians.
// Output chains have the part on their LEFT (closed outer contours counter-clockwise,
// holes clockwise, y up), the convention of core/silhouette.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/silhouette.h"
#include "core/silhouette/range_sensor.h"

namespace binpick::core {

/// Every parameter of the search. Defaults suit the paper's bin (75 cm wide) with parts
/// up to 20 cm across and a sensor with up to 3 mm noise. All lengths in metres.
struct BreakpointParams {
  /// n of step i): random points measured to choose the origin.
  int num_random_points = 20;
  /// When the floor height is known and all n points lie on the floor (a sparse pile),
  /// more random points are drawn, one at a time, until one lies above it: at most this
  /// many points in all (never fewer than num_random_points).
  int max_random_points = 400;
  /// Δz: a height jump larger than this between neighbouring measurements is a break.
  /// Must exceed the sensor noise by a wide margin (>= 5 sigma of the difference of two
  /// readings); parts thinner than dz are not separated from what they lie on.
  double dz = 0.02;
  /// Spacing of the measurements of step iii), the march from the origin.
  double march_step = 0.01;
  /// Distance between successive break points along a break (step iv), and the step
  /// the follower starts with and falls back to at corners.
  double follow_step = 0.02;
  /// Along a straight break the step doubles, up to this many times follow_step; it
  /// halves on a bend and falls back to follow_step at a corner, and a long step that
  /// turned a corner is taken again at follow_step. 1 keeps the step fixed.
  double max_follow_step_ratio = 4.0;
  /// Chord of the first probe beside the predicted break point: after the probe straight
  /// ahead, one this far to the side where the break should be, so a straight break is
  /// bracketed this tightly and bisected in a few readings. 0 turns by turn_step at once.
  double bracket_probe = 0.004;
  /// d: breaks farther than this from the origin are ignored (step iii) and end a
  /// chain (step iv). Should exceed the largest part size seen from inside the part.
  double max_distance = 0.25;
  /// Break points are located by bisection until the bracket is shorter than this.
  double bisection_accuracy = 0.001;
  /// Stopping rule (step vi): end when the largest unobserved sector, seen from the
  /// origin, is at most this (radians) ...
  double max_unobserved_sector = 0.5235987755982988;  // 30 degrees
  /// ... and at least this many marches (step iii) were made. 1 is the paper's rule: a
  /// closed chain around the origin observes every direction, and the search ends. More
  /// marches go on past the first closed chain to look for holes and further chains (they
  /// stop at known chains): a hole is found only where a march crosses it.
  int min_directions = 1;
  /// When this many marches in a row (the first ones, 90 degrees apart) find no break
  /// within d, the origin is on a surface larger than any part: stop, no workpiece.
  int empty_directions = 4;
  /// Hard cap on the number of marches.
  int max_directions = 24;
  /// When following, the search for the next break point turns at most this far
  /// (radians) either side of the current heading before the chain ends.
  double max_turn = 2.0943951023931957;  // 120 degrees
  /// Angular step of that search (radians).
  double turn_step = 0.5235987755982988;  // 30 degrees
  /// Tolerance of the piecewise-linear approximation of the chains (Douglas-Peucker).
  double polyline_tolerance = 0.002;
  /// Corner refinement (no measurements): where the chain turns by more than this
  /// (radians) between two break points, the corner the chord cuts off is put back at
  /// the intersection of the neighbouring edges' lines. <= 0 disables it.
  double corner_min_turn = 0.4363323129985824;  // 25 degrees
  /// A march or follow step that hits a surface higher than the current one by more
  /// than dz moves the origin onto it and starts again (a part partly under another:
  /// isolate the upper); at most this many times.
  int max_restarts = 3;
  /// Budget: the extraction stops (keeping what it found) after this many measurements.
  int max_measurements = 3000;
};

/// Throws InputError naming the field and value for a parameter out of range (non-finite
/// or non-positive lengths, n < 1, dz <= 0, bisection_accuracy >= follow_step, ...).
void ValidateBreakpointParams(const BreakpointParams& params);

/// Where to search: the random points of step i) are drawn in the rectangle
/// [min_W, max_W] (normally the bin's inner floor, or a height map's extent).
struct SearchRegion {
  Vec2 min_W = Vec2::Zero();
  Vec2 max_W = Vec2::Zero();
  /// Height of the bin floor, if known: an origin within dz of it is "no workpiece".
  std::optional<double> floor_z;
  /// If set, the bin's inner rectangle [interior_min_W, interior_max_W]: an origin
  /// outside it lies on the bin wall and is "no workpiece".
  std::optional<Vec2> interior_min_W;
  std::optional<Vec2> interior_max_W;
  /// Areas already dealt with (e.g. a part found earlier that could not be grasped): no
  /// random point is drawn inside them, and a higher surface met inside them bounds the
  /// part being followed, like the bin wall, instead of becoming the new origin.
  struct Disc {
    Vec2 center_W = Vec2::Zero();
    double radius = 0.0;
  };
  std::vector<Disc> excluded;
};

enum class BreakpointStatus {
  kOk,           ///< at least one chain of break points was found.
  kNoWorkpiece,  ///< the origin is on the floor, a wall, or a surface larger than any part.
};

/// "ok" or "no_workpiece".
const char* BreakpointStatusName(BreakpointStatus status);

/// What a measurement was for (for the trace and the SVG).
enum class MeasurementKind { kRandom, kMarch, kFollow, kBisect };

struct MeasurementRecord {
  Vec2 target_W = Vec2::Zero();  ///< where the beam was aimed.
  std::optional<Vec3> p_WS;      ///< the measured point, nullopt for no return.
  MeasurementKind kind = MeasurementKind::kRandom;
};

/// The measurements of a trace of one kind.
std::int64_t CountMeasurements(const std::vector<MeasurementRecord>& trace, MeasurementKind kind);

/// A chain of located break points, part on the left.
struct BreakChain {
  std::vector<Vec2> points;
  bool closed = false;  ///< the chain returned to its start.
};

struct BreakpointResult {
  BreakpointStatus status = BreakpointStatus::kNoWorkpiece;
  /// Why there is no workpiece (empty when status is kOk).
  std::string reason;
  /// The origin of the search (the highest random point, or the surface it moved to).
  Vec3 origin_W = Vec3::Zero();
  /// Raw break points, in the order of `silhouette.contours`.
  std::vector<BreakChain> chains;
  /// The chains approximated by polylines (corners refined, polyline_tolerance, edges
  /// least-squares fitted), part on the left; closed contours first, largest first.
  /// Accepted by NormalizeSilhouette: a contour that would cross itself or an earlier one
  /// is replaced by the subsequence of its break points, or dropped with its chain.
  Silhouette silhouette;
  /// Number of measurements made (== trace.size()).
  std::int64_t measurements = 0;
  /// Number of times the origin moved onto a higher surface.
  int restarts = 0;
  /// Every measurement, in order.
  std::vector<MeasurementRecord> trace;
};

/// The disc around a search's result (its origin and every break point), grown by
/// `margin`: to exclude that part from a later search.
SearchRegion::Disc DiscAround(const BreakpointResult& result, double margin);

/// Runs steps i)-vi) against `sensor`. Deterministic for a given seed and sensor.
/// Never throws for what the scene looks like (no workpiece, no returns): see status.
/// Throws InputError for invalid params or an empty/non-finite region.
BreakpointResult FollowBreakpoints(RangeSensor& sensor, const SearchRegion& region,
                                   const BreakpointParams& params, std::uint64_t seed);

}  // namespace binpick::core
