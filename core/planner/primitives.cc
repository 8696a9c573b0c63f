#include "core/planner/primitives.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/planner/internal/primitives_geometry.h"

namespace binpick::core {
namespace {

// The paper's parameters (l, a, d, h) of an oriented segment; with `frame`, also u(a) and
// n(a) into it (the values d and h are computed with).
void SetParameters(const Segment2& seg, Primitive* p, const double* angle = nullptr,
                   planner::PrimitiveGeometry* frame = nullptr) {
  const Vec2 delta = seg.b - seg.a;
  p->segment = seg;
  p->l = delta.norm();
  p->a = angle != nullptr ? *angle : std::atan2(delta.y(), delta.x());
  const Vec2 mid = 0.5 * (seg.a + seg.b);
  const Vec2 u = Direction(p->a), n = LeftNormal(p->a);
  p->d = mid.dot(u);
  p->h = mid.dot(n);
  if (frame != nullptr) {
    frame->u = u;
    frame->n = n;
  }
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

double BoxGapSquared(const Box2& a, const Box2& b) {
  const Vec2 gap = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec2::Zero());
  return gap.squaredNorm();
}

Interval Around(double lo, double hi) {
  // Express [lo, hi] with lo in (-pi, pi].
  const double shift = planner::Wrap(lo) - lo;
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
  const double k = Round((a.Mid() - b.Mid()) / kTwoPi);
  const Interval shifted{b.lo + k * kTwoPi, b.hi + k * kTwoPi};
  return {std::max(a.lo, shifted.lo), std::min(a.hi, shifted.hi)};
}

StraightContact StraightAt(const Segment2& seg, double phi, double c, double finger_length) {
  return StraightAt(seg, Direction(phi), LeftNormal(phi), c, finger_length);
}

StraightContact StraightAt(const Segment2& seg, const Vec2& u, const Vec2& n, double c,
                           double finger_length) {
  StraightContact out;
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
  return BridgeAtCosSin(g, std::cos(phi), std::sin(phi), finger_length);
}

Bridge BridgeAtCosSin(const PrimitiveGeometry& g, double cp, double sp, double finger_length) {
  Bridge out;
  const Vec2 u(cp, sp), n(-sp, cp);
  Vec2 b1 = g.unit1, b2 = g.unit2;
  double l1 = g.len1, l2 = g.len2;
  if (!(l1 > 0.0)) {  // legs not prepared by BuildPrimitives
    const Vec2 d1 = g.leg1.b - g.leg1.a, d2 = g.leg2.b - g.leg2.a;
    l1 = d1.norm();
    l2 = d2.norm();
    b1 = d1 / l1;
    b2 = d2 / l2;
  }
  const double b1n = b1.dot(n), b1u = b1.dot(u), b2n = b2.dot(n), b2u = b2.dot(u);
  // Leg 1 rises into the notch, leg 2 comes down out of it; both lean outwards, by more
  // than 1e-9 rad: a leg parallel or perpendicular to the jaw (a right-angle corner at the
  // end of the orientation set) is a flush or vertex contact, not a bridge.
  constexpr double kLean = 1e-9;
  if (!(b1n > kLean && b1u > kLean && b2n < -kLean && b2u > kLean)) return out;
  // The jaw from end1 = A1 + tau1 b1 to end2 = A2 + tau2 b2 = end1 + L u: a 2x2 linear
  // system, well conditioned even where a leg turns parallel to the jaw (b.n -> 0).
  const Vec2& a1 = g.leg1.a;
  const Vec2& a2 = g.leg2.a;
  const Vec2 w = (a2 - a1) - finger_length * u;
  const double x = Cross(b1, b2);  // -sin(spread) < 0
  const double tau1 = Cross(w, b2) / x, tau2 = Cross(w, b1) / x;
  out.defined = true;
  out.end1 = a1 + tau1 * b1;
  out.end2 = a2 + tau2 * b2;
  const double t = 0.5 * (out.end1.dot(n) + out.end2.dot(n));
  out.height = t;
  out.center = 0.5 * (out.end1.dot(u) + out.end2.dot(u));
  if (!(tau1 >= 0.0 && tau1 <= l1 && tau2 >= 0.0 && tau2 <= l2)) return out;
  const double eps = 1e-12 * (l1 + l2);
  for (const Vec2& v : g.chain) {
    if (!(v.dot(n) > t + eps)) return out;
  }
  out.valid = true;
  return out;
}

Interval EndsWithinLegs(const PrimitiveGeometry& g, double beta2, double spread,
                        double finger_length) {
  const double L = finger_length;
  const Vec2& b1 = g.unit1;
  const Vec2& b2 = g.unit2;
  const double X = Cross(b1, b2);  // -sin(spread) < 0
  const Vec2 D = g.leg2.a - g.leg1.a;
  const double k1 = Cross(D, b2), k2 = Cross(D, b1);
  // Slack on tau (m): covers the rounding of this closed form and of BridgeAt's (the same
  // linear system, solved with the legs' cross products).
  const double eps = 1e-9 * (g.len1 + g.len2 + L + D.norm()) / std::max(std::abs(X), 1e-300);
  // x = phi - beta2 in the open set (x_lo, x_hi) within (0, pi/2); there
  // sin(beta2 - phi) = -sin x and sin(beta1 - phi) = sin(spread - x).
  const double x_lo = std::max(spread - 0.5 * M_PI, 0.0), x_hi = std::min(spread, 0.5 * M_PI);
  double lo = x_lo, hi = x_hi;
  const Interval none{1.0, 0.0};
  // tau_1 <= l_1: sin x >= -vA; tau_1 >= 0: sin x <= -vB; tau_2 <= l_2: sin(spread - x)
  // <= vC; tau_2 >= 0: sin(spread - x) >= vD. Bounds that no x meets first, then arcsines.
  const double va = -(k1 - (g.len1 + eps) * X) / L;
  if (va >= 1.0) return none;
  const double vb = -(k1 + eps * X) / L;
  if (vb <= 0.0) return none;
  const double vc = (k2 - (g.len2 + eps) * X) / L;
  if (vc <= 0.0) return none;
  const double vd = (k2 + eps * X) / L;
  if (vd >= 1.0) return none;
  constexpr double kSlack = 1e-9;  // rad: rounding of atan2, asin and of u(phi) in BridgeAt
  if (va > 0.0) lo = std::max(lo, std::asin(va));
  if (vb < 1.0) hi = std::min(hi, std::asin(vb));
  if (vc < 1.0) lo = std::max(lo, spread - std::asin(vc));
  if (vd > 0.0) hi = std::min(hi, spread - std::asin(vd));
  lo = std::max(lo - kSlack, x_lo);
  hi = std::min(hi + kSlack, x_hi);
  if (lo > hi) return none;
  return {beta2 + lo, beta2 + hi};
}

/// One contour of the silhouette as BuildPrimitives' passes read it, with the planner's
/// constants: each pass appends its primitives of the contour to `set`.
struct ContourPass {
  PrimitiveSet* set;
  int ci;  ///< contour index
  const std::vector<Vec2>& P;
  int n;
  bool closed;
  int edges;
  // The contour's edge vectors, lengths and directions (atan2), shared by the passes.
  const Vec2* edge_vec;
  const double* edge_len;
  const double* edge_angle;
  double L;            ///< finger length
  double long_chord;   ///< a squared length whose root is > L
  double short_chord;  ///< ... whose root is < L
  double cone;         ///< atan(friction)
  bool vertex_parameters;

  /// Vertex index k, for k in [-n, 2n) without a division in the common case.
  int wrap(int k) const { return k < 0 ? k + n : (k >= n ? k - n : k); }
  const Vec2& at(int k) const { return P[wrap(k)]; }
  Segment2 edge(int k) const { return Segment2{at(k), at(k + 1)}; }
  void add(const Primitive& p, PrimitiveGeometry g) const {
    set->primitives.push_back(p);
    set->geometry.push_back(std::move(g));
  }

  /// Pass 1: an S per edge.
  void AddEdges() const {
    for (int i = 0; i < edges; ++i) {
      Primitive p;
      p.type = PrimitiveType::kStraight;
      p.contour = ci;
      p.vertex = i;
      p.end_vertex = wrap(i + 1);
      PrimitiveGeometry g;
      SetParameters(edge(i), &p, &edge_angle[i], &g);  // the same atan2 of the same vector
      g.orientation = Around(p.a - cone, p.a + cone);
      g.region = SegmentBox(p.segment);
      add(p, std::move(g));
    }
  }

  /// Pass 2: an S per slot bridge.
  void AddSlotBridges() const {
    // Slots narrower than L: chord P_i P_j with the vertices between strictly on its
    // left (the part side) and the outer neighbours on its left or on it.
    for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
      for (int m = 2; m <= kMaxBridgeSpan && m <= n - 2; ++m) {
        if (!closed && i + m > n - 2) break;
        const Vec2& pi = at(i);
        const Vec2& pj = at(i + m);
        const Vec2 chord = pj - pi;
        // Clearly longer than L (by far more than the rounding of the square root).
        if (chord.squaredNorm() > long_chord) continue;
        const double len = chord.norm();
        if (!(len > 0.0) || len > L) continue;
        const double tol = 1e-12 * len;
        // Cross(chord, v) >= -tol |v| and > tol |v|, with |v| taken only where the sign
        // of the cross product, or its bound by tol (|v_x| + |v_y|) >= tol |v| (with a
        // relative margin of 1e-12, far above the rounding), does not decide.
        const auto on_left_or_on = [&](const Vec2& v) {
          const double c = Cross(chord, v);
          return c >= 0.0 || c >= -tol * v.norm();
        };
        const auto strictly_left = [&](const Vec2& v) {
          const double c = Cross(chord, v);
          if (!(c > 0.0)) return false;
          if (c > tol * (std::abs(v.x()) + std::abs(v.y())) * (1.0 + 1e-12)) return true;
          return c > tol * v.norm();
        };
        bool ok = on_left_or_on(at(i - 1) - pi) && on_left_or_on(at(i + m + 1) - pi);
        for (int k = i + 1; ok && k < i + m; ++k) ok = strictly_left(at(k) - pi);
        if (!ok) continue;
        Primitive p;
        p.type = PrimitiveType::kStraight;
        p.contour = ci;
        p.vertex = wrap(i);
        p.end_vertex = wrap(i + m);
        p.bridge = true;
        PrimitiveGeometry g;
        SetParameters({pi, pj}, &p, nullptr, &g);
        g.orientation = Around(p.a - cone, p.a + cone);
        g.region = SegmentBox(p.segment);
        add(p, std::move(g));
      }
    }
  }

  /// Pass 3: a V per convex vertex.
  void AddVertices() const {
    for (int i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
      const int e_in = wrap(i - 1), e_out = i;
      const Vec2& din = edge_vec[e_in];
      const Vec2& dout = edge_vec[e_out];
      if (!(Cross(din, dout) > 0.0)) continue;
      const double beta_in = edge_angle[e_in];
      const double turn = planner::Wrap(edge_angle[e_out] - beta_in);  // in (0, pi)
      Primitive p;
      p.type = PrimitiveType::kConvex;
      p.contour = ci;
      p.vertex = p.end_vertex = i;
      const Vec2 axis = (din.normalized() + dout.normalized()).normalized();
      const Segment2 seg{at(i) - 0.5 * L * axis, at(i) + 0.5 * L * axis};
      if (vertex_parameters) {
        SetParameters(seg, &p);
      } else {
        p.segment = seg;
      }
      PrimitiveGeometry g;
      g.orientation = Around(beta_in, beta_in + turn);
      g.region = BoxOf({at(i)});
      add(p, std::move(g));
    }
  }

  /// A jaw of length L fits between the legs of a wide notch: their distance <= L <= the
  /// largest distance between their end points.
  bool JawFitsBetween(const Segment2& e1, const Segment2& e2) const {
    const Box2 box1 = SegmentBox(e1), box2 = SegmentBox(e2);
    const double gap2 = BoxGapSquared(box1, box2);
    if (gap2 > long_chord) return false;  // clearly farther than L
    // The square roots only where the squares are within 1e-12 of L^2 (clearly
    // nearer, or clearly farther, decides as the roots would).
    if (!(gap2 < short_chord) && BoxDistance(box1, box2) > L) return false;
    const double far2 = std::max({(e1.a - e2.a).squaredNorm(), (e1.a - e2.b).squaredNorm(),
                                  (e1.b - e2.a).squaredNorm(), (e1.b - e2.b).squaredNorm()});
    if (!(far2 > long_chord)) {
      const double far = std::max(
          {(e1.a - e2.a).norm(), (e1.a - e2.b).norm(), (e1.b - e2.a).norm(), (e1.b - e2.b).norm()});
      if (far < L) return false;
    }
    return true;
  }

  /// Whether the bridge of notch `g` is valid at some sampled orientation of (lo, hi);
  /// samples where the ends cannot fall within the legs (`within`) are invalid without a test.
  bool BridgeSampled(const PrimitiveGeometry& g, double lo, double hi,
                     const Interval& within) const {
    static const std::array<double, kNotchSamples + 1> factors = [] {
      std::array<double, kNotchSamples + 1> table{};
      for (int k = 0; k <= kNotchSamples; ++k) {
        table[k] = 1.0 - std::cos(M_PI * k / kNotchSamples);
      }
      return table;
    }();
    for (int k = 1; k < kNotchSamples; ++k) {
      const double phi = ChebyshevSample(lo, hi, factors[k]);
      if (phi < within.lo || phi > within.hi) continue;
      if (BridgeAt(g, phi, L).valid) return true;
    }
    return false;
  }

  /// Pass 4: a C per bridged notch.
  void AddNotches() const {
    // Notches: legs e_i and e_j = e_{i+m}; the legs must turn clockwise (the notch
    // opens towards the jaw); for m >= 2 the vertices between must lie above the bridge
    // (checked by BridgeAt; the notch is kept if a sampled orientation admits one).
    for (int i = 0; i < edges; ++i) {
      for (int m = 1; m <= kMaxNotchSpan && m <= n - 2; ++m) {
        if (!closed && i + m >= edges) break;
        const int j = wrap(i + m);
        const double beta1 = edge_angle[i], beta2 = edge_angle[j];
        const double spread = planner::Wrap(beta1 - beta2);
        if (!(spread > 1e-9 && spread < M_PI - 1e-9)) continue;
        const Segment2 e1 = edge(i), e2 = edge(j);
        if (m >= 2 && !JawFitsBetween(e1, e2)) continue;
        PrimitiveGeometry g;
        g.leg1 = e1;
        g.leg2 = e2;
        g.len1 = edge_len[i];
        g.len2 = edge_len[j];
        g.unit1 = edge_vec[i] / g.len1;
        g.unit2 = edge_vec[j] / g.len2;
        const double lo = beta2 + std::max(spread - 0.5 * M_PI, 0.0);
        const double hi = beta2 + std::min(spread, 0.5 * M_PI);
        if (m >= 2) {
          // Each vertex between must be above some jaw X Y (X on leg 1, Y on leg 2):
          // Cross(Y - X, v - X) is bilinear in the two leg parameters, so its largest
          // value is at a pair of leg end points. (Tested before the arcsines below.)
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
        // Where both ends can fall within the legs (closed form): no orientation, no C.
        const Interval within = EndsWithinLegs(g, beta2, spread, L);
        if (within.Empty()) continue;
        // Keep a wide notch only if the bridge exists somewhere.
        if (m >= 2 && !BridgeSampled(g, lo, hi, within)) continue;
        g.orientation = Around(lo, hi);
        const double shift = g.orientation.lo - lo;
        g.ends_within = {within.lo + shift, within.hi + shift};
        g.region = BoxOf({e1.a, e1.b, e2.a, e2.b});
        Primitive p;
        p.type = PrimitiveType::kConcave;
        p.contour = ci;
        p.vertex = wrap(i + 1);
        p.end_vertex = j;
        if (vertex_parameters) {
          SetParameters({e1.a, e2.b}, &p);
        } else {
          p.segment = {e1.a, e2.b};
        }
        add(p, std::move(g));
      }
    }
  }
};

PrimitiveSet BuildPrimitives(const Silhouette& silhouette, const Grasper& grasper) {
  PrimitiveSet set;
  BuildPrimitives(silhouette, grasper, &set);
  return set;
}

void BuildPrimitives(const Silhouette& silhouette, const Grasper& grasper, PrimitiveSet* out,
                     bool vertex_parameters) {
  PrimitiveSet& set = *out;
  set.primitives.clear();
  set.geometry.clear();
  size_t vertices = 0;
  for (const auto& c : silhouette.contours) vertices += c.points.size();
  set.primitives.reserve(3 * vertices);
  set.geometry.reserve(3 * vertices);
  const double L = grasper.finger_length;
  const double long_chord = L * L * (1.0 + 1e-12);   // a squared length whose root is > L
  const double short_chord = L * L * (1.0 - 1e-12);  // ... whose root is < L
  const double cone = std::atan(grasper.friction);
  // Per contour, once: edge vectors, lengths and directions (atan2), reused by every pass;
  // contour ci's edges are [first_edge[ci], first_edge[ci + 1]) of the flat arrays, whose
  // memory is kept for the thread's next call.
  const size_t contours = silhouette.contours.size();
  thread_local std::vector<Vec2> all_edge_vecs;
  thread_local std::vector<double> all_edge_lens, all_edge_angles;
  thread_local std::vector<size_t> first_edge;
  all_edge_vecs.resize(vertices);
  all_edge_lens.resize(vertices);
  all_edge_angles.resize(vertices);
  first_edge.assign(contours + 1, 0);
  for (size_t ci = 0, e = 0; ci < contours; ++ci) {
    const auto& P = silhouette.contours[ci].points;
    const size_t n = P.size();
    first_edge[ci] = e;
    for (size_t k = 0; k < n; ++k, ++e) {
      const Vec2 d = P[k + 1 < n ? k + 1 : 0] - P[k];
      all_edge_vecs[e] = d;
      all_edge_lens[e] = d.norm();
      all_edge_angles[e] = Angle(d);
    }
    first_edge[ci + 1] = e;
  }
  // Pass 1: S edges; pass 2: S bridges; pass 3: V; pass 4: C (deterministic order).
  const auto contour_pass = [&](int ci) {
    const Contour& contour = silhouette.contours[ci];
    const int n = static_cast<int>(contour.points.size());
    return ContourPass{&set,
                       ci,
                       contour.points,
                       n,
                       contour.closed,
                       contour.closed ? n : n - 1,
                       all_edge_vecs.data() + first_edge[ci],
                       all_edge_lens.data() + first_edge[ci],
                       all_edge_angles.data() + first_edge[ci],
                       L,
                       long_chord,
                       short_chord,
                       cone,
                       vertex_parameters};
  };
  const int count = static_cast<int>(contours);
  for (int ci = 0; ci < count; ++ci) contour_pass(ci).AddEdges();
  for (int ci = 0; ci < count; ++ci) contour_pass(ci).AddSlotBridges();
  for (int ci = 0; ci < count; ++ci) contour_pass(ci).AddVertices();
  for (int ci = 0; ci < count; ++ci) contour_pass(ci).AddNotches();
}

}  // namespace planner

std::vector<Primitive> SegmentPrimitives(const Silhouette& silhouette, const Grasper& grasper) {
  ValidateGrasper(grasper);
  return planner::BuildPrimitives(silhouette, grasper).primitives;
}

}  // namespace binpick::core
