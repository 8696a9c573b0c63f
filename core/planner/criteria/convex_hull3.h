// Convex hull of a small set of points in 3-D, for wrench spaces (criteria/wrench_space.h).
//
// Facets are found by testing every plane through three points (O(n^4)): the wrench sets
// of a two-finger grasp have 8 to 16 points, where this is exact, simple and fast enough.
// Not meant for more than ~64 points.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace binpick::core {

using Vec3 = Eigen::Vector3d;

/// A supporting plane of the hull: normal . x = offset for points on it, normal . x <=
/// offset inside. `normal` is a unit vector pointing out of the hull.
struct HullFacet {
  Vec3 normal = Vec3::Zero();
  double offset = 0.0;
  double area = 0.0;  ///< area of the facet polygon (all the points on the plane)
};

/// The facets of the hull of `points`, each plane once. Empty when the hull has no
/// volume (fewer than 4 points, or all coplanar within `tolerance` relative to the
/// points' extent).
std::vector<HullFacet> HullFacets(const std::vector<Vec3>& points, double tolerance = 1e-12);

/// Volume of the hull; 0 for a degenerate (flat) hull.
double HullVolume(const std::vector<Vec3>& points);

/// Radius of the largest ball centred on the origin inside the hull: the distance from
/// the origin to the nearest facet plane, or 0 when the origin is not strictly inside
/// (or the hull is flat).
double OriginDepth(const std::vector<Vec3>& points);

}  // namespace binpick::core
