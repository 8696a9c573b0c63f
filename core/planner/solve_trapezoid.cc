// Trapezoid (S, S): two antiparallel edges, solved as a flat valley.
#include <algorithm>

#include "core/planner/internal/solvers.h"

namespace binpick::core::planner {

void SolveTrapezoid(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const Interval common = IntersectCircular(
      ctx.orientation[p], {ctx.orientation[q].lo - M_PI, ctx.orientation[q].hi - M_PI});
  if (common.Empty()) return;
  const double half = std::max(0.0, 0.5 * common.Width() - kAngleTolerance);
  SolveValley(ctx, GraspType::kTrapezoid, p, q, common.Mid(), half, out);
}

}  // namespace binpick::core::planner
