// Over 500 lines: one solver; its sampling, bracketing and verification steps are private to it.
// Butterfly (C, C): two bridged notches; the orientation is a root of the difference of the
// two bridges' lateral centres, found by sampling and a bracketing root finder.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/planner/internal/finger.h"
#include "core/planner/internal/solvers.h"

namespace binpick::core::planner {
namespace {

constexpr double kLean = 1e-9;  // a leg leaning by less is not bridged (as in BridgeAt)

bool BridgeCenterAt(const PrimitiveGeometry& g, double cp, double sp, double finger_length,
                    double* center);

/// BridgeAt(g, phi, L).center, computed the same way, when the bridge is defined; its
/// validity (ends within the legs, chain above the jaw) is not checked. Root finding only.
bool BridgeCenter(const PrimitiveGeometry& g, double phi, double finger_length, double* center) {
  if (!(g.len1 > 0.0)) {  // legs not prepared by BuildPrimitives
    const Bridge b = BridgeAt(g, phi, finger_length);
    *center = b.center;
    return b.defined;
  }
  return BridgeCenterAt(g, std::cos(phi), std::sin(phi), finger_length, center);
}

/// BridgeCenter with cos phi and sin phi given (legs prepared by BuildPrimitives).
bool BridgeCenterAt(const PrimitiveGeometry& g, double cp, double sp, double finger_length,
                    double* center) {
  const Vec2 u(cp, sp), n(-sp, cp);
  const Vec2& b1 = g.unit1;
  const Vec2& b2 = g.unit2;
  const double b1n = b1.dot(n), b1u = b1.dot(u), b2n = b2.dot(n), b2u = b2.dot(u);
  if (!(b1n > kLean && b1u > kLean && b2n < -kLean && b2u > kLean)) return false;
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const Vec2 w = (a2 - a1) - finger_length * u;
  const double x = Cross(b1, b2);
  const double tau1 = Cross(w, b2) / x, tau2 = Cross(w, b1) / x;
  const Vec2 end1 = a1 + tau1 * b1;
  const Vec2 end2 = a2 + tau2 * b2;
  *center = 0.5 * (end1.dot(u) + end2.dot(u));
  return true;
}

/// The margins of BridgeValidFrom for one C primitive (they do not depend on phi).
struct ValidMargins {
  double margin = 0.0;            ///< on the leg parameters
  std::array<double, 2> chain{};  ///< on the chain's heights, per chain vertex
};
ValidMargins ValidMarginsOf(const PrimitiveGeometry& g, double finger_length) {
  ValidMargins m;
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const double x = Cross(g.unit1, g.unit2);
  const double l1 = g.len1, l2 = g.len2;
  const double size = a1.norm() + a2.norm() + l1 + l2 + finger_length;
  m.margin = 1e-9 * (l1 + l2 + finger_length + (a2 - a1).norm()) / std::abs(x) + 1e-9 * size;
  size_t k = 0;
  for (const Vec2& v : g.chain) m.chain[k++] = m.margin + 1e-9 * v.norm();
  return m;
}

/// BridgeAt(g, phi, L).valid decided from an approximation `u` of u(phi) (within 1e-14), where
/// every test of BridgeAt is decided by far more than that error: 1 valid, 0 not valid, -1
/// undecided (then BridgeAt itself decides). Margins (`margins` = ValidMarginsOf(g, L)):
/// 1e-12 on the lean tests of unit vectors, and, on the leg parameters and the chain's
/// heights, the slack of EndsWithinLegs (1e-9 of the lengths over |Cross(b1, b2)|) plus 1e-9
/// of the coordinates. Legs prepared by BuildPrimitives.
int BridgeValidFrom(const PrimitiveGeometry& g, const Vec2& u, double finger_length,
                    const ValidMargins& margins) {
  const Vec2 n(-u.y(), u.x());
  const Vec2& b1 = g.unit1;
  const Vec2& b2 = g.unit2;
  const double lean[4] = {b1.dot(n) - kLean, b1.dot(u) - kLean, -kLean - b2.dot(n),
                          b2.dot(u) - kLean};  // all > 0 in BridgeAt
  bool sure = true;
  for (const double d : lean) {
    if (d < -1e-12) return 0;
    sure = sure && d > 1e-12;
  }
  if (!sure) return -1;
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const Vec2 w = (a2 - a1) - finger_length * u;
  const double x = Cross(b1, b2);
  const double tau1 = Cross(w, b2) / x, tau2 = Cross(w, b1) / x;
  const double l1 = g.len1, l2 = g.len2;
  const double margin = margins.margin;
  const double ends[4] = {tau1, l1 - tau1, tau2, l2 - tau2};  // all >= 0 in BridgeAt
  for (const double d : ends) {
    if (d < -margin) return 0;
    sure = sure && d > margin;
  }
  if (!sure) return -1;
  const Vec2 end1 = a1 + tau1 * b1, end2 = a2 + tau2 * b2;
  const double t = 0.5 * (end1.dot(n) + end2.dot(n));
  const double eps = 1e-12 * (l1 + l2);
  size_t k = 0;
  for (const Vec2& v : g.chain) {
    const double d = v.dot(n) - (t + eps);  // > 0 in BridgeAt
    const double m = margins.chain[k++];
    if (d < -m) return 0;
    sure = sure && d > m;
  }
  return sure ? 1 : -1;
}

/// A butterfly's root of f in the bracket [a, c] (f(a), f(c) of opposite signs, or f(c) == 0),
/// legs not prepared: the Illinois variant of regula falsi on f itself (superlinear,
/// bracketing) down to a few ulps. A value that is only a sign (`exact` false) is evaluated
/// first.
template <typename F>
double RootIllinois(const F& f, double a, double fa, bool a_exact, double c, double fc,
                    bool c_exact) {
  bool exact_ok = true;
  if (!a_exact) fa = f(a, &exact_ok);
  if (!c_exact) fc = f(c, &exact_ok);
  assert(exact_ok && ((fa < 0.0) != (fc < 0.0) || fc == 0.0));
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    const double tol =
        4.0 * std::numeric_limits<double>::epsilon() * std::max({1.0, std::abs(a), std::abs(c)});
    if (!(c - a > tol) || fc == 0.0) break;
    double m = (fa * c - fc * a) / (fa - fc);
    if (!(m > a && m < c)) m = 0.5 * (a + c);
    bool okm = false;
    const double fm = f(m, &okm);
    if (!okm) break;
    if (fm == 0.0) {
      a = c = m;
      break;
    }
    if ((fa < 0.0) == (fm < 0.0)) {
      a = m;
      fa = fm;
      if (side == -1) fc *= 0.5;
      side = -1;
    } else {
      c = m;
      fc = fm;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return fc == 0.0 ? c : 0.5 * (a + c);
}

/// A butterfly's root in the bracket [a, c] (values fa, fc of f or of its closed form, of
/// opposite signs, or fc == 0), legs prepared: safeguarded Newton on f(t) = finger 1's bridge
/// centre at u(t) + finger 2's at -u(t) (BridgeCenterAt, as BridgeAt computes them), u(t)
/// turned from u(mid.phi) by CosSinSmall (|t - mid.phi| <= pi / 4: within 1e-15 of the
/// true u(t), no library call), the slope from the closed form V.u(t) - R.(cos 2t, sin 2t);
/// a step leaving the bracket bisects it. Stops at a step below a few ulps of t, or a bracket
/// that narrow. Converges in a few evaluations where the regula falsi took about 11 of f with
/// two library sincos each, and the root is as accurate (tests/core/grasp_test.cc).
double RootNewton(const PrimitiveGeometry& gp, const PrimitiveGeometry& gq, double L,
                  const Frame& mid, const Vec2& v, const Vec2& r, double a, double fa, double c,
                  double fc) {
  if (fc == 0.0) return c;
  const auto value = [&](double t, double* slope, bool* ok) {
    double cd = 1.0, sd = 0.0;
    CosSinSmall(t - mid.phi, &cd, &sd);
    const double cp = mid.u.x() * cd - mid.u.y() * sd, sp = mid.u.y() * cd + mid.u.x() * sd;
    double c1 = 0.0, c2 = 0.0;
    *ok = BridgeCenterAt(gp, cp, sp, L, &c1) && BridgeCenterAt(gq, -cp, -sp, L, &c2);
    *slope = -v.x() * sp + v.y() * cp + 2.0 * (2.0 * r.x() * cp * sp - r.y() * (cp * cp - sp * sp));
    return c1 + c2;
  };
  const bool a_negative = fa < 0.0;
  const auto tolerance = [](double t) {
    return 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
  };
  double x = (fa * c - fc * a) / (fa - fc);
  if (!(x > a && x < c)) x = 0.5 * (a + c);
  for (int it = 0; it < 100; ++it) {
    double slope = 0.0;
    bool ok = false;
    const double fx = value(x, &slope, &ok);
    if (!ok) return 0.5 * (a + c);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == a_negative) {
      a = x;
      fa = fx;
    } else {
      c = x;
      fc = fx;
    }
    double next = x - fx / slope;
    if (!(next > a && next < c)) {
      // Past an end of the bracket: that end is the root when its own Newton step is below
      // the tolerance (a root at a sample); else bisect.
      if (!(next > a) && std::abs(fa) <= std::abs(slope) * tolerance(a)) return a;
      if (!(next < c) && std::abs(fc) <= std::abs(slope) * tolerance(c)) return c;
      next = 0.5 * (a + c);
    }
    const double tol = tolerance(x);
    if (std::abs(next - x) <= tol) return next;
    if (!(c - a > tol)) return 0.5 * (a + c);
    x = next;
  }
  return x;
}

/// A butterfly's pair of C primitives at the orientations of both fingers.
struct ButterflyPair {
  const Context& ctx;
  int p, q;
  const PrimitiveGeometry& gp;  ///< finger 1's notch
  const PrimitiveGeometry& gq;  ///< finger 2's notch
  double L;
  Interval common;    ///< orientations theta of both primitives' sets (finger 2 turned by pi)
  Interval feasible;  ///< ... where both bridges' ends can fall within their legs
  Frame mid;          ///< frame of common.Mid()
  bool prepared;      ///< legs prepared by BuildPrimitives: the closed form applies
};

/// The closed form of f (ClosedFormOf): per primitive, its bridge centre at phi is
/// apex.u(phi) - r.(cos 2 phi, sin 2 phi); `scale` bounds the size of its terms.
struct Terms {
  Vec2 apex = Vec2::Zero(), r = Vec2::Zero();
  double scale = 0.0;
};
struct ClosedForm {
  Terms tp, tq;
  Vec2 v = Vec2::Zero(), r = Vec2::Zero();  ///< f(t) = v.u(t) - r.(cos 2t, sin 2t)
  double margin = 0.0;                      ///< bound of its rounding
};

/// Cheap bounds: both bridge centres lie in their regions' bounding circles; over the
/// interval the offset between the circles' centres turns by at most its width. True when
/// there is no common delta, or the aperture is above the opening everywhere: no butterfly.
bool RegionsTooFar(const ButterflyPair& b) {
  const Box2& r1 = b.gp.region;
  const Box2& r2 = b.gq.region;
  const Vec2 c = 0.5 * (r1.lo + r1.hi) - 0.5 * (r2.lo + r2.hi);
  const double reach = 0.5 * ((r1.hi - r1.lo).norm() + (r2.hi - r2.lo).norm()) +
                       c.norm() * 0.5 * b.common.Width() + b.ctx.eps;
  if (std::abs(c.dot(b.mid.u)) > reach) return true;
  return std::abs(c.dot(b.mid.n)) > reach + b.ctx.grasper.max_opening;
}

/// In exact arithmetic a primitive's bridge centre at phi is A.u(phi) - (L / X) (P cos 2 phi +
/// Q sin 2 phi), A the leg lines' intersection, X = Cross(b1, b2), P = (b1x b2y + b1y b2x) / 2,
/// Q = (b1y b2y - b1x b2x) / 2 (whether or not the ends fall within the legs), so f(t) =
/// V.u(t) - R.(cos 2t, sin 2t) with V = A_p - A_q and R the sum of both (L / X) (P, Q).
/// Legs prepared.
ClosedForm ClosedFormOf(const PrimitiveGeometry& gp, const PrimitiveGeometry& gq, double L) {
  const auto terms = [L](const PrimitiveGeometry& g) {
    const Vec2& b1 = g.unit1;
    const Vec2& b2 = g.unit2;
    const Vec2 d = g.leg2.a - g.leg1.a;
    const double x = Cross(b1, b2);
    const double k1 = Cross(d, b2), k2 = Cross(d, b1);
    const double lx = L / x;
    return Terms{
        g.leg1.a + (k1 / x) * b1,
        {lx * 0.5 * (b1.x() * b2.y() + b1.y() * b2.x()),
         lx * 0.5 * (b1.y() * b2.y() - b1.x() * b2.x())},
        g.leg1.a.norm() + g.leg2.a.norm() + L + (std::abs(k1) + std::abs(k2) + L) / std::abs(x)};
  };
  ClosedForm cf;
  cf.tp = terms(gp);
  cf.tq = terms(gq);
  cf.v = cf.tp.apex - cf.tq.apex;
  cf.r = cf.tp.r + cf.tq.r;
  cf.margin = 1e-9 * (cf.tp.scale + cf.tq.scale + cf.v.norm() + cf.r.norm());
  return cf;
}

/// Exact sign test: the solver evaluates f only within the sample brackets that meet
/// `feasible` (samples are at most 0.098 of the width apart); true when f keeps one sign
/// there by more than the bound of the rounding, so that no bracket changes sign.
bool ClosedFormKeepsSign(const ButterflyPair& b, const ClosedForm& cf) {
  const double gap = 0.1 * b.common.Width();
  const double lo = std::max(b.common.lo, b.feasible.lo - gap);
  const double hi = std::min(b.common.hi, b.feasible.hi + gap);
  const double h = 0.5 * (hi - lo) * (1.0 + 1e-9) + 1e-12;
  if (!(lo <= hi && h < 0.25 * M_PI)) return false;
  const Frame m = FrameAt(0.5 * (lo + hi));
  double ch = 1.0, sh = 0.0;  // h < pi / 4: within a few ulps, far below the margin
  CosSinSmall(h, &ch, &sh);
  const Vec2& v = cf.v;
  const Vec2& r = cf.r;
  // The range of X cos d + Y sin d = |(X, Y)| cos(d - psi) over |d| <= w (w < pi/2).
  const auto range = [](double x, double y, double c, double s, double* mn, double* mx) {
    const double side = std::abs(y) * c;
    *mx = (x > 0.0 && side <= x * s) ? std::hypot(x, y) : x * c + std::abs(y) * s;
    *mn = (x < 0.0 && side <= -x * s) ? -std::hypot(x, y) : x * c - std::abs(y) * s;
  };
  double v_lo = 0.0, v_hi = 0.0, r_lo = 0.0, r_hi = 0.0;
  range(v.dot(m.u), v.dot(m.n), ch, sh, &v_lo, &v_hi);
  const Vec2 e(m.u.x() * m.u.x() - m.u.y() * m.u.y(), 2.0 * m.u.x() * m.u.y());
  const Vec2 e_n(-e.y(), e.x());
  range(r.dot(e), r.dot(e_n), ch * ch - sh * sh, 2.0 * sh * ch, &r_lo, &r_hi);
  return v_lo - r_hi > cf.margin || v_hi - r_lo < -cf.margin;
}

/// f(theta) = delta of finger 1's bridge - delta of finger 2's (BridgeCenter of both);
/// `defined` false where either bridge is not.
double CenterOffset(const ButterflyPair& b, double t, bool* defined) {
  double c1 = 0.0, c2 = 0.0;
  *defined = BridgeCenter(b.gp, t, b.L, &c1) && BridgeCenter(b.gq, t + M_PI, b.L, &c2);
  return c1 + c2;
}

/// A sample's f: `ok` and the value of f(t, &ok), or (exact false) only its sign.
struct SampleValue {
  bool ok = false, exact = true;
  double f = 0.0;
};

constexpr double kSure = 1e-12;

/// The lean tests of a C's bridge at u = (cp, sp) (sign -1: at -u): 1 sure to lean, 0 sure
/// not to, -1 within kSure of a limit.
int LeanTest(const PrimitiveGeometry& g, double sign, double cp, double sp) {
  const Vec2& b1 = g.unit1;
  const Vec2& b2 = g.unit2;
  const double b1n = sign * (b1.y() * cp - b1.x() * sp);
  const double b1u = sign * (b1.x() * cp + b1.y() * sp);
  const double b2n = sign * (b2.y() * cp - b2.x() * sp);
  const double b2u = sign * (b2.x() * cp + b2.y() * sp);
  if (b1n < kLean - kSure || b1u < kLean - kSure || b2n > -kLean + kSure || b2u < kLean - kSure) {
    return 0;
  }
  return b1n > kLean + kSure && b1u > kLean + kSure && b2n < -kLean - kSure && b2u > kLean + kSure
             ? 1
             : -1;
}

/// f at a sample t, from one sincos instead of two: finger 1's bridge centre as BridgeCenter
/// computes it, finger 2's (at t + pi) from the closed form with cos and sin of t, used only
/// where that decides as f would by far more than the rounding (the closed form, its lean
/// tests at -u(t), within 1e-12 of the limits, and the sum more than the sign test's margin
/// from 0); elsewhere f itself.
SampleValue SampleAt(const ButterflyPair& b, const ClosedForm& cf, double t) {
  SampleValue sv;
  const double offset = t - b.mid.phi;
  if (b.prepared && std::abs(offset) <= 0.8) {
    // First without any library call: u(t) from u(mid) turned by the offset (CosSinSmall,
    // within 1e-15 of u(t)); both fingers' lean tests and the whole closed form of f from
    // it, used where every lean test is decided by more than 1e-12 and the closed form is
    // farther from 0 than the margin (as the sign test on the interval). Either finger
    // surely not leaning: f(t) is not defined.
    double cd = 1.0, sd = 0.0;
    CosSinSmall(offset, &cd, &sd);
    const Vec2& mu = b.mid.u;
    const double cp = mu.x() * cd - mu.y() * sd, sp = mu.y() * cd + mu.x() * sd;
    const int lean_p = LeanTest(b.gp, 1.0, cp, sp);
    if (lean_p == 0) return sv;  // f(t) is not defined
    const int lean_q = LeanTest(b.gq, -1.0, cp, sp);
    if (lean_q == 0) return sv;
    if (lean_p == 1 && lean_q == 1) {
      const Vec2 e(cp * cp - sp * sp, 2.0 * cp * sp);
      const double closed = cf.v.x() * cp + cf.v.y() * sp - cf.r.dot(e);
      if (std::abs(closed) > cf.margin) {
        sv.ok = true;
        sv.exact = false;
        sv.f = closed;
        return sv;
      }
    }
  }
  if (b.prepared) {
    const double cp = std::cos(t), sp = std::sin(t);
    double c1 = 0.0;
    if (!BridgeCenterAt(b.gp, cp, sp, b.L, &c1)) return sv;  // f(t) is not defined either
    // Finger 2's leg tests at u(t + pi) ~ -u(t), n(t + pi) ~ -n(t).
    const Vec2& b1 = b.gq.unit1;
    const Vec2& b2 = b.gq.unit2;
    const double b1n = -(b1.x() * -sp + b1.y() * cp), b1u = -(b1.x() * cp + b1.y() * sp);
    const double b2n = -(b2.x() * -sp + b2.y() * cp), b2u = -(b2.x() * cp + b2.y() * sp);
    const bool lean =
        b1n > kLean + kSure && b1u > kLean + kSure && b2n < -kLean - kSure && b2u > kLean + kSure;
    const bool no_lean =
        b1n < kLean - kSure || b1u < kLean - kSure || b2n > -kLean + kSure || b2u < kLean - kSure;
    if (no_lean) return sv;  // f(t) is not defined
    if (lean) {
      const Vec2 e(cp * cp - sp * sp, 2.0 * cp * sp);
      const double c2 = -cf.tq.apex.x() * cp - cf.tq.apex.y() * sp - cf.tq.r.dot(e);
      const double closed = c1 + c2;
      if (std::abs(closed) > cf.margin) {
        sv.ok = true;
        sv.exact = false;
        sv.f = closed;
        return sv;
      }
    }
  }
  sv.f = CenterOffset(b, t, &sv.ok);
  return sv;
}

/// The orientation tolerance of the butterfly at theta: the reach (as SymmetricReach) of both
/// bridges valid at theta -+ h, each decided from u(theta) turned by h (one sincos per step,
/// not per bridge and side) where BridgeValidFrom is sure, else by BridgeAt. It is searched
/// within what is left of `feasible` (where both bridges can be valid, often far narrower
/// than `common`) on the nearer side, less kReachMargin beyond the slack of its ends: in
/// eighths of `common`, the 20 butterflies of a 100-vertex gear rim had a tolerance of 0 where
/// their bridges hold over 4.7 mrad.
double ButterflyReach(const ButterflyPair& b, double theta, const Frame& fr1) {
  constexpr double kReachMargin = 1e-7;  // rad
  const double h_max = std::min(theta - std::max(b.common.lo, b.feasible.lo + kReachMargin),
                                std::min(b.common.hi, b.feasible.hi - kReachMargin) - theta);
  ValidMargins margins_p, margins_q;
  if (b.prepared) {
    margins_p = ValidMarginsOf(b.gp, b.L);
    margins_q = ValidMarginsOf(b.gq, b.L);
  }
  const auto valid_at = [&](double angle, const Vec2& u) {
    const int sure_p = b.prepared ? BridgeValidFrom(b.gp, u, b.L, margins_p) : -1;
    if (sure_p == 0) return false;
    if (sure_p < 0 && !BridgeFor(b.ctx, b.p, angle, false).valid) return false;
    const int sure_q = b.prepared ? BridgeValidFrom(b.gq, -u, b.L, margins_q) : -1;
    if (sure_q >= 0) return sure_q == 1;
    return BridgeFor(b.ctx, b.q, angle, true).valid;
  };
  // Without chain vertices a bridge holds on one interval of orientations (each lean test
  // holds on a half circle, each end's bound on its leg on one interval within it:
  // EndsWithinLegs), and so do both bridges together.
  const bool chainless = b.gp.chain.empty() && b.gq.chain.empty();
  return Reach(
      h_max,
      [&](double h) {
        // h <= h_max <= half the width of `common` <= pi / 4: no library call (u within
        // 1e-15 of u(theta -+ h), as BridgeValidFrom needs).
        double ch = 1.0, sh = 0.0;
        if (h <= 0.8) {
          CosSinSmall(h, &ch, &sh);
        } else {
          ch = std::cos(h);
          sh = std::sin(h);
        }
        const Vec2& u0 = fr1.u;
        const Vec2 u_minus(u0.x() * ch + u0.y() * sh, u0.y() * ch - u0.x() * sh);
        const Vec2 u_plus(u0.x() * ch - u0.y() * sh, u0.y() * ch + u0.x() * sh);
        return valid_at(theta - h, u_minus) && valid_at(theta + h, u_plus);
      },
      chainless);
}

/// The butterfly at root theta of f, if both bridges are valid there, the two gradient
/// segments cross (equilibrium), the aperture is admissible and both finger bodies are free.
void FinishButterfly(const ButterflyPair& b, double theta, std::vector<Grasp>* out) {
  // BridgeFor(p, theta) and BridgeFor(q, theta, true) from the frames' cosines and sines.
  const Frame fr1 = FrameAt(theta), fr2 = FrameAt(theta + M_PI);
  const Bridge b1 = BridgeAtCosSin(b.gp, fr1.u.x(), fr1.u.y(), b.L);
  const Bridge b2 = BridgeAtCosSin(b.gq, fr2.u.x(), fr2.u.y(), b.L);
  if (!b1.valid || !b2.valid) return;
  const PrimitiveGeometry& g1 = b.gp;
  const PrimitiveGeometry& g2 = b.gq;
  const Vec2 p1 = Gradient(b1.end1, g1.leg1.b - g1.leg1.a, fr1);
  const Vec2 p2 = Gradient(b1.end2, g1.leg2.b - g1.leg2.a, fr1);
  const Vec2 q1 = Gradient(b2.end1, g2.leg1.b - g2.leg1.a, fr1);
  const Vec2 q2 = Gradient(b2.end2, g2.leg2.b - g2.leg2.a, fr1);
  const double delta = b1.center;
  const Context& ctx = b.ctx;
  if (!(ProperlyCross(p1, p2, q1, q2) && ApertureAdmissible(ctx, -b2.height - b1.height) &&
        FingerFree(ctx, fr1, b1.height, delta) && FingerFree(ctx, fr2, b2.height, b2.center))) {
    return;
  }
  Pose pose;
  pose.theta = theta;
  pose.theta_half = ButterflyReach(b, theta, fr1);
  const double r =
      std::min(CaptureHalfWidth(ctx, b.p, fr1, b1), CaptureHalfWidth(ctx, b.q, fr2, b2));
  pose.delta = delta;
  pose.delta_range = {delta - r, delta + r};
  Finish(ctx, GraspType::kButterfly, b.p, b.q, pose, fr1, b1.height, -b2.height, {b1.end1, b1.end2},
         {b2.end1, b2.end2}, out);
}

}  // namespace

void SolveButterfly(const Context& ctx, int p, int q, std::vector<Grasp>* out) {
  const Interval common = IntersectCircular(
      ctx.orientation[p], {ctx.orientation[q].lo - M_PI, ctx.orientation[q].hi - M_PI});
  if (!(common.Width() > 0.0)) return;
  // Both bridges valid at the root: theta within both ends-within-legs sets (a superset).
  const PrimitiveGeometry& gp = ctx.set.geometry[p];
  const PrimitiveGeometry& gq = ctx.set.geometry[q];
  const Interval& wp = gp.ends_within;
  const Interval& wq = gq.ends_within;
  if (wp.Empty() || wq.Empty()) return;
  const Interval both = IntersectCircular(wp, {wq.lo - M_PI, wq.hi - M_PI});
  if (both.Empty()) return;
  // `both` in the branch of `common` (both are expressed near orientation[p]).
  const double branch = kTwoPi * Round((common.Mid() - both.Mid()) / kTwoPi);
  const ButterflyPair b{ctx,
                        p,
                        q,
                        gp,
                        gq,
                        ctx.grasper.finger_length,
                        common,
                        {both.lo + branch, both.hi + branch},
                        FrameAt(common.Mid()),
                        gp.len1 > 0.0 && gq.len1 > 0.0};
  if (RegionsTooFar(b)) return;
  ClosedForm cf;
  if (b.prepared) {
    cf = ClosedFormOf(gp, gq, b.L);
    if (ClosedFormKeepsSign(b, cf)) return;
  }
  // Roots of f by sampling over the open common interval: samples whose neighbouring
  // brackets both miss `feasible` are not evaluated (a root there gives no butterfly); a
  // bracket with a sign change is solved by RootNewton (legs prepared) or the Illinois
  // variant of regula falsi, down to a few ulps.
  static const std::array<double, kButterflySamples + 1> factors = [] {
    std::array<double, kButterflySamples + 1> table{};
    for (int k = 0; k <= kButterflySamples; ++k) {
      table[k] = 1.0 - std::cos(M_PI * k / kButterflySamples);
    }
    return table;
  }();
  const auto sample = [&](int i) { return ChebyshevSample(common.lo, common.hi, factors[i]); };
  const auto bracket_feasible = [&](double a, double c) {
    return c >= b.feasible.lo && a <= b.feasible.hi;
  };
  const auto f = [&b](double t, bool* defined) { return CenterOffset(b, t, defined); };
  double prev_t = 0.0, prev_f = 0.0;
  bool prev_ok = false, prev_exact = true;
  for (int i = 1; i < kButterflySamples; ++i) {
    const double t = sample(i);
    const bool left = i > 1 && bracket_feasible(sample(i - 1), t);
    const bool right = i + 1 < kButterflySamples && bracket_feasible(t, sample(i + 1));
    if (!left && !right) {
      prev_t = t;
      prev_ok = false;
      continue;
    }
    const SampleValue value = SampleAt(b, cf, t);
    const bool ok = value.ok;
    const double v = value.f;
    // A sign value is non-zero and has the sign of f, so the bracket test decides as on f;
    // the root finder starts from f's values.
    if (ok && prev_ok && ((prev_f < 0.0) != (v < 0.0) || v == 0.0) && bracket_feasible(prev_t, t)) {
      const double theta = b.prepared
                               ? RootNewton(gp, gq, b.L, b.mid, cf.v, cf.r, prev_t, prev_f, t, v)
                               : RootIllinois(f, prev_t, prev_f, prev_exact, t, v, value.exact);
      FinishButterfly(b, theta, out);
    }
    prev_t = t;
    prev_f = v;
    prev_ok = ok;
    prev_exact = value.exact;
  }
}

}  // namespace binpick::core::planner
