// Small builders shared by the planner tests: a silhouette of one closed polygon and a
// grasper of given finger sizes.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"

namespace binpick::test_support {

/// One closed contour, the points as given (not normalised: orientation and order kept).
inline core::Silhouette ClosedPolygon(std::vector<core::Vec2> points) {
  core::Silhouette s;
  s.contours.push_back({std::move(points), true});
  return s;
}

/// ClosedPolygon, normalised as the planner wants it (counter-clockwise outer contour).
inline core::Silhouette NormalizedPolygon(std::vector<core::Vec2> points) {
  return core::NormalizeSilhouette(ClosedPolygon(std::move(points)));
}

inline core::Grasper MakeGrasper(double length, double thickness, double opening) {
  core::Grasper g;
  g.finger_length = length;
  g.finger_thickness = thickness;
  g.max_opening = opening;
  return g;
}

/// Seeded star polygons of n vertices at radius in [1 - jitter, 1] x `radius`, with an
/// optional regular hole, normalised; their own stream (splitmix64).
inline std::uint64_t StarMix(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline double StarUnit(std::uint64_t* state) {
  return static_cast<double>(StarMix(state) >> 11) * 0x1.0p-53;
}

inline core::Silhouette RandomStar(std::uint64_t seed, int n, double radius, double jitter,
                                   bool hole) {
  std::uint64_t state = seed;
  core::Silhouette s;
  core::Contour outer;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * (i + 0.8 * StarUnit(&state)) / n;
    const double r = radius * (1.0 - jitter + jitter * StarUnit(&state));
    outer.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  s.contours.push_back(outer);
  if (hole) {
    core::Contour h;
    const int m = 3 + static_cast<int>(StarMix(&state) % 5);
    const double r = radius * (1.0 - jitter) * 0.5;
    for (int i = 0; i < m; ++i) {
      const double a = 2.0 * M_PI * i / m;
      h.points.push_back({r * std::cos(a), r * std::sin(a)});
    }
    s.contours.push_back(h);
  }
  return core::NormalizeSilhouette(s);
}

}  // namespace binpick::test_support
