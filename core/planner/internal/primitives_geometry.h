// Internal to the grasp planner (namespace core::planner; users include
// core/planner/primitives.h, which has the public Primitive): the geometry of the primitives:
// the orientation set of each primitive, its contact region, and the local contact of one
// jaw on it at a given orientation. Used by the planner (core/planner/*.cc); tested in
// tests/core/planner/primitives_test.cc.
//
// A jaw at finger orientation phi has direction u = u(phi), closes along n = n(phi) and
// spans the lateral window [c - L/2, c + L/2] of s = p.u. Its contact height is y = p.n
// of the first material it meets. Finger 1 of a grasp at theta is the jaw at phi = theta,
// c = delta; finger 2 is the jaw at phi = theta + pi, c = -delta, height -t2.
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/geometry/segment_grid.h"
#include "core/planner/grasp.h"

namespace binpick::core::planner {

/// Largest number of edges a slot bridge (S chord) spans, and of edges between the two
/// legs of a C primitive plus one. Longer slots and notches are not bridged.
constexpr int kMaxBridgeSpan = 8;
constexpr int kMaxNotchSpan = 4;

/// The vertices strictly between the two legs of a C primitive (at most kMaxNotchSpan - 2),
/// stored inline: a PrimitiveGeometry owns no heap memory.
class NotchChain {
 public:
  void push_back(const Vec2& v) {
    assert(size_ < static_cast<int>(points_.size()));
    points_[static_cast<size_t>(size_++)] = v;
  }
  const Vec2* begin() const { return points_.data(); }
  const Vec2* end() const { return points_.data() + size_; }
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  static_assert(kMaxNotchSpan - 2 == 2, "initialise every point below");
  std::array<Vec2, kMaxNotchSpan - 2> points_{Vec2::Zero(), Vec2::Zero()};
  int size_ = 0;
};

/// Planner data of one primitive, parallel to the Primitive list.
struct PrimitiveGeometry {
  /// Finger orientations phi at which the primitive can carry the contact: S: [a - atan mu,
  /// a + atan mu]; V: between its two edge directions; C: an interval containing every
  /// orientation at which the bridge exists (the exact test is BridgeAt). lo in (-pi, pi].
  Interval orientation;
  Box2 region;  ///< bounding box of every point the jaw can touch on the primitive.
  /// S only: u = Direction(a) and n = LeftNormal(a) of the primitive's own orientation a, the
  /// values its (d, h) were computed with (the planner's frame of the S at theta = a).
  Vec2 u = Vec2::Zero(), n = Vec2::Zero();
  // C only: the two legs, each from its start to its end in contour order, and the
  // vertices strictly between the bridge ends (the chain that must stay above the jaw).
  Segment2 leg1, leg2;
  NotchChain chain;
  // C only, derived from the legs by BuildPrimitives: unit directions and lengths (BridgeAt
  // recomputes them when len1 == 0), and the orientations outside which the bridge's two
  // ends cannot both fall within the legs: a closed superset (grown for rounding) of
  // {phi : BridgeAt(phi).valid}, in the same 2 pi branch as `orientation`.
  Vec2 unit1 = Vec2::Zero(), unit2 = Vec2::Zero();
  double len1 = 0.0, len2 = 0.0;
  Interval ends_within;
};

struct PrimitiveSet {
  std::vector<Primitive> primitives;
  std::vector<PrimitiveGeometry> geometry;
};

/// Segments the silhouette (SegmentPrimitives is BuildPrimitives(...).primitives).
PrimitiveSet BuildPrimitives(const Silhouette& silhouette, const Grasper& grasper);
/// The same into `out`, whose vectors are cleared and refilled (their memory is reused).
/// With `vertex_parameters` false, the paper's parameters (l, a, d, h) of the V and C
/// primitives are left at zero (their segments, geometry and everything of the S primitives
/// are the same): the grasp planner reads them of S primitives only, and they cost an atan2
/// and a sincos each.
void BuildPrimitives(const Silhouette& silhouette, const Grasper& grasper, PrimitiveSet* out,
                     bool vertex_parameters = true);

/// Orientation samples of an open interval (lo, hi), k = 1 .. count - 1, denser towards
/// the ends (where a bridge turns parallel to a leg and its position changes fastest).
inline double ChebyshevSample(double lo, double hi, int k, int count) {
  return lo + (hi - lo) * 0.5 * (1.0 - std::cos(M_PI * k / count));
}
/// The same sample from its precomputed factor 1 - cos(pi k / count) (bit-identical).
inline double ChebyshevSample(double lo, double hi, double factor) {
  return lo + (hi - lo) * 0.5 * factor;
}
/// cos d and sin d for |d| <= 0.8 without the library call: Taylor polynomials to d^18 and
/// d^17 (truncation below 1e-19 there), evaluated in d^2; within a few ulps of
/// the true values (not bit-identical to std::cos, std::sin). For tests that only need u(phi)
/// to within far less than their margins.
inline void CosSinSmall(double d, double* c, double* s) {
  const double z = d * d;
  // 1 / (2k + 1)! and 1 / (2k)!, k = 0 .. 8 (sin), 0 .. 9 (cos).
  constexpr double kS[] = {1.0,
                           -1.0 / 6.0,
                           1.0 / 120.0,
                           -1.0 / 5040.0,
                           1.0 / 362880.0,
                           -1.0 / 39916800.0,
                           1.0 / 6227020800.0,
                           -1.0 / 1307674368000.0,
                           1.0 / 355687428096000.0};
  constexpr double kC[] = {1.0,
                           -1.0 / 2.0,
                           1.0 / 24.0,
                           -1.0 / 720.0,
                           1.0 / 40320.0,
                           -1.0 / 3628800.0,
                           1.0 / 479001600.0,
                           -1.0 / 87178291200.0,
                           1.0 / 20922789888000.0,
                           -1.0 / 6402373705728000.0};
  // Estrin's scheme (short dependency chains), the leading terms added last.
  const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double ts = z * kS[1] + z2 * (kS[2] + kS[3] * z) +
                    z4 * ((kS[4] + kS[5] * z) + z2 * (kS[6] + kS[7] * z)) + z8 * kS[8];
  const double tc = z2 * (kC[2] + kC[3] * z) +
                    z4 * ((kC[4] + kC[5] * z) + z2 * (kC[6] + kC[7] * z)) +
                    z8 * (kC[8] + kC[9] * z);
  *s = d + d * ts;
  *c = 1.0 + (kC[1] * z + tc);
}

constexpr int kNotchSamples = 12;      ///< existence test of a wide notch's bridge
constexpr int kButterflySamples = 16;  ///< root bracketing of a butterfly

/// A jaw resting on a notch: its ends on the two legs.
struct Bridge {
  bool defined = false;  ///< the leg lines admit a bridge (legs lean outwards); values set.
  bool valid = false;    ///< and its ends fall within the legs, the chain above the jaw.
  double height = 0.0;   ///< y of the jaw line, frame phi.
  double center = 0.0;   ///< c of the jaw (lateral coordinate of its midpoint), frame phi.
  Vec2 end1 = Vec2::Zero(), end2 = Vec2::Zero();  ///< world points on leg1 and leg2.
};

/// The jaw of length L at orientation phi resting with its two ends on the legs of C
/// primitive `g`, in closed form: with c_k = b_k.u / b_k.n for the leg directions b_k,
/// the end on leg k at height t has s_k(t) = A_k.u + (t - A_k.n) c_k, and s_2 - s_1 = L is
/// linear in t. Valid when both legs lean outwards (b.u > 0, the lower parts of the legs
/// outside the window), the ends fall within the legs, and the chain lies above the jaw.
Bridge BridgeAt(const PrimitiveGeometry& g, double phi, double finger_length);
/// The same from cos phi and sin phi (bit-identical to BridgeAt with these values).
Bridge BridgeAtCosSin(const PrimitiveGeometry& g, double cp, double sp, double finger_length);

/// The orientations phi in (beta2 + max(spread - pi/2, 0), beta2 + min(spread, pi/2)) (the
/// C's orientation set, spread = beta1 - beta2 of its legs) at which both bridge ends fall
/// within the legs, in closed form: on that set the leg parameters of the two ends are
/// tau_1 = (Cross(D, b2) - L sin(beta2 - phi)) / X and tau_2 = (Cross(D, b1) - L sin(beta1 -
/// phi)) / X (D = A2 - A1, X = Cross(b1, b2) < 0), both decreasing in phi, so each bound
/// 0 <= tau_k <= l_k is one arcsine. Grown by a length slack on tau and by 1e-9 rad: a
/// superset of where BridgeAt is valid (BridgeAt solves the same system). Empty() if none.
/// `g` needs leg1, leg2, unit1, unit2, len1, len2.
Interval EndsWithinLegs(const PrimitiveGeometry& g, double beta2, double spread,
                        double finger_length);

/// WrapAngle(angle), bit for bit, without its fmod where angle + pi is already in (0, 2 pi]
/// (fmod returns such a value unchanged): the common case of a difference of two angles.
inline double Wrap(double angle) {
  const double shifted = angle + M_PI;
  if (shifted > 0.0 && shifted <= 2.0 * M_PI) return shifted - M_PI;
  return WrapAngle(angle);
}

/// std::round(x) (halves away from zero), bit for bit, without the library call where
/// |x| < 2^52: the integer part by truncation, x minus it is exact there, and a zero result
/// keeps the sign of x.
inline double Round(double x) {
  if (!(std::abs(x) < 0x1.0p52)) return std::round(x);
  const double t = static_cast<double>(static_cast<int64_t>(x));
  if (std::abs(x - t) >= 0.5) return t + std::copysign(1.0, x);
  return t == 0.0 ? std::copysign(0.0, x) : t;
}

/// Whether angle `phi` lies in the interval `range` taken modulo 2 pi (range width < 2 pi).
inline bool AngleIn(double phi, const Interval& range) {
  if (range.Empty()) return false;
  const double d = phi - range.lo;
  // in [-pi, pi]; std::remainder returns a |d| <= pi unchanged
  const double x = std::abs(d) <= M_PI ? d : std::remainder(d, 2.0 * M_PI);
  return (x >= 0.0 && x <= range.Width()) || (x + 2.0 * M_PI <= range.Width());
}

/// The jaw at (phi, c) resting on straight primitive segment `seg`: height = min p.n over
/// the part of the segment inside the window; the contact is that part. valid = false when
/// the segment is outside the window.
struct StraightContact {
  bool valid = false;
  double height = 0.0;
  Segment2 contact;
  double s_lo = 0.0, s_hi = 0.0;  ///< lateral extent of the contact, frame phi.
};
StraightContact StraightAt(const Segment2& seg, double phi, double c, double finger_length);
/// The same with u = Direction(phi) and n = LeftNormal(phi) given (bit-identical).
StraightContact StraightAt(const Segment2& seg, const Vec2& u, const Vec2& n, double c,
                           double finger_length);

/// Intersection of circular intervals a and b (widths < 2 pi each, sum < 2 pi): the result
/// is expressed near a; Empty() when they do not meet.
Interval IntersectCircular(const Interval& a, const Interval& b);

}  // namespace binpick::core::planner
