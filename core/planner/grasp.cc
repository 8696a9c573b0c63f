// Stable two-finger grasps: pairing of primitives (section III.2, appendix), in the
// general case. Conventions: core/planner/grasp.h, core/planner/primitives.h, README "Planner
// conventions".
//
// A pose is a local minimum of the aperture w = t2 - t1 when, with t1 the minimum of the
// heights of finger 1's active contact points and t2 the maximum of finger 2's, the convex
// hulls of the gradients d(height)/d(theta, delta) of the two fingers' contact points meet
// (w is a max of smooth functions). A contact point p at lateral coordinate s, height y,
// on a line of slope k (dy/ds in the finger frame; k = 0 for a vertex or a flush edge)
// has gradient (-s - y k, k). This gives, per configuration:
// - trapezoid (S, S): the two contact intervals overlap (flat in delta);
// - triangle (S, V): the vertex projects inside the S contact (flat in delta);
// - tunnel (S, C): the point where the two leg normals at the bridge ends meet projects
//   inside the S contact (strict minimum);
// - butterfly (C, C): the two gradient segments cross (strict minimum).
#include "core/planner/grasp.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/checks.h"
#include "core/planner/internal/context.h"
#include "core/planner/internal/solvers.h"

namespace binpick::core {

namespace planner {

bool Admissible(const Context& ctx, int p, int q) {
  const PrimitiveType a = ctx.set.primitives[p].type, b = ctx.set.primitives[q].type;
  using T = PrimitiveType;
  if (a == T::kStraight && b == T::kStraight) return p < q;
  if (a == T::kStraight) return true;  // triangle (S, V) and tunnel (S, C)
  if (a == T::kConcave && b == T::kConcave) return p < q;
  return false;
}

void Solve(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  using T = PrimitiveType;
  const T b = ctx.set.primitives[q].type;
  if (ctx.set.primitives[p].type == T::kStraight) {
    if (b == T::kStraight) SolveTrapezoid(ctx, p, q, out);
    if (b == T::kConvex) SolveTriangle(ctx, p, q, out);
    if (b == T::kConcave) SolveTunnel(ctx, p, q, out);
  } else {
    SolveButterfly(ctx, p, q, out);
  }
}

bool OrientationsMeet(const Context& ctx, int p, int q) {
  const Interval& a = ctx.orientation[p];
  const Interval& b = ctx.orientation[q];
  return !IntersectCircular({a.lo - kPairSlack, a.hi + kPairSlack},
                            {b.lo - M_PI - kPairSlack, b.hi - M_PI + kPairSlack})
              .Empty();
}

/// The grasps collected in `found` (a reused buffer), sorted, in a vector of their size.
std::vector<Grasp> SortedGrasps(std::vector<Grasp>* found) {
  std::sort(found->begin(), found->end(), [](const Grasp& a, const Grasp& b) {
    if (a.primitives != b.primitives) return a.primitives < b.primitives;
    return a.theta < b.theta;
  });
  return std::vector<Grasp>(found->begin(), found->end());
}

}  // namespace planner

void ValidateGrasper(const Grasper& g) {
  constexpr CheckWording kPositive{"grasper ", " must be finite and > 0"};
  RequirePositive(g.finger_length, "finger_length", kPositive);
  RequirePositive(g.finger_thickness, "finger_thickness", kPositive);
  RequirePositive(g.max_opening, "max_opening", kPositive);
  RequireNonNegative(g.friction, "friction", {"grasper ", " must be finite and >= 0"});
  if (g.min_jaw_overlap != kPaperJawRule) {
    RequireNonNegative(g.min_jaw_overlap, "min_jaw_overlap",
                       {"grasper ", " must be >= 0 (or infinite: the paper's rule)"});
  }
}

const char* GraspTypeName(GraspType type) {
  switch (type) {
    case GraspType::kTrapezoid:
      return "trapezoid";
    case GraspType::kTriangle:
      return "triangle";
    case GraspType::kButterfly:
      return "butterfly";
    case GraspType::kTunnel:
      return "tunnel";
  }
  return "?";
}

double GraspReach(const Grasper& grasper) {
  return std::hypot(grasper.max_opening, grasper.finger_length);
}

std::vector<Grasp> FindGraspsAllPairs(const Silhouette& silhouette, const Grasper& grasper) {
  using planner::Admissible;
  using planner::OrientationsMeet;
  using planner::ThreadScratch;
  ValidateGrasper(grasper);
  const planner::Context ctx(silhouette, grasper, &ThreadScratch());
  const int n = static_cast<int>(ctx.set.primitives.size());
  std::vector<Grasp>& grasps = ThreadScratch().grasps;
  grasps.clear();
  for (int p = 0; p < n; ++p) {
    for (int q = 0; q < n; ++q) {
      if (p == q || !Admissible(ctx, p, q) || !OrientationsMeet(ctx, p, q)) continue;
      planner::Solve(ctx, p, q, &grasps);
    }
  }
  return planner::SortedGrasps(&grasps);
}

}  // namespace binpick::core
