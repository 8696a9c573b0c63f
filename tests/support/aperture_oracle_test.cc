// Tests of the numeric grasp oracle itself, on cases solved by hand, and of the random
// polygon generators it is fed with.
#include "tests/support/aperture_oracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/support/random_polygons.h"
#include "tests/support/test_polygons.h"

namespace binpick::core::oracle {
namespace {

using test_support::ClosedPolygon;
using test_support::MakeGrasper;

constexpr double kTol = 1e-12;

Silhouette Rectangle(double w, double h) {
  return ClosedPolygon({{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}});
}

// Square ring: outer half side a (counter-clockwise), square hole of half side b (clockwise).
Silhouette Ring(double a, double b) {
  Silhouette s = Rectangle(2 * a, 2 * a);
  s.contours.push_back({{{-b, -b}, {-b, b}, {b, b}, {b, -b}}, true});
  return s;
}

TEST(ApertureOracleTest, RectangleAtThetaZeroClosesToItsHeight) {
  const ApertureOracle oracle(Rectangle(0.06, 0.04), MakeGrasper(0.03, 0.01, 0.12));
  for (const double delta : {0.0, 0.01, -0.02, 0.04}) {  // 0.04: jaw half off the part
    const PoseEvaluation ev = oracle.Evaluate(0.0, delta);
    ASSERT_EQ(ev.candidates.size(), 1u) << delta;
    EXPECT_NEAR(ev.candidates[0].t1, -0.02, kTol);
    EXPECT_NEAR(ev.candidates[0].t2, 0.02, kTol);
    EXPECT_NEAR(ev.candidates[0].w, 0.04, kTol);
    ASSERT_EQ(ev.blocked.size(), 1u);
    EXPECT_NEAR(ev.blocked[0].lo, -0.02, kTol);
    EXPECT_NEAR(ev.blocked[0].hi, 0.02, kTol);
  }
  // The strip misses the part: no grasp.
  EXPECT_TRUE(oracle.Evaluate(0.0, 0.046).candidates.empty());
  // theta = pi/2: the jaws close across the width.
  const PoseEvaluation side = oracle.Evaluate(M_PI / 2, 0.0);
  ASSERT_EQ(side.candidates.size(), 1u);
  EXPECT_NEAR(side.candidates[0].w, 0.06, kTol);
}

TEST(ApertureOracleTest, TiltedRectangleMatchesTheClosedForm) {
  // Jaws tilted by phi on a rectangle of height H: the lowest point in the strip is where
  // the strip edge cuts the bottom edge, so w = H / cos(phi) + L tan(phi).
  const double h = 0.04, length = 0.03;
  const ApertureOracle oracle(Rectangle(0.06, h), MakeGrasper(length, 0.01, 0.12));
  for (const double phi : {0.05, 0.2, -0.3}) {
    const PoseEvaluation ev = oracle.Evaluate(phi, 0.0);
    ASSERT_EQ(ev.candidates.size(), 1u);
    const double expected = h / std::cos(phi) + length * std::tan(std::abs(phi));
    EXPECT_NEAR(ev.candidates[0].w, expected, kTol) << phi;
    EXPECT_NEAR(ev.candidates[0].t1, -0.5 * expected, kTol);
  }
  // Finger swap: (theta + pi, -delta) is the same grasp with (t1, t2) -> (-t2, -t1).
  const PoseEvaluation a = oracle.Evaluate(0.2, 0.004);
  const PoseEvaluation b = oracle.Evaluate(0.2 + M_PI, -0.004);
  ASSERT_EQ(a.candidates.size(), 1u);
  ASSERT_EQ(b.candidates.size(), 1u);
  EXPECT_NEAR(a.candidates[0].t1, -b.candidates[0].t2, kTol);
  EXPECT_NEAR(a.candidates[0].t2, -b.candidates[0].t1, kTol);
}

TEST(ApertureOracleTest, RectangleMinimaAreFlatValleys) {
  const Silhouette rectangle = Rectangle(0.06, 0.04);
  const ApertureOracle oracle(rectangle, MakeGrasper(0.03, 0.01, 0.12));
  // Jaws flush on the long sides: a minimum, flat in delta.
  const LocalMinimumCheck flush = oracle.CheckLocalMinimum(0.0, 0.005, -0.02, 0.02);
  EXPECT_TRUE(flush.candidate_found);
  EXPECT_TRUE(flush.is_local_minimum) << flush.Describe();
  EXPECT_NEAR(flush.worst_w, 0.04, 1e-12);  // flat: some neighbour has the same w
  // Flush on the short sides (0.04 >= L): also a minimum.
  const LocalMinimumCheck across = oracle.CheckLocalMinimum(M_PI / 2, 0.0, -0.03, 0.03);
  EXPECT_TRUE(across.is_local_minimum) << across.Describe();
  // Tilted: not a minimum.
  const double w = 0.04 / std::cos(0.2) + 0.03 * std::tan(0.2);
  const LocalMinimumCheck tilted = oracle.CheckLocalMinimum(0.2, 0.0, -w / 2, w / 2);
  EXPECT_TRUE(tilted.candidate_found);
  EXPECT_FALSE(tilted.is_local_minimum) << tilted.Describe();
  // Wrong heights: no candidate.
  EXPECT_FALSE(oracle.CheckLocalMinimum(0.0, 0.0, -0.02, 0.021).candidate_found);
  // On the grid every minimum of a rectangle is flat: none is strict.
  Silhouette turned = rectangle;  // turned and moved off the origin
  for (Vec2& p : turned.contours[0].points) {
    p = Vec2(0.01, -0.02) + p.x() * Direction(0.37) + p.y() * LeftNormal(0.37);
  }
  for (const Silhouette* s : {&rectangle, static_cast<const Silhouette*>(&turned)}) {
    const GridResult grid = ApertureOracle(*s, MakeGrasper(0.03, 0.01, 0.12)).GridMinima({});
    EXPECT_TRUE(grid.strict_minima.empty()) << grid.strict_minima.size();
  }
}

// Rectangle [-0.04, 0.05] x [-0.02, 0.02] with a V notch in its top edge: half width
// a = 0.02, depth d = 0.01, apex at (0, 0.01). A jaw of length L = 0.03 < 2a bridges the
// notch resting on both of its edges at |x - delta| = L/2: at delta = 0,
// t2 = 0.02 - d + d (L/2) / a = 0.0175 and w = 0.0375; off-centre the higher end holds it,
// t2 = 0.01 + d (|delta| + L/2) / a: a strict minimum (tunnel).
Silhouette Notched() {
  return ClosedPolygon({{-0.04, -0.02},
                        {0.05, -0.02},
                        {0.05, 0.02},
                        {0.02, 0.02},
                        {0.0, 0.01},
                        {-0.02, 0.02},
                        {-0.04, 0.02}});
}

TEST(ApertureOracleTest, NotchGivesAStrictMinimumWhereTheBridgeIsSymmetric) {
  const ApertureOracle oracle(Notched(), MakeGrasper(0.03, 0.01, 0.12));
  for (const double delta : {0.0, 0.002, -0.003}) {
    const PoseEvaluation ev = oracle.Evaluate(0.0, delta);
    ASSERT_EQ(ev.candidates.size(), 1u);
    EXPECT_NEAR(ev.candidates[0].t1, -0.02, kTol);
    EXPECT_NEAR(ev.candidates[0].t2, 0.01 + 0.01 * (std::abs(delta) + 0.015) / 0.02, kTol);
  }
  // A jaw longer than the notch rests on the shoulders: w = 0.04.
  const ApertureOracle wide(Notched(), MakeGrasper(0.05, 0.01, 0.12));
  EXPECT_NEAR(wide.Evaluate(0.0, 0.0).candidates.at(0).w, 0.04, kTol);

  const LocalMinimumCheck at = oracle.CheckLocalMinimum(0.0, 0.0, -0.02, 0.0175);
  EXPECT_TRUE(at.is_local_minimum) << at.Describe();
  EXPECT_GT(at.worst_w, 0.0375);  // strict: every neighbour is higher
  const LocalMinimumCheck off = oracle.CheckLocalMinimum(0.0, 0.002, -0.02, 0.0185);
  EXPECT_FALSE(off.is_local_minimum) << off.Describe();

  // The grid finds it, within a grid step, and nothing else is strict below w = 0.045.
  const GridResult grid = oracle.GridMinima({});
  int near = 0;
  for (const GridMinimum& m : grid.strict_minima) {
    const double dtheta = std::min(m.theta, M_PI - m.theta);
    if (dtheta <= 2 * grid.theta_step && std::abs(m.center.x()) <= 2 * grid.delta_step + 1e-3) {
      ++near;
      EXPECT_NEAR(m.w, 0.0375, 0.04 * grid.theta_step + 0.5 * grid.delta_step);
    }
  }
  EXPECT_EQ(near, 1);

  // Refining a grid minimum lands on the symmetric bridge; the contacts are S and C.
  for (const GridMinimum& m : grid.strict_minima) {
    if (std::abs(m.center.x()) > 0.005 || std::min(m.theta, M_PI - m.theta) > 0.05) continue;
    const GridMinimum r = oracle.Refine(m, grid.theta_step, grid.delta_step);
    EXPECT_NEAR(r.w, 0.0375, 1e-9);
    EXPECT_NEAR(r.center.x(), 0.0, 1e-6);
    EXPECT_NEAR(std::sin(r.theta), 0.0, 1e-6);
    const bool upright = std::cos(r.theta) > 0;  // else the fingers are swapped
    const ContactKind bottom =
        oracle.ClassifyContact(r.theta, r.delta, 1, upright ? r.t1 : r.t2, 1e-8);
    const ContactKind top =
        oracle.ClassifyContact(r.theta, r.delta, 2, upright ? r.t2 : r.t1, 1e-8);
    EXPECT_EQ(bottom, ContactKind::kFlush) << ContactKindName(bottom);
    EXPECT_EQ(top, ContactKind::kBridge) << ContactKindName(top);
  }
  // A vertex contact: the apex of the notch seen from below by a jaw inside it is not
  // reachable, but a square's corner is: at theta = pi/4 the jaw touches one vertex.
  const ApertureOracle square(Rectangle(0.04, 0.04), MakeGrasper(0.03, 0.01, 0.12));
  const Candidate corner = square.Evaluate(M_PI / 4, 0.0).candidates.at(0);
  EXPECT_NEAR(corner.w, 0.04 * std::sqrt(2.0), kTol);
  EXPECT_EQ(square.ClassifyContact(M_PI / 4, 0.0, 1, corner.t1, 1e-9), ContactKind::kVertex);
}

TEST(ApertureOracleTest, TriangleMinimumNeedsTheVertexOverTheEdge) {
  // Base (0,0)-(0.02,0) shorter than the jaw (L = 0.03), apex at (0.02 + eps, 0.04). Jaw
  // flush on the base, the other on the apex: w = 0.04 for every delta that keeps both in
  // the strip. Tilting by dtheta about the centre changes w by about
  // (l/2)|dtheta| - (x_apex - x_mid) dtheta: a minimum only when the apex projects inside
  // the base (eps < 0); eps = +-1e-5 m differs from the tipping point by a slope of 1e-5
  // m/rad, which the check must resolve.
  for (const double eps : {-1e-5, 1e-5}) {
    const ApertureOracle oracle(ClosedPolygon({{0, 0}, {0.02, 0}, {0.02 + eps, 0.04}}),
                                MakeGrasper(0.03, 0.01, 0.12));
    const PoseEvaluation ev = oracle.Evaluate(0.0, 0.01);
    ASSERT_EQ(ev.candidates.size(), 1u);
    EXPECT_NEAR(ev.candidates[0].w, 0.04, kTol);
    const LocalMinimumCheck check = oracle.CheckLocalMinimum(0.0, 0.01, 0.0, 0.04);
    EXPECT_EQ(check.is_local_minimum, eps < 0) << eps << ": " << check.Describe();
    // Inside by 1e-5: a genuine but narrow minimum (second order wins beyond ~1e-3 rad).
    if (eps < 0) {
      EXPECT_LT(check.basin_radius, 1e-3);
    }
  }
}

TEST(ApertureOracleTest, RingWallIsGraspedWithOneFingerInTheHole) {
  const double a = 0.04, b = 0.02;
  const ApertureOracle oracle(Ring(a, b), MakeGrasper(0.03, 0.01, 0.12));
  const PoseEvaluation ev = oracle.Evaluate(0.0, 0.0);
  ASSERT_EQ(ev.blocked.size(), 2u);
  EXPECT_NEAR(ev.blocked[0].lo, -a, kTol);
  EXPECT_NEAR(ev.blocked[0].hi, -b, kTol);
  EXPECT_NEAR(ev.blocked[1].lo, b, kTol);
  EXPECT_NEAR(ev.blocked[1].hi, a, kTol);
  ASSERT_EQ(ev.free_gaps.size(), 3u);  // below, the hole, above
  ASSERT_EQ(ev.candidates.size(), 3u);
  // Finger 2 in the hole on the lower wall, across the whole ring, finger 1 in the hole.
  EXPECT_NEAR(ev.candidates[0].t1, -a, kTol);
  EXPECT_NEAR(ev.candidates[0].t2, -b, kTol);
  EXPECT_EQ(ev.candidates[0].gap2, 1);
  EXPECT_NEAR(ev.candidates[1].w, 2 * a, kTol);
  EXPECT_NEAR(ev.candidates[2].t1, b, kTol);
  EXPECT_NEAR(ev.candidates[2].t2, a, kTol);
  const LocalMinimumCheck wall = oracle.CheckLocalMinimum(0.0, 0.0, -a, -b);
  EXPECT_TRUE(wall.is_local_minimum) << wall.Describe();
  EXPECT_NEAR(wall.w, a - b, kTol);

  // A finger thicker than the hole cannot enter it; a jaw longer than the hole hits its
  // side walls at every height inside it: both leave only the grasp across the ring.
  for (const Grasper& g : {MakeGrasper(0.03, 0.045, 0.12), MakeGrasper(0.045, 0.01, 0.12)}) {
    const PoseEvaluation only = ApertureOracle(Ring(a, b), g).Evaluate(0.0, 0.0);
    ASSERT_EQ(only.candidates.size(), 1u);
    EXPECT_NEAR(only.candidates[0].w, 2 * a, kTol);
  }
  // Opening smaller than the ring: only the wall grasps are admissible.
  EXPECT_EQ(ApertureOracle(Ring(a, b), MakeGrasper(0.03, 0.01, 0.05))
                .AdmissibleCandidates(0.0, 0.0)
                .size(),
            2u);
}

TEST(ApertureOracleTest, EvaluationIgnoresOrientationAndFollowsFingerSwap) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const Silhouette s = MakeRandomPolygon(PolygonFamily::kWithHoles, seed);
    Silhouette reversed = s;
    for (Contour& c : reversed.contours) std::reverse(c.points.begin(), c.points.end());
    const Grasper g = MakeGrasper(0.03, 0.005, 0.12);
    const ApertureOracle oracle(s, g), other(reversed, g);
    Rng rng(seed);
    for (int k = 0; k < 20; ++k) {
      const double theta = rng.Uniform(0, 2 * M_PI);
      const double delta = oracle.Centre().dot(Direction(theta)) + rng.Uniform(-0.03, 0.03);
      const PoseEvaluation x = oracle.Evaluate(theta, delta);
      const PoseEvaluation y = other.Evaluate(theta, delta);
      const PoseEvaluation z = oracle.Evaluate(theta + M_PI, -delta);
      ASSERT_EQ(x.candidates.size(), y.candidates.size());
      ASSERT_EQ(x.candidates.size(), z.candidates.size());
      const size_t n = x.candidates.size();
      for (size_t i = 0; i < n; ++i) {
        EXPECT_NEAR(x.candidates[i].w, y.candidates[i].w, 1e-12);
        // Swapping reverses the gap order: sort both by (t1, t2) to compare.
        bool found = false;
        for (const Candidate& c : z.candidates) {
          found = found || (std::abs(c.t1 + x.candidates[i].t2) < 1e-12 &&
                            std::abs(c.t2 + x.candidates[i].t1) < 1e-12);
        }
        EXPECT_TRUE(found) << "seed " << seed << " theta " << theta;
      }
    }
  }
}

TEST(RandomPolygonsTest, GeneratorsAreSimpleNormalisedAndDeterministic) {
  for (const PolygonFamily family :
       {PolygonFamily::kConvex, PolygonFamily::kStar, PolygonFamily::kNotched,
        PolygonFamily::kWithHoles, PolygonFamily::kShortEdges}) {
    for (uint64_t seed = 0; seed < 200; ++seed) {
      const Silhouette s = MakeRandomPolygon(family, seed);
      ASSERT_FALSE(s.contours.empty());
      EXPECT_TRUE(IsSimpleSilhouette(s)) << PolygonFamilyName(family) << " " << seed;
      EXPECT_GT(ContourSignedArea(s.contours[0]), 0.0);
      for (size_t c = 1; c < s.contours.size(); ++c)
        EXPECT_LT(ContourSignedArea(s.contours[c]), 0.0);
      const Silhouette again = MakeRandomPolygon(family, seed);
      ASSERT_EQ(again.contours.size(), s.contours.size());
      EXPECT_EQ(again.contours[0].points, s.contours[0].points);
    }
  }
  // The simplicity check itself: a bow tie crosses, a hole touching the outer contour too.
  EXPECT_FALSE(IsSimpleSilhouette(ClosedPolygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}})));
  Silhouette touching = Rectangle(2, 2);
  touching.contours.push_back({{{-1, 0}, {0, 0.5}, {0, -0.5}}, true});
  EXPECT_FALSE(IsSimpleSilhouette(touching));
  EXPECT_TRUE(IsSimpleSilhouette(Ring(2, 1)));
}

}  // namespace
}  // namespace binpick::core::oracle
