// Basic 2-D geometry shared by the planner and the silhouette extraction.
// Frame: right-handed, x and y horizontal, z up; lengths in metres, angles in radians.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace binpick::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Closed interval [lo, hi]; empty when lo > hi.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  double Width() const { return hi - lo; }
  double Mid() const { return 0.5 * (lo + hi); }
  bool Contains(double x, double tolerance = 0.0) const {
    return x >= lo - tolerance && x <= hi + tolerance;
  }
  bool Empty() const { return lo > hi; }
};

/// An oriented segment from `a` to `b`.
struct Segment2 {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
};

/// Unit direction (cos a, sin a).
inline Vec2 Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// Left normal of Direction(angle): (-sin a, cos a).
inline Vec2 LeftNormal(double angle) { return {-std::sin(angle), std::cos(angle)}; }

/// z of the 2-D cross product a x b: > 0 when b turns left from a.
inline double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Angle wrapped to (-pi, pi].
double WrapAngle(double angle);

/// The points reordered so that each is the one farthest from all before it (the first
/// stays first). Checked in this order, a grid meets an obstacle that covers part of it
/// after a few points instead of a row-by-row sweep.
std::vector<Vec2> FarthestFirst(std::vector<Vec2> points);

}  // namespace binpick::core
