// Finger collision and one-finger contact (core/planner/internal/finger.h).
#include "core/planner/internal/finger.h"

#include <algorithm>
#include <cmath>

namespace binpick::core::planner {
namespace {

/// The finger rectangle over the whole window range [c_lo - L/2, c_hi + L/2] x (y -
/// thickness, y) at orientation phi: calls forbid(f) for each boundary segment crossing it,
/// f the open interval of windows c whose rectangle that segment enters, until forbid
/// returns false. A `margin` > 0 shrinks the rectangle by that much on every side (its
/// forbidden intervals are then within those of the rectangle at any height within
/// `margin` of y).
template <typename Forbid>
void ForEachForbidden(const Context& ctx, const Frame& frame, double y, double c_lo, double c_hi,
                      Forbid&& forbid, double margin = 0.0) {
  const double L = ctx.grasper.finger_length, thick = ctx.grasper.finger_thickness;
  const double eps = ctx.eps;
  const double inset = eps + margin;
  const Vec2& u = frame.u;
  const Vec2& n = frame.n;
  const double s_lo = c_lo - 0.5 * L, s_hi = c_hi + 0.5 * L;
  const double y_lo = y - thick + inset, y_hi = y - inset;
  Box2 box{Vec2::Constant(1e300), Vec2::Constant(-1e300)};
  for (const double s : {s_lo, s_hi}) {
    for (const double h : {y - thick, y}) {
      const Vec2 p = s * u + h * n;
      box.lo = box.lo.cwiseMin(p);
      box.hi = box.hi.cwiseMax(p);
    }
  }
  ctx.grid.ForEachCandidate(box, [&](int k) -> bool {
    const Segment2& e = ctx.grid.segments()[k];
    const double s0 = e.a.dot(u), s1 = e.b.dot(u), y0 = e.a.dot(n), y1 = e.b.dot(n);
    // Clear of the slab or of the window range by more than eps (far more than the rounding
    // of the exact test below, which would reject the segment too): skip the divisions.
    if (std::max(y0, y1) < y_lo - eps || std::min(y0, y1) > y_hi + eps ||
        std::max(s0, s1) < s_lo - eps || std::min(s0, s1) > s_hi + eps) {
      return true;
    }
    double ta = 0.0, tb = 1.0;
    if (y1 != y0) {
      double t_lo = (y_lo - y0) / (y1 - y0), t_hi = (y_hi - y0) / (y1 - y0);
      if (t_lo > t_hi) std::swap(t_lo, t_hi);
      ta = std::max(ta, t_lo);
      tb = std::min(tb, t_hi);
      if (ta > tb) return true;
    } else if (!(y0 > y_lo && y0 < y_hi)) {
      return true;
    }
    const double sa = s0 + ta * (s1 - s0), sb = s0 + tb * (s1 - s0);
    const double m = std::min(sa, sb), M = std::max(sa, sb);
    const Interval f{m - 0.5 * L + inset, M + 0.5 * L - inset};  // open: touching is fine
    return !(f.lo < f.hi && f.hi > c_lo && f.lo < c_hi) || forbid(f);
  });
}

}  // namespace

void FreeWindows(const Context& ctx, const Frame& frame, double y, double c_lo, double c_hi,
                 std::vector<Interval>* free_out, std::vector<Interval>* forbidden_out,
                 double margin) {
  std::vector<Interval>& forbidden =
      forbidden_out != nullptr ? *forbidden_out : Buffers().forbidden;
  forbidden.clear();
  std::vector<Interval>& free = *free_out;
  free.clear();
  bool all_forbidden = false;
  ForEachForbidden(
      ctx, frame, y, c_lo, c_hi,
      [&](const Interval& f) {
        forbidden.push_back(f);
        all_forbidden = f.lo < c_lo && f.hi > c_hi;
        return !all_forbidden;
      },
      margin);
  if (all_forbidden) return;
  // Allowed = [c_lo, c_hi] minus the union of the open forbidden intervals.
  std::sort(forbidden.begin(), forbidden.end(),
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  double cursor = c_lo;
  for (const Interval& f : forbidden) {
    if (cursor > c_hi) break;
    if (f.hi <= cursor) continue;
    if (f.lo >= cursor) free.push_back({cursor, std::min(f.lo, c_hi)});
    cursor = f.hi;
  }
  if (cursor <= c_hi) free.push_back({cursor, c_hi});
}

bool FingerFree(const Context& ctx, const Frame& frame, double y, double c) {
  bool free = true;
  ForEachForbidden(ctx, frame, y, c, c, [&](const Interval&) { return free = false; });
  return free;
}

bool FreeAmong(const std::vector<Interval>& forbidden, double c) {
  for (const Interval& f : forbidden) {
    if (f.hi > c && f.lo < c) return false;
  }
  return true;
}

void IntersectPieces(const std::vector<Interval>& a, const std::vector<Interval>& b,
                     std::vector<Interval>* out) {
  out->clear();
  for (const auto& x : a) {
    for (const auto& y : b) {
      const Interval z{std::max(x.lo, y.lo), std::min(x.hi, y.hi)};
      if (!z.Empty()) out->push_back(z);
    }
  }
}

void Negated(const std::vector<Interval>& pieces, std::vector<Interval>* out) {
  out->clear();
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) out->push_back({-it->hi, -it->lo});
}

FingerContact ContactAt(const Context& ctx, int k, const Frame& frame, double c) {
  const Primitive& p = ctx.set.primitives[k];
  FingerContact out;
  if (p.type == PrimitiveType::kStraight) {
    const StraightContact s = StraightAt(p.segment, frame.u, frame.n, c, ctx.grasper.finger_length);
    out.valid = s.valid;
    out.height = s.height;
    out.contact = s.contact;
    out.s_lo = s.s_lo;
    out.s_hi = s.s_hi;
  } else if (p.type == PrimitiveType::kConvex) {
    const Vec2 v = 0.5 * (p.segment.a + p.segment.b);
    const double s = v.dot(frame.u);
    out.valid = std::abs(s - c) <= 0.5 * ctx.grasper.finger_length;
    out.height = v.dot(frame.n);
    out.contact = {v, v};
    out.s_lo = out.s_hi = s;
  }
  return out;
}

Interval ValleyRange(const Context& ctx, int k, const Frame& frame) {
  const Primitive& p = ctx.set.primitives[k];
  const double L = ctx.grasper.finger_length;
  const Vec2& u = frame.u;
  const double s0 = std::min(p.segment.a.dot(u), p.segment.b.dot(u));
  const double s1 = std::max(p.segment.a.dot(u), p.segment.b.dot(u));
  if (p.type == PrimitiveType::kConvex) {
    const double s = 0.5 * (s0 + s1);
    return {s - 0.5 * L + ctx.eps, s + 0.5 * L - ctx.eps};
  }
  // A slot bridge touches only where the jaw covers both corners (else it is a V).
  if (p.bridge) return {s1 - 0.5 * L, s0 + 0.5 * L};
  // The jaw overlaps the edge by at least m = min(M, l, L) (Grasper::min_jaw_overlap): the
  // paper's rule (M >= L) gives |delta - d| <= |l - L| / 2; M = 0 any positive overlap.
  const double m = std::max(ctx.eps, std::min({ctx.grasper.min_jaw_overlap, s1 - s0, L}));
  return {s0 - 0.5 * L + m, s1 + 0.5 * L - m};
}

bool Flush(const Context& ctx, int k, double phi) {
  const Primitive& p = ctx.set.primitives[k];
  if (p.type == PrimitiveType::kConvex) return true;
  return std::abs(Wrap(phi - p.a)) <= kAngleTolerance;
}

Vec2 Gradient(const Vec2& x, const Vec2& b, const Frame& frame) {
  const Vec2& u = frame.u;
  const Vec2& n = frame.n;
  const double s = x.dot(u), y = x.dot(n);
  double k = 0.0;
  if (b.squaredNorm() > 0.0) k = b.dot(n) / b.dot(u);
  return {-s - y * k, k};
}

bool ProperlyCross(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const auto orient = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const double v = Cross(b - a, c - a);
    return (v > 0.0) - (v < 0.0);
  };
  return orient(p1, p2, q1) * orient(p1, p2, q2) < 0 && orient(q1, q2, p1) * orient(q1, q2, p2) < 0;
}

double CaptureHalfWidth(const Context& ctx, int k, const Frame& frame, const Bridge& bridge) {
  const PrimitiveGeometry& g = ctx.set.geometry[k];
  const Vec2& u = frame.u;
  const double L = ctx.grasper.finger_length;
  const double lo = g.leg1.a.dot(u) + 0.5 * L, hi = g.leg2.b.dot(u) - 0.5 * L;
  return std::max(0.0, std::min(bridge.center - lo, hi - bridge.center));
}

}  // namespace binpick::core::planner
