// Silhouettes: one or more non-crossing polylines in the horizontal plane, in metres.
//
// Convention (checked by NormalizeSilhouette): the part lies on the LEFT of every
// oriented edge, y up. Closed outer contours run counter-clockwise, holes clockwise; an
// open chain has the part on its left.
#pragma once

#include <vector>

#include "core/geometry.h"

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

}  // namespace binpick::core
