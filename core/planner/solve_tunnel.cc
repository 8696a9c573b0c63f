// Tunnel (S, C): an edge against a bridged notch, at the edge's own orientation; a strict
// minimum where the normals of the two legs at the bridge ends meet inside the S contact.
#include <algorithm>
#include <cmath>

#include "core/planner/internal/finger.h"
#include "core/planner/internal/solvers.h"

namespace binpick::core::planner {

void SolveTunnel(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const double theta = ctx.set.primitives[p].a;
  const double phi2 = theta + M_PI;
  if (!AngleIn(phi2, ctx.set.geometry[q].ends_within)) return;  // bridge invalid
  const Frame fr2 = FrameAt(phi2);
  // = BridgeFor(ctx, q, theta, true)
  const Bridge b =
      BridgeAtCosSin(ctx.set.geometry[q], fr2.u.x(), fr2.u.y(), ctx.grasper.finger_length);
  if (!b.valid) return;
  const double delta = -b.center;
  const Frame fr1{theta, ctx.frames[p].u, ctx.frames[p].n};  // = FrameAt(theta)
  const Interval r1 = ValleyRange(ctx, p, fr1);
  if (!r1.Contains(delta)) return;
  const FingerContact f1 = ContactAt(ctx, p, fr1, delta);
  if (!f1.valid || !(f1.s_hi - f1.s_lo > ctx.eps)) return;
  // Equilibrium: the bridge's gradient segment crosses the S contact's.
  const PrimitiveGeometry& g = ctx.set.geometry[q];
  const Vec2 ga = Gradient(b.end1, g.leg1.b - g.leg1.a, fr1);
  const Vec2 gb = Gradient(b.end2, g.leg2.b - g.leg2.a, fr1);
  if (!ProperlyCross({-f1.s_hi, 0.0}, {-f1.s_lo, 0.0}, ga, gb)) return;
  if (!ApertureAdmissible(ctx, -b.height - f1.height)) return;
  if (!FingerFree(ctx, fr1, f1.height, delta)) return;
  if (!FingerFree(ctx, fr2, b.height, b.center)) return;
  Pose pose;
  pose.theta = theta;
  pose.theta_half = SymmetricReach(theta, std::atan(ctx.grasper.friction),
                                   [&](double t) { return BridgeFor(ctx, q, t, true).valid; });
  double r = std::min({CaptureHalfWidth(ctx, q, fr2, b), delta - r1.lo, r1.hi - delta});
  std::vector<Interval>& free = Buffers().free;
  FreeWindows(ctx, fr1, f1.height, delta - r, delta + r, &free);
  for (const Interval& piece : free) {
    if (piece.Contains(delta)) r = std::min(delta - piece.lo, piece.hi - delta);
  }
  pose.delta = delta;
  pose.delta_range = {delta - r, delta + r};
  Finish(ctx, GraspType::kTunnel, p, q, pose, fr1, f1.height, -b.height, f1.contact,
         {b.end1, b.end2}, out);
}

}  // namespace binpick::core::planner
