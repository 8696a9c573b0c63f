#include "core/geometry/geometry.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace binpick::core {

double WrapAngle(double angle) {
  constexpr double kTwoPi = 2.0 * M_PI;
  double wrapped = std::fmod(angle + M_PI, kTwoPi);
  if (wrapped <= 0.0) wrapped += kTwoPi;
  return wrapped - M_PI;
}

std::vector<Vec2> FarthestFirst(std::vector<Vec2> points) {
  // nearest[i]: squared distance from points[i] to the nearest point already placed.
  std::vector<double> nearest(points.size(), std::numeric_limits<double>::infinity());
  for (size_t placed = 1; placed < points.size(); ++placed) {
    size_t next = placed;
    for (size_t i = placed; i < points.size(); ++i) {
      nearest[i] = std::min(nearest[i], (points[i] - points[placed - 1]).squaredNorm());
      if (nearest[i] > nearest[next]) next = i;
    }
    std::swap(points[placed], points[next]);
    std::swap(nearest[placed], nearest[next]);
  }
  return points;
}

}  // namespace binpick::core
