// Stable two-finger grasps: pairing of primitives (section III.2, appendix), in the
// general case. Conventions: core/grasp.h, core/primitives.h, README "Planner conventions".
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
#include "core/grasp.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "core/errors.h"
#include "core/primitives.h"
#include "core/segment_grid.h"

namespace binpick::core {

using planner::Bridge;
using planner::BridgeAt;
using planner::IntersectCircular;
using planner::PrimitiveGeometry;
using planner::PrimitiveSet;
using planner::StraightAt;
using planner::StraightContact;

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
/// Orientations closer than this are treated as equal (edges this close to antiparallel
/// form a trapezoid; rounding of atan2 is ~1e-16).
constexpr double kAngleTolerance = 1e-9;

std::string Number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// ----------------------------------------------------------------------------------------
// Planner context: primitives, the edge grid for collision checks, tolerances.

struct Context {
  Context(const Silhouette& s, const Grasper& g);
  const Grasper& grasper;
  PrimitiveSet set;
  std::vector<Interval> orientation;  ///< per primitive, with the angle tolerance folded in
  SegmentGrid grid;
  double eps = 0.0;  ///< length tolerance, m
};

std::vector<Segment2> AllEdges(const Silhouette& silhouette) {
  std::vector<Segment2> edges;
  for (const auto& contour : silhouette.contours) {
    const auto& p = contour.points;
    const size_t n = p.size();
    const size_t m = contour.closed ? n : n - 1;
    for (size_t i = 0; i < m; ++i) edges.push_back({p[i], p[(i + 1) % n]});
  }
  return edges;
}

Context::Context(const Silhouette& s, const Grasper& g)
    : grasper(g),
      set(planner::BuildPrimitives(s, g)),
      grid(AllEdges(s), SegmentGrid::SuggestCellSize(AllEdges(s))) {
  double scale = g.finger_length + g.finger_thickness;
  for (const auto& e : grid.segments()) {
    scale = std::max({scale, e.a.cwiseAbs().maxCoeff(), e.b.cwiseAbs().maxCoeff()});
  }
  eps = 1e-10 * scale;
  orientation.reserve(set.primitives.size());
  for (size_t i = 0; i < set.primitives.size(); ++i) {
    Interval o = set.geometry[i].orientation;
    switch (set.primitives[i].type) {
      case PrimitiveType::kStraight:  // parallel within the tolerance counts as parallel
        o = {o.lo - kAngleTolerance, o.hi + kAngleTolerance};
        break;
      case PrimitiveType::kConvex:  // a flush edge is an S contact, not a V one
        o = {o.lo + kAngleTolerance, o.hi - kAngleTolerance};
        break;
      case PrimitiveType::kConcave:
        break;
    }
    orientation.push_back(o);
  }
}

// ----------------------------------------------------------------------------------------
// Collision of a finger body (the rectangle of length L and the finger thickness behind its
// contact line) with the part.

/// The windows c in [c_lo, c_hi] (frame phi) for which the finger rectangle
/// [c - L/2, c + L/2] x (y - thickness, y) meets no boundary segment (touching is allowed).
/// Returned as closed, sorted, disjoint intervals.
std::vector<Interval> FreeWindows(const Context& ctx, double phi, double y, double c_lo,
                                  double c_hi) {
  const double L = ctx.grasper.finger_length, thick = ctx.grasper.finger_thickness;
  const double eps = ctx.eps;
  const Vec2 u = Direction(phi), n = LeftNormal(phi);
  const double s_lo = c_lo - 0.5 * L, s_hi = c_hi + 0.5 * L;
  const double y_lo = y - thick + eps, y_hi = y - eps;
  Box2 box{Vec2::Constant(1e300), Vec2::Constant(-1e300)};
  for (const double s : {s_lo, s_hi}) {
    for (const double h : {y - thick, y}) {
      const Vec2 p = s * u + h * n;
      box.lo = box.lo.cwiseMin(p);
      box.hi = box.hi.cwiseMax(p);
    }
  }
  std::vector<Interval> forbidden;
  ctx.grid.ForEachCandidate(box, [&](int k) {
    const Segment2& e = ctx.grid.segments()[k];
    const double s0 = e.a.dot(u), s1 = e.b.dot(u), y0 = e.a.dot(n), y1 = e.b.dot(n);
    double ta = 0.0, tb = 1.0;
    if (y1 != y0) {
      double t_lo = (y_lo - y0) / (y1 - y0), t_hi = (y_hi - y0) / (y1 - y0);
      if (t_lo > t_hi) std::swap(t_lo, t_hi);
      ta = std::max(ta, t_lo);
      tb = std::min(tb, t_hi);
      if (ta > tb) return;
    } else if (!(y0 > y_lo && y0 < y_hi)) {
      return;
    }
    const double sa = s0 + ta * (s1 - s0), sb = s0 + tb * (s1 - s0);
    const double m = std::min(sa, sb), M = std::max(sa, sb);
    const Interval f{m - 0.5 * L + eps, M + 0.5 * L - eps};  // open: touching is fine
    if (f.lo < f.hi && f.hi > c_lo && f.lo < c_hi) forbidden.push_back(f);
  });
  // Allowed = [c_lo, c_hi] minus the union of the open forbidden intervals.
  std::sort(forbidden.begin(), forbidden.end(),
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  std::vector<Interval> free;
  double cursor = c_lo;
  for (const Interval& f : forbidden) {
    if (cursor > c_hi) break;
    if (f.hi <= cursor) continue;
    if (f.lo >= cursor) free.push_back({cursor, std::min(f.lo, c_hi)});
    cursor = f.hi;
  }
  if (cursor <= c_hi) free.push_back({cursor, c_hi});
  return free;
}

bool FingerFree(const Context& ctx, double phi, double y, double c) {
  return !FreeWindows(ctx, phi, y, c, c).empty();
}

std::vector<Interval> IntersectPieces(const std::vector<Interval>& a,
                                      const std::vector<Interval>& b) {
  std::vector<Interval> out;
  for (const auto& x : a) {
    for (const auto& y : b) {
      const Interval z{std::max(x.lo, y.lo), std::min(x.hi, y.hi)};
      if (!z.Empty()) out.push_back(z);
    }
  }
  return out;
}

std::vector<Interval> Negated(const std::vector<Interval>& pieces) {
  std::vector<Interval> out;
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) out.push_back({-it->hi, -it->lo});
  return out;
}

// ----------------------------------------------------------------------------------------
// One finger on one primitive.

struct FingerContact {
  bool valid = false;
  double height = 0.0;  ///< y in the finger's own frame
  Segment2 contact;
  double s_lo = 0.0, s_hi = 0.0;  ///< lateral extent of the contact (own frame)
};

/// Contact of the jaw at (phi, c) on an S or V primitive.
FingerContact ContactAt(const Context& ctx, int k, double phi, double c) {
  const Primitive& p = ctx.set.primitives[k];
  FingerContact out;
  if (p.type == PrimitiveType::kStraight) {
    const StraightContact s = StraightAt(p.segment, phi, c, ctx.grasper.finger_length);
    out.valid = s.valid;
    out.height = s.height;
    out.contact = s.contact;
    out.s_lo = s.s_lo;
    out.s_hi = s.s_hi;
  } else if (p.type == PrimitiveType::kConvex) {
    const Vec2 v = 0.5 * (p.segment.a + p.segment.b);
    const double s = v.dot(Direction(phi));
    out.valid = std::abs(s - c) <= 0.5 * ctx.grasper.finger_length;
    out.height = v.dot(LeftNormal(phi));
    out.contact = {v, v};
    out.s_lo = out.s_hi = s;
  }
  return out;
}

/// Lateral range (own frame) of jaw positions touching an S or V primitive (the valley):
/// S: the window overlaps the edge's projection [s0, s1] with positive length; V: the
/// vertex strictly inside the window. Open ranges, returned shrunk by eps. A slot bridge
/// (S chord): the window contains both corners, |delta - d| <= (L - l) / 2.
Interval ValleyRange(const Context& ctx, int k, double phi) {
  const Primitive& p = ctx.set.primitives[k];
  const double L = ctx.grasper.finger_length;
  const Vec2 u = Direction(phi);
  const double s0 = std::min(p.segment.a.dot(u), p.segment.b.dot(u));
  const double s1 = std::max(p.segment.a.dot(u), p.segment.b.dot(u));
  if (p.type == PrimitiveType::kConvex) {
    const double s = 0.5 * (s0 + s1);
    return {s - 0.5 * L + ctx.eps, s + 0.5 * L - ctx.eps};
  }
  // A slot bridge touches only where the jaw covers both corners (else it is a V).
  if (p.bridge) return {s1 - 0.5 * L, s0 + 0.5 * L};
  return {s0 - 0.5 * L + ctx.eps, s1 + 0.5 * L - ctx.eps};
}

/// Valley pieces narrower than this (m) are ill-conditioned (a jaw end exactly against a
/// wall; any lateral error puts the jaw into it) and dropped.
double MinValleyWidth(const Context& ctx) { return 1e-6 * ctx.grasper.finger_length; }

/// Whether the S primitive is flush at orientation phi (mu = 0 geometry).
bool Flush(const Context& ctx, int k, double phi) {
  const Primitive& p = ctx.set.primitives[k];
  if (p.type == PrimitiveType::kConvex) return true;
  return std::abs(WrapAngle(phi - p.a)) <= kAngleTolerance;
}

/// Gradient point (d/dtheta, d/ddelta) of a contact point at world `x` on a line of
/// direction `b` (b = zero: a vertex), in the frame theta of finger 1.
Vec2 Gradient(const Vec2& x, const Vec2& b, double theta) {
  const Vec2 u = Direction(theta), n = LeftNormal(theta);
  const double s = x.dot(u), y = x.dot(n);
  double k = 0.0;
  if (b.squaredNorm() > 0.0) k = b.dot(n) / b.dot(u);
  return {-s - y * k, k};
}

/// Proper crossing of segments [p1, p2] and [q1, q2].
bool ProperlyCross(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double v = Cross(b - a, c - a);
    return (v > 0.0) - (v < 0.0);
  };
  return orient(p1, p2, q1) * orient(p1, p2, q2) < 0 && orient(q1, q2, p1) * orient(q1, q2, p2) < 0;
}

/// Capture half-width of a C finger at its bridge: how far the jaw may be shifted laterally
/// with its window still inside the notch mouth (start of leg 1 to end of leg 2).
double CaptureHalfWidth(const Context& ctx, int k, double phi, const Bridge& bridge) {
  const PrimitiveGeometry& g = ctx.set.geometry[k];
  const Vec2 u = Direction(phi);
  const double L = ctx.grasper.finger_length;
  const double lo = g.leg1.a.dot(u) + 0.5 * L, hi = g.leg2.b.dot(u) - 0.5 * L;
  return std::max(0.0, std::min(bridge.center - lo, hi - bridge.center));
}

/// Largest h <= h_max (in steps of h_max / 8) with valid(theta +- j h_max / 8) for all steps.
template <typename Valid>
double SymmetricReach(double theta, double h_max, Valid&& valid) {
  if (!(h_max > 0.0)) return 0.0;
  constexpr int kSteps = 8;
  for (int j = 1; j <= kSteps; ++j) {
    const double h = h_max * j / kSteps;
    if (!valid(theta - h) || !valid(theta + h)) return h_max * (j - 1) / kSteps;
  }
  return h_max;
}

// ----------------------------------------------------------------------------------------
// Grasp assembly.

struct Pose {
  double theta = 0.0, theta_half = 0.0;
  double delta = 0.0;
  Interval delta_range;
};

bool ApertureAdmissible(const Context& ctx, double w) {
  return w > 0.0 && w <= ctx.grasper.max_opening;
}

bool Finish(const Context& ctx, GraspType type, int p, int q, const Pose& pose, double t1,
            double t2, const Segment2& c1, const Segment2& c2, std::vector<Grasp>* out) {
  const double w = t2 - t1;
  if (!(w > 0.0) || w > ctx.grasper.max_opening) return false;
  Grasp g;
  g.type = type;
  g.primitives = {p, q};
  g.theta = WrapAngle(pose.theta);
  g.theta_range = {g.theta - pose.theta_half, g.theta + pose.theta_half};
  g.delta = pose.delta;
  g.delta_range = pose.delta_range;
  g.aperture = w;
  g.center = pose.delta * Direction(pose.theta) + 0.5 * (t1 + t2) * LeftNormal(pose.theta);
  g.contacts = {c1, c2};
  out->push_back(g);
  return true;
}

/// Trapezoid (S, S) and triangle (S, V): flat valleys in delta at orientation theta.
void SolveValley(const Context& ctx, GraspType type, int p, int q, double theta, double theta_half,
                 std::vector<Grasp>* out) {
  const double phi2 = theta + M_PI;
  const Interval r1 = ValleyRange(ctx, p, theta);
  const Interval r2c = ValleyRange(ctx, q, phi2);
  Interval range{std::max(r1.lo, -r2c.hi), std::min(r1.hi, -r2c.lo)};
  const Vec2 u = Direction(theta);
  const Primitive& P = ctx.set.primitives[p];
  const Primitive& Q = ctx.set.primitives[q];
  const double L = ctx.grasper.finger_length;
  const double s_p0 = std::min(P.segment.a.dot(u), P.segment.b.dot(u));
  const double s_p1 = std::max(P.segment.a.dot(u), P.segment.b.dot(u));
  if (type == GraspType::kTriangle) {
    // The vertex projects strictly inside the S contact: inside the edge, and inside the
    // window (the V's valley range).
    const Vec2 v = 0.5 * (Q.segment.a + Q.segment.b);
    const double s = v.dot(u);
    if (!(s > s_p0 + ctx.eps && s < s_p1 - ctx.eps)) return;
  } else {
    // The two contact intervals overlap with positive length: the window meets the common
    // part of the two edges' projections.
    const double q0 = std::min(Q.segment.a.dot(u), Q.segment.b.dot(u));
    const double q1 = std::max(Q.segment.a.dot(u), Q.segment.b.dot(u));
    const double lo = std::max(s_p0, q0), hi = std::min(s_p1, q1);
    if (!(hi - lo > ctx.eps)) return;
    range.lo = std::max(range.lo, lo - 0.5 * L + ctx.eps);
    range.hi = std::min(range.hi, hi + 0.5 * L - ctx.eps);
  }
  if (range.Empty()) return;

  // Trim by the collision of both finger bodies (flush fingers: the valley is flat, so
  // the aperture can be checked first).
  const FingerContact f1 = ContactAt(ctx, p, theta, range.Mid());
  const FingerContact f2 = ContactAt(ctx, q, phi2, -range.Mid());
  if (!f1.valid || !f2.valid) return;
  const bool flat = Flush(ctx, p, theta) && Flush(ctx, q, phi2);
  if (flat && !ApertureAdmissible(ctx, -f2.height - f1.height)) return;
  std::vector<Interval> pieces{range};
  if (Flush(ctx, p, theta)) {
    pieces = IntersectPieces(pieces, FreeWindows(ctx, theta, f1.height, range.lo, range.hi));
  }
  if (Flush(ctx, q, phi2)) {
    pieces =
        IntersectPieces(pieces, Negated(FreeWindows(ctx, phi2, f2.height, -range.hi, -range.lo)));
  }
  pieces.erase(
      std::remove_if(pieces.begin(), pieces.end(),
                     [&](const Interval& piece) { return piece.Width() < MinValleyWidth(ctx); }),
      pieces.end());
  if (pieces.empty()) return;
  const Interval best =
      *std::max_element(pieces.begin(), pieces.end(),
                        [](const Interval& a, const Interval& b) { return a.Width() < b.Width(); });
  Pose pose;
  pose.theta = theta;
  pose.theta_half = theta_half;
  pose.delta = best.Mid();
  pose.delta_range = best;
  const FingerContact g1 = ContactAt(ctx, p, theta, pose.delta);
  const FingerContact g2 = ContactAt(ctx, q, phi2, -pose.delta);
  if (!g1.valid || !g2.valid) return;
  if (!FingerFree(ctx, theta, g1.height, pose.delta)) return;
  if (!FingerFree(ctx, phi2, g2.height, -pose.delta)) return;
  Finish(ctx, type, p, q, pose, g1.height, -g2.height, g1.contact, g2.contact, out);
}

void SolveTrapezoid(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const Interval common = IntersectCircular(
      ctx.orientation[p], {ctx.orientation[q].lo - M_PI, ctx.orientation[q].hi - M_PI});
  if (common.Empty()) return;
  const double half = std::max(0.0, 0.5 * common.Width() - kAngleTolerance);
  SolveValley(ctx, GraspType::kTrapezoid, p, q, common.Mid(), half, out);
}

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
  SolveValley(ctx, GraspType::kTriangle, p, q, theta, half, out);
}

/// The C finger (primitive q, finger 2 when `second`) at finger-1 orientation theta.
Bridge BridgeFor(const Context& ctx, int q, double theta, bool second) {
  return BridgeAt(ctx.set.geometry[q], second ? theta + M_PI : theta, ctx.grasper.finger_length);
}

void SolveTunnel(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const double theta = ctx.set.primitives[p].a;
  const double phi2 = theta + M_PI;
  const Bridge b = BridgeFor(ctx, q, theta, true);
  if (!b.valid) return;
  const double delta = -b.center;
  const Interval r1 = ValleyRange(ctx, p, theta);
  if (!r1.Contains(delta)) return;
  const FingerContact f1 = ContactAt(ctx, p, theta, delta);
  if (!f1.valid || !(f1.s_hi - f1.s_lo > ctx.eps)) return;
  // Equilibrium: the bridge's gradient segment crosses the S contact's.
  const PrimitiveGeometry& g = ctx.set.geometry[q];
  const Vec2 ga = Gradient(b.end1, g.leg1.b - g.leg1.a, theta);
  const Vec2 gb = Gradient(b.end2, g.leg2.b - g.leg2.a, theta);
  if (!ProperlyCross({-f1.s_hi, 0.0}, {-f1.s_lo, 0.0}, ga, gb)) return;
  if (!ApertureAdmissible(ctx, -b.height - f1.height)) return;
  if (!FingerFree(ctx, theta, f1.height, delta)) return;
  if (!FingerFree(ctx, phi2, b.height, b.center)) return;
  Pose pose;
  pose.theta = theta;
  pose.theta_half = SymmetricReach(theta, std::atan(ctx.grasper.friction),
                                   [&](double t) { return BridgeFor(ctx, q, t, true).valid; });
  double r = std::min({CaptureHalfWidth(ctx, q, phi2, b), delta - r1.lo, r1.hi - delta});
  for (const Interval& piece : FreeWindows(ctx, theta, f1.height, delta - r, delta + r)) {
    if (piece.Contains(delta)) r = std::min(delta - piece.lo, piece.hi - delta);
  }
  pose.delta = delta;
  pose.delta_range = {delta - r, delta + r};
  Finish(ctx, GraspType::kTunnel, p, q, pose, f1.height, -b.height, f1.contact, {b.end1, b.end2},
         out);
}

void SolveButterfly(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const Interval common = IntersectCircular(
      ctx.orientation[p], {ctx.orientation[q].lo - M_PI, ctx.orientation[q].hi - M_PI});
  if (!(common.Width() > 0.0)) return;
  {
    // Cheap bounds first: both bridge centres lie in their regions' bounding circles; over
    // the interval the offset between the circles' centres turns by at most its width. No
    // common delta, or an aperture above the opening everywhere: no butterfly.
    const Box2& r1 = ctx.set.geometry[p].region;
    const Box2& r2 = ctx.set.geometry[q].region;
    const Vec2 c = 0.5 * (r1.lo + r1.hi) - 0.5 * (r2.lo + r2.hi);
    const double reach = 0.5 * ((r1.hi - r1.lo).norm() + (r2.hi - r2.lo).norm()) +
                         c.norm() * 0.5 * common.Width() + ctx.eps;
    const double mid = common.Mid();
    if (std::abs(c.dot(Direction(mid))) > reach) return;
    if (std::abs(c.dot(LeftNormal(mid))) > reach + ctx.grasper.max_opening) return;
  }
  // f(theta) = delta of finger 1's bridge - delta of finger 2's; roots by sampling and
  // bisection over the open common interval.
  const auto f = [&](double t, bool* defined) {
    const Bridge b1 = BridgeFor(ctx, p, t, false);
    const Bridge b2 = BridgeFor(ctx, q, t, true);
    *defined = b1.defined && b2.defined;
    return b1.center + b2.center;
  };
  double prev_t = 0.0, prev_f = 0.0;
  bool prev_ok = false;
  for (int i = 1; i < planner::kButterflySamples; ++i) {
    const double t = planner::ChebyshevSample(common.lo, common.hi, i, planner::kButterflySamples);
    bool ok = false;
    const double v = f(t, &ok);
    if (ok && prev_ok && ((prev_f < 0.0) != (v < 0.0) || v == 0.0)) {
      double a = prev_t, fa = prev_f, c = t;
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + c);
        bool okm = false;
        const double fm = f(m, &okm);
        if (!okm) break;
        if ((fa < 0.0) == (fm < 0.0)) {
          a = m;
          fa = fm;
        } else {
          c = m;
        }
      }
      const double theta = 0.5 * (a + c);
      const Bridge b1 = BridgeFor(ctx, p, theta, false);
      const Bridge b2 = BridgeFor(ctx, q, theta, true);
      if (b1.valid && b2.valid) {
        const PrimitiveGeometry& g1 = ctx.set.geometry[p];
        const PrimitiveGeometry& g2 = ctx.set.geometry[q];
        const Vec2 p1 = Gradient(b1.end1, g1.leg1.b - g1.leg1.a, theta);
        const Vec2 p2 = Gradient(b1.end2, g1.leg2.b - g1.leg2.a, theta);
        const Vec2 q1 = Gradient(b2.end1, g2.leg1.b - g2.leg1.a, theta);
        const Vec2 q2 = Gradient(b2.end2, g2.leg2.b - g2.leg2.a, theta);
        const double delta = b1.center;
        if (ProperlyCross(p1, p2, q1, q2) && ApertureAdmissible(ctx, -b2.height - b1.height) &&
            FingerFree(ctx, theta, b1.height, delta) &&
            FingerFree(ctx, theta + M_PI, b2.height, b2.center)) {
          Pose pose;
          pose.theta = theta;
          pose.theta_half = SymmetricReach(theta, std::min(theta - common.lo, common.hi - theta),
                                           [&](double angle) {
                                             return BridgeFor(ctx, p, angle, false).valid &&
                                                    BridgeFor(ctx, q, angle, true).valid;
                                           });
          const double r = std::min(CaptureHalfWidth(ctx, p, theta, b1),
                                    CaptureHalfWidth(ctx, q, theta + M_PI, b2));
          pose.delta = delta;
          pose.delta_range = {delta - r, delta + r};
          Finish(ctx, GraspType::kButterfly, p, q, pose, b1.height, -b2.height, {b1.end1, b1.end2},
                 {b2.end1, b2.end2}, out);
        }
      }
    }
    prev_t = t;
    prev_f = v;
    prev_ok = ok;
  }
}

/// Pairs considered at all: finger 1 / finger 2 by type, each physical pair once.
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

// ----------------------------------------------------------------------------------------
// Candidate pairs.

constexpr double kPairSlack = 1e-9;  // candidates are a superset; Solve decides exactly

bool OrientationsMeet(const Context& ctx, int p, int q) {
  const Interval& a = ctx.orientation[p];
  const Interval& b = ctx.orientation[q];
  return !IntersectCircular({a.lo - kPairSlack, a.hi + kPairSlack},
                            {b.lo - M_PI - kPairSlack, b.hi - M_PI + kPairSlack})
              .Empty();
}

std::vector<Grasp> SortedGrasps(std::vector<Grasp> grasps) {
  std::sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
    if (a.primitives != b.primitives) return a.primitives < b.primitives;
    return a.theta < b.theta;
  });
  return grasps;
}

/// Euclidean distance between two boxes (0 when they overlap).
double BoxGap(const Box2& a, const Box2& b) {
  return (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec2::Zero()).norm();
}

/// An orientation interval as pieces of [0, 2 pi).
void AddPieces(const Interval& in, int prim, std::vector<std::pair<Interval, int>>* out) {
  double lo = std::fmod(in.lo, kTwoPi);
  if (lo < 0.0) lo += kTwoPi;
  const double hi = lo + in.Width();
  out->push_back({{lo, std::min(hi, kTwoPi)}, prim});
  if (hi > kTwoPi) out->push_back({{0.0, hi - kTwoPi}, prim});
}

}  // namespace

void ValidateGrasper(const Grasper& g) {
  const auto positive = [](double v, const char* name) {
    ThrowUnless(std::isfinite(v) && v > 0.0,
                std::string("grasper ") + name + " must be finite and > 0, got " + Number(v));
  };
  positive(g.finger_length, "finger_length");
  positive(g.finger_thickness, "finger_thickness");
  positive(g.max_opening, "max_opening");
  ThrowUnless(std::isfinite(g.friction) && g.friction >= 0.0,
              "grasper friction must be finite and >= 0, got " + Number(g.friction));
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
  ValidateGrasper(grasper);
  const Context ctx(silhouette, grasper);
  const int n = static_cast<int>(ctx.set.primitives.size());
  std::vector<Grasp> grasps;
  for (int p = 0; p < n; ++p) {
    for (int q = 0; q < n; ++q) {
      if (p == q || !Admissible(ctx, p, q) || !OrientationsMeet(ctx, p, q)) continue;
      Solve(ctx, p, q, &grasps);
    }
  }
  return SortedGrasps(std::move(grasps));
}

std::vector<Grasp> FindGrasps(const Silhouette& silhouette, const Grasper& grasper) {
  ValidateGrasper(grasper);
  const Context ctx(silhouette, grasper);
  const int n = static_cast<int>(ctx.set.primitives.size());

  // 1. Bucket the primitives by space: each in the cells of its contact region grown by
  //    half the reach, so two primitives of one grasp share at least one cell.
  const double reach = GraspReach(grasper) * (1.0 + 1e-9) + ctx.eps;
  const double cell = reach;
  std::unordered_map<uint64_t, std::vector<int>> cells;
  cells.reserve(2 * static_cast<size_t>(n) + 1);
  const auto coord = [cell](double v) { return static_cast<int64_t>(std::floor(v / cell)); };
  for (int k = 0; k < n; ++k) {
    const Box2& r = ctx.set.geometry[k].region;
    const int64_t x0 = coord(r.lo.x() - 0.5 * reach), x1 = coord(r.hi.x() + 0.5 * reach);
    const int64_t y0 = coord(r.lo.y() - 0.5 * reach), y1 = coord(r.hi.y() + 0.5 * reach);
    for (int64_t ix = x0; ix <= x1; ++ix) {
      for (int64_t iy = y0; iy <= y1; ++iy) {
        const uint64_t key =
            (static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffULL);
        cells[key].push_back(k);
      }
    }
  }
  // Cells in a deterministic order (the result is sorted anyway).
  std::vector<uint64_t> keys;
  keys.reserve(cells.size());
  for (const auto& kv : cells) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());

  // 2. In each cell, sort the finger-2 orientation sets (shifted by pi) and pair each
  //    finger-1 set only with those inside its angular window.
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(8 * static_cast<size_t>(n));
  std::vector<std::pair<Interval, int>> first, second;
  for (const uint64_t key : keys) {
    const std::vector<int>& members = cells[key];
    if (members.size() < 2) continue;
    first.clear();
    second.clear();
    for (const int k : members) {
      const Interval& o = ctx.orientation[k];
      const Interval grown{o.lo - kPairSlack, o.hi + kPairSlack};
      const PrimitiveType t = ctx.set.primitives[k].type;
      if (t != PrimitiveType::kConvex) AddPieces(grown, k, &first);  // S or C as finger 1
      AddPieces({grown.lo - M_PI, grown.hi - M_PI}, k, &second);
    }
    // Interval join: every overlapping (finger 1, finger 2) pair has one interval whose
    // lower end lies inside the other; find those by binary search in both sorted lists.
    const auto by_lo = [](const auto& a, const auto& b) { return a.first.lo < b.first.lo; };
    std::sort(first.begin(), first.end(), by_lo);
    std::sort(second.begin(), second.end(), by_lo);
    const auto emit = [&](int p, int q) {
      if (p != q && Admissible(ctx, p, q) &&
          BoxGap(ctx.set.geometry[p].region, ctx.set.geometry[q].region) <= reach) {
        pairs.emplace_back(p, q);
      }
    };
    for (const auto& [x, p] : first) {  // second's lower end in [x.lo, x.hi]
      auto it = std::lower_bound(second.begin(), second.end(), x.lo,
                                 [](const auto& y, double v) { return y.first.lo < v; });
      for (; it != second.end() && it->first.lo <= x.hi; ++it) emit(p, it->second);
    }
    for (const auto& [y, q] : second) {  // first's lower end in (y.lo, y.hi]
      auto it = std::upper_bound(first.begin(), first.end(), y.lo,
                                 [](double v, const auto& x) { return v < x.first.lo; });
      for (; it != first.end() && it->first.lo <= y.hi; ++it) emit(it->second, q);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

  // 3. Solve each candidate pair.
  std::vector<Grasp> grasps;
  for (const auto& [p, q] : pairs) {
    if (OrientationsMeet(ctx, p, q)) Solve(ctx, p, q, &grasps);
  }
  return SortedGrasps(std::move(grasps));
}

}  // namespace binpick::core
