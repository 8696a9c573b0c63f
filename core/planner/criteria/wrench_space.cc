#include "core/planner/criteria/wrench_space.h"

#include <cmath>

namespace binpick::core {

double WrenchFriction(const Grasper& grasper) {
  return grasper.friction > 0.0 ? grasper.friction : kFallbackFriction;
}

double TorqueScale(const RankingContext& context) {
  return context.radius_of_gyration > 0.0 ? context.radius_of_gyration : 1.0;
}

std::vector<Vec3> ContactWrenches(const std::array<Segment2, 2>& contacts, double theta,
                                  const Vec2& centroid, double mu, double rho) {
  const Vec2 t = Direction(theta);
  const Vec2 n = LeftNormal(theta);
  std::vector<Vec3> wrenches;
  for (int finger = 0; finger < 2; ++finger) {
    const Segment2& s = contacts[static_cast<size_t>(finger)];
    const Vec2 push = finger == 0 ? n : Vec2(-n);
    std::vector<Vec2> points{s.a};
    if ((s.b - s.a).norm() > 1e-9) points.push_back(s.b);
    for (const Vec2& p : points) {
      const Vec2 r = p - centroid;
      for (const double side : {-1.0, 1.0}) {
        const Vec2 f = push + side * mu * t;
        wrenches.emplace_back(f.x(), f.y(), (r.x() * f.y() - r.y() * f.x()) / rho);
      }
    }
  }
  return wrenches;
}

double EpsilonOf(const std::vector<Vec3>& wrenches) { return OriginDepth(wrenches); }

}  // namespace binpick::core
