#include "core/planner/criteria/convex_hull3.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace binpick::core {
namespace {

// Area of the convex polygon formed by `on` (points on one plane with unit normal n):
// sorted by angle around their mean in the plane, then the shoelace formula.
double PlanarPolygonArea(std::vector<Vec3> on, const Vec3& n) {
  if (on.size() < 3) return 0.0;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : on) mean += p;
  mean /= static_cast<double>(on.size());
  const Vec3 e1 = n.unitOrthogonal();
  const Vec3 e2 = n.cross(e1);
  std::sort(on.begin(), on.end(), [&](const Vec3& a, const Vec3& b) {
    return std::atan2((a - mean).dot(e2), (a - mean).dot(e1)) <
           std::atan2((b - mean).dot(e2), (b - mean).dot(e1));
  });
  double twice = 0.0;
  for (size_t i = 0; i < on.size(); ++i) {
    const Vec3& a = on[i];
    const Vec3& b = on[(i + 1) % on.size()];
    twice += (a - mean).cross(b - mean).dot(n);
  }
  return 0.5 * std::abs(twice);
}

}  // namespace

std::vector<HullFacet> HullFacets(const std::vector<Vec3>& points, double tolerance) {
  std::vector<HullFacet> facets;
  const size_t n = points.size();
  if (n < 4) return facets;
  double extent = 0.0;
  for (const Vec3& p : points) extent = std::max(extent, (p - points[0]).norm());
  if (!(extent > 0.0)) return facets;
  const double eps = tolerance * extent;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      for (size_t k = j + 1; k < n; ++k) {
        Vec3 normal = (points[j] - points[i]).cross(points[k] - points[i]);
        const double len = normal.norm();
        if (!(len > eps * extent)) continue;  // eps * extent: an area  // (nearly) collinear triple
        normal /= len;
        double offset = normal.dot(points[i]);
        bool above = false, below = false;
        for (const Vec3& p : points) {
          const double s = normal.dot(p) - offset;
          above = above || s > eps;
          below = below || s < -eps;
        }
        if (above && below) continue;  // not a supporting plane
        if (!above && !below) return {};  // every point on one plane: flat hull
        if (above) {
          normal = -normal;
          offset = -offset;
        }
        const bool seen = std::any_of(facets.begin(), facets.end(), [&](const HullFacet& f) {
          return f.normal.dot(normal) > 1.0 - 1e-12 && std::abs(f.offset - offset) <= eps;
        });
        if (seen) continue;
        std::vector<Vec3> on;
        for (const Vec3& p : points) {
          if (std::abs(normal.dot(p) - offset) <= eps) on.push_back(p);
        }
        facets.push_back({normal, offset, PlanarPolygonArea(std::move(on), normal)});
      }
    }
  }
  return facets;
}

double HullVolume(const std::vector<Vec3>& points) {
  const std::vector<HullFacet> facets = HullFacets(points);
  if (facets.empty()) return 0.0;
  // Pyramids from the centroid of the points (inside the hull) to every facet.
  Vec3 inside = Vec3::Zero();
  for (const Vec3& p : points) inside += p;
  inside /= static_cast<double>(points.size());
  double volume = 0.0;
  for (const HullFacet& f : facets) volume += f.area * (f.offset - f.normal.dot(inside)) / 3.0;
  return volume;
}

double OriginDepth(const std::vector<Vec3>& points) {
  const std::vector<HullFacet> facets = HullFacets(points);
  if (facets.empty()) return 0.0;
  double depth = std::numeric_limits<double>::infinity();
  for (const HullFacet& f : facets) depth = std::min(depth, f.offset);  // distance of 0
  return depth > 0.0 ? depth : 0.0;
}

}  // namespace binpick::core
