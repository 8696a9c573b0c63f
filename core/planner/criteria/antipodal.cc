// Nguyen (1988), "Constructing force-closure grasps": two contacts are in force closure
// when the line joining them lies inside both friction cones, so the angle between the
// closing direction and that line (and each contact normal) is the usual antipodal
// measure. The contact patches are the grasp's contact segments: the line joins their
// midpoints; a segment shorter than 1e-9 m (a vertex contact) has the pad's normal.
#include <algorithm>
#include <cmath>

#include "core/planner/criteria/criteria.h"

namespace binpick::core {
namespace {

// |cos| of the angle between the unit closing direction n and the normal of segment s.
double NormalAlignment(const Segment2& s, const Vec2& n) {
  const Vec2 d = s.b - s.a;
  if (!(d.norm() > 1e-9)) return 1.0;
  return std::abs(Cross(d.normalized(), n));  // normal = d turned by 90 degrees
}

}  // namespace

double AntipodalScore(const Grasp& grasp, const RankingContext& /*context*/) {
  const Vec2 n = LeftNormal(grasp.theta);
  const Vec2 m1 = 0.5 * (grasp.contacts[0].a + grasp.contacts[0].b);
  const Vec2 m2 = 0.5 * (grasp.contacts[1].a + grasp.contacts[1].b);
  const Vec2 line = m2 - m1;
  const double along = line.norm() > 1e-12 ? std::abs(line.normalized().dot(n)) : 1.0;
  return std::min({along, NormalAlignment(grasp.contacts[0], n),
                   NormalAlignment(grasp.contacts[1], n)});
}

}  // namespace binpick::core
