#include "core/primitives.h"

#include <algorithm>
#include <cmath>

namespace binpick::core {
namespace {

// The paper's parameters (l, a, d, h) of an oriented segment.
void SetParameters(const Segment2& seg, Primitive* p) {
  const Vec2 delta = seg.b - seg.a;
  p->segment = seg;
  p->l = delta.norm();
  p->a = std::atan2(delta.y(), delta.x());
  const Vec2 mid = 0.5 * (seg.a + seg.b);
  p->d = mid.dot(Direction(p->a));
  p->h = mid.dot(LeftNormal(p->a));
}

double Angle(const Vec2& v) { return std::atan2(v.y(), v.x()); }

Box2 BoxOf(std::initializer_list<Vec2> points) {
  Box2 box{*points.begin(), *points.begin()};
  for (const Vec2& p : points) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

double BoxDistance(const Box2& a, const Box2& b) {
  const Vec2 gap = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec2::Zero());
  return gap.norm();
}

Interval Around(double lo, double hi) {
  // Express [lo, hi] with lo in (-pi, pi].
  const double shift = WrapAngle(lo) - lo;
  return {lo + shift, hi + shift};
}

}  // namespace

const char* PrimitiveTypeName(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kStraight:
      return "S";
    case PrimitiveType::kConvex:
      return "V";
    case PrimitiveType::kConcave:
      return "C";
  }
  return "?";
}

namespace planner {

Interval IntersectCircular(const Interval& a, const Interval& b) {
  constexpr double kTwoPi = 2.0 * M_PI;
  const double k = std::round((a.Mid() - b.Mid()) / kTwoPi);
  const Interval shifted{b.lo + k * kTwoPi, b.hi + k * kTwoPi};
  return {std::max(a.lo, shifted.lo), std::min(a.hi, shifted.hi)};
}

StraightContact StraightAt(const Segment2& seg, double phi, double c, double finger_length) {
  StraightContact out;
  const Vec2 u = Direction(phi), n = LeftNormal(phi);
  const double s0 = seg.a.dot(u), s1 = seg.b.dot(u);
  const double lo = c - 0.5 * finger_length, hi = c + 0.5 * finger_length;
  if (std::max(s0, s1) < lo || std::min(s0, s1) > hi) return out;
  double t0 = 0.0, t1 = 1.0;
  if (s1 != s0) {
    double ta = (lo - s0) / (s1 - s0), tb = (hi - s0) / (s1 - s0);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(0.0, ta);
    t1 = std::min(1.0, tb);
    if (t0 > t1) return out;
  }
  const Vec2 q0 = seg.a + t0 * (seg.b - seg.a), q1 = seg.a + t1 * (seg.b - seg.a);
  out.valid = true;
  out.height = std::min(q0.dot(n), q1.dot(n));
  out.contact = {q0, q1};
  out.s_lo = std::min(q0.dot(u), q1.dot(u));
  out.s_hi = std::max(q0.dot(u), q1.dot(u));
  return out;
}

Bridge BridgeAt(const PrimitiveGeometry& g, double phi, double finger_length) {
  Bridge out;
  const double cp = std::cos(phi), sp = std::sin(phi);
  const Vec2 u(cp, sp), n(-sp, cp);
  const Vec2 d1 = g.leg1.b - g.leg1.a, d2 = g.leg2.b - g.leg2.a;
  const double l1 = d1.norm(), l2 = d2.norm();
  const Vec2 b1 = d1 / l1, b2 = d2 / l2;
  const double b1n = b1.dot(n), b1u = b1.dot(u), b2n = b2.dot(n), b2u = b2.dot(u);
  // Leg 1 rises into the notch, leg 2 comes down out of it; both lean outwards.
  if (!(b1n > 0.0 && b1u > 0.0 && b2n < 0.0 && b2u > 0.0)) return out;
  const double c1 = b1u / b1n, c2 = b2u / b2n;  // ds/dy along each leg; c1 > 0 > c2
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const double a1u = a1.dot(u), a1n = a1.dot(n), a2u = a2.dot(u), a2n = a2.dot(n);
  // s2(t) - s1(t) = (a2u - a1u) - a2n c2 + a1n c1 + t (c2 - c1) = L.
  const double t = (finger_length - (a2u - a1u) + a2n * c2 - a1n * c1) / (c2 - c1);
  const double tau1 = (t - a1n) / b1n, tau2 = (t - a2n) / b2n;
  out.defined = true;
  out.height = t;
  out.end1 = a1 + tau1 * b1;
  out.end2 = a2 + tau2 * b2;
  out.center = 0.5 * (out.end1.dot(u) + out.end2.dot(u));
  if (!(tau1 >= 0.0 && tau1 <= l1 && tau2 >= 0.0 && tau2 <= l2)) return out;
  const double eps = 1e-12 * (l1 + l2);
  for (const Vec2& v : g.chain) {
    if (!(v.dot(n) > t + eps)) return out;
  }
  out.valid = true;
  return out;
}

PrimitiveSet BuildPrimitives(const Silhouette& silhouette, const Grasper& grasper) {
  PrimitiveSet set;
  size_t vertices = 0;
  for (const auto& c : silhouette.contours) vertices += c.points.size();
  set.primitives.reserve(4 * vertices);
  set.geometry.reserve(4 * vertices);
  const double L = grasper.finger_length;
  const double cone = std::atan(grasper.friction);
  const auto add = [&set](Primitive p, PrimitiveGeometry g) {
    set.primitives.push_back(p);
    set.geometry.push_back(std::move(g));
  };
  // Pass 1: S edges; pass 2: S bridges; pass 3: V; pass 4: C (deterministic order).
  for (int pass = 0; pass < 4; ++pass) {
    for (int ci = 0; ci < static_cast<int>(silhouette.contours.size()); ++ci) {
      const Contour& contour = silhouette.contours[ci];
      const auto& P = contour.points;
      const int n = static_cast<int>(P.size());
      const bool closed = contour.closed;
      const int edges = closed ? n : n - 1;
      const auto at = [&](int k) -> const Vec2& { return P[((k % n) + n) % n]; };
      const auto edge = [&](int k) { return Segment2{at(k), at(k + 1)}; };

      if (pass == 0) {
        for (int i = 0; i < edges; ++i) {
          Primitive p;
          p.type = PrimitiveType::kStraight;
          p.contour = ci;
          p.vertex = i;
          p.end_vertex = (i + 1) % n;
          SetParameters(edge(i), &p);
          PrimitiveGeometry g;
          g.orientation = Around(p.a - cone, p.a + cone);
          g.region = SegmentBox(p.segment);
          add(p, std::move(g));
        }
      } else if (pass == 1) {
        // Slots narrower than L: chord P_i P_j with the vertices between strictly on its
        // left (the part side) and the outer neighbours on its left or on it.
        for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
          for (int m = 2; m <= kMaxBridgeSpan && m <= n - 2; ++m) {
            if (!closed && i + m > n - 2) break;
            const Vec2& pi = at(i);
            const Vec2& pj = at(i + m);
            const Vec2 chord = pj - pi;
            const double len = chord.norm();
            if (!(len > 0.0) || len > L) continue;
            const double tol = 1e-12 * len;
            bool ok = Cross(chord, at(i - 1) - pi) >= -tol * (at(i - 1) - pi).norm() &&
                      Cross(chord, at(i + m + 1) - pi) >= -tol * (at(i + m + 1) - pi).norm();
            for (int k = i + 1; ok && k < i + m; ++k) {
              ok = Cross(chord, at(k) - pi) > tol * (at(k) - pi).norm();
            }
            if (!ok) continue;
            Primitive p;
            p.type = PrimitiveType::kStraight;
            p.contour = ci;
            p.vertex = i % n;
            p.end_vertex = (i + m) % n;
            p.bridge = true;
            SetParameters({pi, pj}, &p);
            PrimitiveGeometry g;
            g.orientation = Around(p.a - cone, p.a + cone);
            g.region = SegmentBox(p.segment);
            add(p, std::move(g));
          }
        }
      } else if (pass == 2) {
        for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
          const Vec2 din = at(i) - at(i - 1), dout = at(i + 1) - at(i);
          if (!(Cross(din, dout) > 0.0)) continue;
          const double beta_in = Angle(din);
          const double turn = WrapAngle(Angle(dout) - beta_in);  // in (0, pi)
          Primitive p;
          p.type = PrimitiveType::kConvex;
          p.contour = ci;
          p.vertex = p.end_vertex = i;
          const Vec2 axis = (din.normalized() + dout.normalized()).normalized();
          SetParameters({at(i) - 0.5 * L * axis, at(i) + 0.5 * L * axis}, &p);
          PrimitiveGeometry g;
          g.orientation = Around(beta_in, beta_in + turn);
          g.region = BoxOf({at(i)});
          add(p, std::move(g));
        }
      } else {
        // Notches: legs e_i and e_j = e_{i+m}; the legs must turn clockwise (the notch
        // opens towards the jaw); for m >= 2 the vertices between must lie above the bridge
        // (checked by BridgeAt; the notch is kept if a sampled orientation admits one).
        for (int i = 0; i < edges; ++i) {
          for (int m = 1; m <= kMaxNotchSpan && m <= n - 2; ++m) {
            if (!closed && i + m >= edges) break;
            const Segment2 e1 = edge(i), e2 = edge(i + m);
            const Vec2 b1 = e1.b - e1.a, b2 = e2.b - e2.a;
            const double beta1 = Angle(b1), beta2 = Angle(b2);
            const double spread = WrapAngle(beta1 - beta2);
            if (!(spread > 1e-9 && spread < M_PI - 1e-9)) continue;
            PrimitiveGeometry g;
            g.leg1 = e1;
            g.leg2 = e2;
            if (m >= 2) {
              // A jaw of length L must fit between the legs: their distance <= L <= the
              // largest distance between their end points.
              if (BoxDistance(SegmentBox(e1), SegmentBox(e2)) > L) continue;
              const double far = std::max({(e1.a - e2.a).norm(), (e1.a - e2.b).norm(),
                                           (e1.b - e2.a).norm(), (e1.b - e2.b).norm()});
              if (far < L) continue;
              // Each vertex between must be above some jaw X Y (X on leg 1, Y on leg 2):
              // Cross(Y - X, v - X) is bilinear in the two leg parameters, so its largest
              // value is at a pair of leg end points.
              bool possible = true;
              for (int k = i + 2; possible && k < i + m; ++k) {
                const Vec2& v = at(k);
                double best = -1.0;
                for (const Vec2& x : {e1.a, e1.b}) {
                  for (const Vec2& y : {e2.a, e2.b}) best = std::max(best, Cross(y - x, v - x));
                }
                possible = best > 0.0;
                g.chain.push_back(v);
              }
              if (!possible) continue;
            }
            const double lo = beta2 + std::max(spread - 0.5 * M_PI, 0.0);
            const double hi = beta2 + std::min(spread, 0.5 * M_PI);
            g.orientation = Around(lo, hi);
            if (m >= 2) {
              // Keep a wide notch only if the bridge exists somewhere (sampled).
              bool exists = false;
              for (int k = 1; k < kNotchSamples && !exists; ++k) {
                exists = BridgeAt(g, ChebyshevSample(lo, hi, k, kNotchSamples), L).valid;
              }
              if (!exists) continue;
            }
            g.region = BoxOf({e1.a, e1.b, e2.a, e2.b});
            Primitive p;
            p.type = PrimitiveType::kConcave;
            p.contour = ci;
            p.vertex = (i + 1) % n;
            p.end_vertex = (i + m) % n;
            SetParameters({e1.a, e2.b}, &p);
            add(p, std::move(g));
          }
        }
      }
    }
  }
  return set;
}

}  // namespace planner

std::vector<Primitive> SegmentPrimitives(const Silhouette& silhouette, const Grasper& grasper) {
  ValidateGrasper(grasper);
  return planner::BuildPrimitives(silhouette, grasper).primitives;
}

}  // namespace binpick::core
