// Piecewise-linear approximation of a chain of points with a tolerance (Douglas-Peucker).
// Lengths in metres (any consistent unit works).
#pragma once

#include <vector>

#include "core/geometry/geometry.h"

namespace binpick::core {

/// Returns a subsequence of `points` such that every input point lies within `tolerance`
/// of the approximating polyline (of the closing edge too when `closed`). The first
/// point is kept; for an open chain the last one too. A closed chain keeps at least three
/// points when the input has three non-collinear ones (it never collapses to a segment).
/// Fewer than three points (two for an open chain) are returned unchanged.
/// Throws InputError for a negative or non-finite tolerance or non-finite points.
std::vector<Vec2> ApproximatePolyline(const std::vector<Vec2>& points, double tolerance,
                                      bool closed);

/// Douglas-Peucker segmentation (as ApproximatePolyline), then each edge is the
/// least-squares line through the input points it spans and each vertex the intersection
/// of its two edges' lines. Unlike the subsequence, whose chords all lie inside a convex
/// curve, the fitted polyline straddles the points (no area bias), and noise averages
/// out along each edge. A vertex falls back to the Douglas-Peucker point when the two
/// lines are nearly parallel (under 3 degrees) or meet farther than `max_shift` from it;
/// the ends of an open chain are the end points projected on their edge lines.
/// Throws like ApproximatePolyline, and for a negative or non-finite max_shift.
std::vector<Vec2> FitPolyline(const std::vector<Vec2>& points, double tolerance, bool closed,
                              double max_shift);

/// Distance from `p` to the segment [a, b] (to `a` when a == b).
double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b);

}  // namespace binpick::core
