// Small builders shared by the planner tests: a silhouette of one closed polygon and a
// grasper of given finger sizes.
#pragma once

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

}  // namespace binpick::test_support
