// Silhouettes: one or more non-crossing polylines in the horizontal plane, in metres.
//
// Convention (checked by NormalizeSilhouette): the part lies on the LEFT of every
// oriented edge, y up. Closed outer contours run counter-clockwise, holes clockwise; an
// open chain has the part on its left.
#pragma once

#include <vector>

#include "core/geometry/geometry.h"

namespace binpick::core {

struct Contour {
  std::vector<Vec2> points;
  bool closed = true;  ///< closed: the last point joins the first.
};

struct Silhouette {
  std::vector<Contour> contours;
};

/// Returns the silhouette with duplicate and collinear points removed and closed
/// contours oriented (outer counter-clockwise, holes clockwise; a contour is a hole when
/// it lies inside an odd number of others). Open chains keep their direction.
/// Throws InputError naming the contour and point for NaN/inf coordinates, a contour
/// with fewer than two distinct points (three for a closed one), zero area, or crossing
/// polylines (within one contour or between two).
Silhouette NormalizeSilhouette(const Silhouette& input);

/// Signed area of a closed contour, > 0 when counter-clockwise (open contours: as if closed).
double SignedArea(const Contour& contour);

/// Winding test: true when `p` lies strictly inside the closed contour (even-odd rule;
/// points on the boundary give either answer).
bool ContourContains(const Contour& contour, const Vec2& p);

/// Even-odd over the silhouette's closed contours: inside the part's outline (open chains
/// bound no area and are ignored).
bool SilhouetteContains(const Silhouette& silhouette, const Vec2& p);

/// Whether the silhouette bounds an area (has a closed contour).
bool HasClosedContour(const Silhouette& silhouette);

/// Whether `p` lies on the part's side of every closed contour of a traced silhouette,
/// whose contours have the part on their left (the break-point follower's convention,
/// before NormalizeSilhouette orients them by nesting): inside each counter-clockwise
/// contour, outside each clockwise one. For a closed outline with holes that is "inside
/// it, outside its holes"; for one whose outer boundary stayed open (the trace ran into
/// the bin wall or out of budget) but whose holes closed, "outside the holes", where
/// SilhouetteContains would put the whole part outside. True when no contour is closed.
bool OnPartSide(const Silhouette& traced, const Vec2& p);

/// Distance from `p` to the nearest edge of any contour (infinity when there is none).
double DistanceToOutline(const Silhouette& silhouette, const Vec2& p);

/// Area moments of the region bounded by the closed contours of a normalised silhouette
/// (holes subtract). Open chains do not bound area and are ignored.
struct AreaMoments {
  double area = 0.0;                       ///< m^2, > 0 for a non-empty part.
  Vec2 centroid = Vec2::Zero();            ///< area centroid, m.
  double ixx = 0.0, iyy = 0.0, ixy = 0.0;  ///< central second moments: integrals of
                                           ///< (y-cy)^2, (x-cx)^2 and (x-cx)(y-cy), m^4.
  /// Direction (radians, in (-pi/2, pi/2]) of the principal axis of least inertia: the
  /// axis the part is longest along. 0 when the moments are isotropic.
  double principal_axis = 0.0;
};
AreaMoments ComputeAreaMoments(const Silhouette& silhouette);

}  // namespace binpick::core
