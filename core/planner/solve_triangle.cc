// Triangle (S, V): an edge against a vertex, solved as a flat valley at the edge's own
// orientation.
#include <algorithm>
#include <cmath>

#include "core/planner/internal/solvers.h"

namespace binpick::core::planner {

void SolveTriangle(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const double theta = ctx.set.primitives[p].a;
  const Interval v = ctx.orientation[q];
  const Interval vs = IntersectCircular({theta, theta}, {v.lo - M_PI, v.hi - M_PI});
  if (vs.Empty()) return;
  // theta + pi inside the V's range; the half-range is bounded by the friction cone and
  // the V's range on both sides.
  const Interval around =
      IntersectCircular({theta - M_PI, theta + M_PI}, {v.lo - M_PI, v.hi - M_PI});
  const double cone = std::atan(ctx.grasper.friction);
  const double half = std::max(0.0, std::min({cone, theta - around.lo, around.hi - theta}));
  const Frame frame{theta, ctx.frames[p].u, ctx.frames[p].n};  // = FrameAt(theta)
  SolveValley(ctx, GraspType::kTriangle, p, q, theta, half, out, &frame);
}

}  // namespace binpick::core::planner
