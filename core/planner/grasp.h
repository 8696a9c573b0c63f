// Stable two-finger grasps on a silhouette (paper section III and appendix).
//
// Frames and conventions (see README "Planner conventions"):
// - A grasp at orientation theta has finger 1 with contact edge along u = (cos, sin)(theta),
//   closing along its left normal n = (-sin, cos)(theta); finger 2 faces it (theta + pi)
//   and closes along -n. The jaws are segments of length finger_length centred on the
//   line through `center` along n.
// - delta = center . u(theta): the lateral coordinate of the jaws' midpoints in the frame
//   turned by theta (the paper's delta_1; delta_2 = -delta_1).
// - aperture: the distance between the two contact lines, > 0.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/silhouette.h"
#include "core/planner/primitives.h"

namespace binpick::core {

/// The paper's finger positions on a straight primitive (Grasper::min_jaw_overlap).
constexpr double kPaperJawRule = std::numeric_limits<double>::infinity();

/// The two-finger parallel grasper.
struct Grasper {
  double finger_length = 0.03;     ///< L: length of the contact edge, m.
  double finger_thickness = 0.01;  ///< jaw thickness behind the contact edge, m.
  double max_opening = 0.12;       ///< largest aperture, m.
  double friction = 0.0;           ///< Coulomb mu >= 0 between pad and part; 0 = paper.
  /// M: how much of a jaw must rest on a straight primitive (S) of length l. A jaw at
  /// lateral offset delta overlaps the edge (its projection, midpoint d) over
  /// min(delta + L/2, d + l/2) - max(delta - L/2, d - l/2); the overlap must be at least
  /// min(M, l, L). The default, kPaperJawRule (M = infinity, or any M >= L), is the
  /// paper's condition ii, |delta - d| <= |l - L| / 2: the whole jaw on the edge when
  /// l >= L, the whole edge under the jaw when l < L. A finite M lets the jaw hang over a
  /// convex end down to an overlap of M; M = 0 (any positive overlap) was the planner's
  /// rule before 0.2.0.
  double min_jaw_overlap = kPaperJawRule;
};

/// Throws InputError unless every field is finite (min_jaw_overlap may be +infinity) and
/// finger_length, finger_thickness and max_opening are > 0, friction and min_jaw_overlap
/// >= 0.
void ValidateGrasper(const Grasper& grasper);

enum class GraspType { kTrapezoid, kTriangle, kButterfly, kTunnel };

const char* GraspTypeName(GraspType type);  ///< "trapezoid", "triangle", ...

struct Grasp {
  GraspType type = GraspType::kTrapezoid;
  std::array<int, 2> primitives{};   ///< indices into the primitive list, finger 1 then 2.
  Interval theta_range;              ///< allowed theta (tolerance Delta theta = width).
  Interval delta_range;              ///< allowed delta at the representative theta (Delta delta).
  double theta = 0.0;                ///< representative orientation.
  double delta = 0.0;                ///< representative lateral offset.
  Vec2 center = Vec2::Zero();        ///< midpoint between the two contact lines at (theta, delta).
  double aperture = 0.0;             ///< jaw distance at the representative pose, m.
  std::array<Segment2, 2> contacts;  ///< contact of finger 1 and finger 2 on the part.
  double score = 0.0;                ///< filled by a ranking criterion; higher is better.
};

/// Every stable grasp, each listed once, sorted by (primitives[0], primitives[1], theta). O(n log
/// n): the primitives are sorted by orientation and only pairs inside the allowed angular window
/// are tested. Expects a normalised silhouette.
std::vector<Grasp> FindGrasps(const Silhouette& silhouette, const Grasper& grasper);

/// The same grasps by testing all pairs, O(n^2); the reference for tests and benchmarks.
std::vector<Grasp> FindGraspsAllPairs(const Silhouette& silhouette, const Grasper& grasper);

/// Whether GraspAtDelta can move `g` along its jaws: a trapezoid or a triangle, whose
/// valley is flat in delta (theta and the aperture stay the same over delta_range).
bool SlidesAlongJaws(const Grasp& g);

/// `g` (a grasp of FindGrasps(silhouette, grasper) for which SlidesAlongJaws holds) with
/// its jaws at lateral offset `delta` in g.delta_range, the frame of finger 1 at g.theta:
/// the centre moved along u by delta - g.delta, the contacts those of the jaws there (an
/// S primitive's contact is the part of the edge under the jaw, a V's its vertex), theta,
/// the ranges, aperture and score kept. Every delta of delta_range is a stable position
/// of the paper's section III.2 ("the possible positions of the grasper"), free of the
/// part. `primitives` = SegmentPrimitives(silhouette, grasper), which g.primitives index.
/// Throws InputError for another type, a primitive index out of range or a delta outside
/// delta_range.
Grasp GraspAtDelta(const Grasp& g, double delta, const std::vector<Primitive>& primitives,
                   const Grasper& grasper);

/// Offsets of `g`'s jaws to try when its representative position is ruled out by
/// something outside the part: g.delta + k step for k = +-1, +-2, ... (nearest first, the
/// + side first at equal distance), those within delta_range shrunk by `margin` on each
/// side, at most `max_count`. Empty unless SlidesAlongJaws(g) and step > 0.
std::vector<double> SlideOffsets(const Grasp& g, double step, double margin, int max_count);

/// Reach of a grasp: two contacts of one grasp are never farther apart than
/// hypot(max_opening, finger_length). Used to bucket primitives spatially.
double GraspReach(const Grasper& grasper);

}  // namespace binpick::core
