// Over 500 lines: the planner's cases share this file's polygons, grasper and comparison helpers.
// Analytic planner: hand-checked cases (expected values derived by hand in the comments),
// friction widening, and FindGrasps == FindGraspsAllPairs on seeded random polygons.
#include "core/planner/grasp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/geometry/silhouette.h"
#include "core/planner/internal/primitives_geometry.h"
#include "tests/support/jagged_outlines.h"
#include "tests/support/test_polygons.h"

namespace binpick::core {
namespace {

using test_support::NormalizedPolygon;
using test_support::RandomStar;

Grasper Default(double L = 0.03) {
  Grasper g;
  g.finger_length = L;
  g.finger_thickness = 0.01;
  g.max_opening = 0.12;
  return g;
}

// The overhanging finger model: any positive overlap of a jaw with its edge.
Grasper Overhanging(Grasper g) {
  g.min_jaw_overlap = 0.0;
  return g;
}

int Count(const std::vector<Grasp>& grasps, GraspType type) {
  return static_cast<int>(std::count_if(grasps.begin(), grasps.end(),
                                        [type](const Grasp& g) { return g.type == type; }));
}

// The grasp of `type` whose aperture is closest to `aperture` (nullptr if none).
const Grasp* Find(const std::vector<Grasp>& grasps, GraspType type, double aperture,
                  double tol = 1e-9) {
  for (const auto& g : grasps) {
    if (g.type == type && std::abs(g.aperture - aperture) <= tol) return &g;
  }
  return nullptr;
}

std::string Describe(const std::vector<Grasp>& grasps) {
  std::string out;
  for (const auto& g : grasps) {
    out += std::string(GraspTypeName(g.type)) + " w=" + std::to_string(g.aperture) +
           " theta=" + std::to_string(g.theta) + " delta=[" + std::to_string(g.delta_range.lo) +
           "," + std::to_string(g.delta_range.hi) + "] p=" + std::to_string(g.primitives[0]) + "," +
           std::to_string(g.primitives[1]) + "\n";
  }
  return out;
}

TEST(GraspTest, RectangleHasExactlyTheTwoTrapezoids) {
  // 0.06 x 0.04, L = 0.03: bottom/top at theta = 0, aperture 0.04; the paper's rule puts
  // both jaws wholly on the edges: delta in [L/2, 0.06 - L/2] = [0.015, 0.045]. Right/left
  // at theta = pi/2, aperture 0.06, delta = y in [0.015, 0.025]. No vertex lies strictly
  // between the directions of its edges opposite an edge, so no triangle.
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}});
  const auto grasps = FindGrasps(s, Default());
  ASSERT_EQ(grasps.size(), 2u) << Describe(grasps);
  const Grasp* a = Find(grasps, GraspType::kTrapezoid, 0.04);
  ASSERT_NE(a, nullptr) << Describe(grasps);
  EXPECT_NEAR(a->delta_range.lo, 0.015, 1e-12);
  EXPECT_NEAR(a->delta_range.hi, 0.045, 1e-12);
  EXPECT_NEAR(std::abs(a->theta), 0.0, 1e-12);
  EXPECT_NEAR(a->theta_range.Width(), 0.0, 1e-15);
  EXPECT_NEAR(a->center.x(), 0.03, 1e-12);
  EXPECT_NEAR(a->center.y(), 0.02, 1e-12);
  const Grasp* b = Find(grasps, GraspType::kTrapezoid, 0.06);
  ASSERT_NE(b, nullptr) << Describe(grasps);
  EXPECT_NEAR(b->theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(b->delta_range.lo, 0.015, 1e-12);
  EXPECT_NEAR(b->delta_range.hi, 0.025, 1e-12);
  EXPECT_NEAR(b->center.x(), 0.03, 1e-12);
  EXPECT_NEAR(b->center.y(), 0.02, 1e-12);
  // Contacts: the parts of the two edges under the jaws at the representative pose.
  EXPECT_NEAR((a->contacts[0].b - a->contacts[0].a).norm(), 0.03, 1e-12);
  EXPECT_NEAR(a->contacts[0].a.y(), 0.0, 1e-12);
  EXPECT_NEAR(a->contacts[1].a.y(), 0.04, 1e-12);
}

// With min_jaw_overlap M the jaws may overhang the edges' ends down to an overlap of M:
// delta in [M - L/2, 0.06 + L/2 - M]; M >= L is the paper's rule.
TEST(GraspTest, AMinimumJawOverlapWidensTheRectanglesRanges) {
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}});
  for (const double m : {0.005, 0.02, 0.03, 0.1}) {
    Grasper g = Default();
    g.min_jaw_overlap = m;
    const auto grasps = FindGrasps(s, g);
    ASSERT_EQ(grasps.size(), 2u) << Describe(grasps);
    const Grasp* a = Find(grasps, GraspType::kTrapezoid, 0.04);
    ASSERT_NE(a, nullptr) << Describe(grasps);
    const double overlap = std::min(m, 0.03);
    EXPECT_NEAR(a->delta_range.lo, overlap - 0.015, 1e-12) << "M = " << m;
    EXPECT_NEAR(a->delta_range.hi, 0.075 - overlap, 1e-12) << "M = " << m;
    EXPECT_NEAR(a->center.x(), 0.03, 1e-12);
  }
}

TEST(GraspTest, RectangleOverhanging) {
  // The overhanging model (M = 0). 0.06 x 0.04, L = 0.03: bottom/top at theta = 0, aperture 0.04; w
  // is flat while both jaws overlap both edges: delta in (0 - L/2, 0.06 + L/2) = (-0.015, 0.075).
  // Right/left at theta = pi/2, aperture 0.06, delta = y in (-0.015, 0.055). No vertex lies
  // strictly between the directions of its edges opposite an edge, so no triangle.
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}});
  const auto grasps = FindGrasps(s, Overhanging(Default()));
  ASSERT_EQ(grasps.size(), 2u) << Describe(grasps);
  const Grasp* a = Find(grasps, GraspType::kTrapezoid, 0.04);
  ASSERT_NE(a, nullptr) << Describe(grasps);
  EXPECT_NEAR(a->delta_range.lo, -0.015, 1e-9);
  EXPECT_NEAR(a->delta_range.hi, 0.075, 1e-9);
  EXPECT_NEAR(std::abs(a->theta), 0.0, 1e-12);
  EXPECT_NEAR(a->theta_range.Width(), 0.0, 1e-15);
  EXPECT_NEAR(a->center.x(), 0.03, 1e-12);
  EXPECT_NEAR(a->center.y(), 0.02, 1e-12);
  const Grasp* b = Find(grasps, GraspType::kTrapezoid, 0.06);
  ASSERT_NE(b, nullptr) << Describe(grasps);
  EXPECT_NEAR(b->theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(b->delta_range.lo, -0.015, 1e-9);
  EXPECT_NEAR(b->delta_range.hi, 0.055, 1e-9);
  EXPECT_NEAR(b->center.x(), 0.03, 1e-12);
  EXPECT_NEAR(b->center.y(), 0.02, 1e-12);
  // Contacts: the parts of the two edges under the jaws at the representative pose.
  EXPECT_NEAR((a->contacts[0].b - a->contacts[0].a).norm(), 0.03, 1e-12);
  EXPECT_NEAR(a->contacts[0].a.y(), 0.0, 1e-12);
  EXPECT_NEAR(a->contacts[1].a.y(), 0.04, 1e-12);
}

TEST(GraspTest, RectangleRespectsMaxOpening) {
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}});
  Grasper g = Default();
  g.max_opening = 0.05;
  const auto grasps = FindGrasps(s, g);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_NEAR(grasps[0].aperture, 0.04, 1e-12);
}

TEST(GraspTest, RotatedRectangleStillPairsItsEdges) {
  // The same rectangle turned by 0.3 rad about (0.1, 0.2): atan2 rounding must not break
  // the antiparallel test.
  std::vector<Vec2> pts{{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}};
  const double c = std::cos(0.3), sn = std::sin(0.3);
  for (auto& p : pts) p = Vec2(0.1 + c * p.x() - sn * p.y(), 0.2 + sn * p.x() + c * p.y());
  const auto grasps = FindGrasps(NormalizedPolygon(pts), Default());
  ASSERT_EQ(grasps.size(), 2u) << Describe(grasps);
  EXPECT_NE(Find(grasps, GraspType::kTrapezoid, 0.04, 1e-12), nullptr);
  EXPECT_NE(Find(grasps, GraspType::kTrapezoid, 0.06, 1e-12), nullptr);
}

TEST(GraspTest, EquilateralTriangleHasThreeTriangleGrasps) {
  // Side 0.06 >= L: each edge against the opposite apex (the apex's edge directions are
  // 120 degrees apart, containing the edge's reverse direction), aperture = height
  // 0.06 sqrt(3)/2. The apex projects onto the edge's middle: delta over the edge's full
  // contact range [0.015, 0.045] (in the edge's frame).
  const double s3 = std::sqrt(3.0);
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.03, 0.03 * s3}});
  const auto grasps = FindGrasps(s, Default());
  ASSERT_EQ(grasps.size(), 3u) << Describe(grasps);
  EXPECT_EQ(Count(grasps, GraspType::kTriangle), 3);
  for (const auto& g : grasps) {
    EXPECT_NEAR(g.aperture, 0.03 * s3, 1e-12);
    EXPECT_NEAR(g.delta_range.Width(), 0.03, 1e-9);
    // The centre lies on the median from the apex at half the height.
    const Vec2 centroid(0.03, 0.01 * s3);
    EXPECT_NEAR((g.center - centroid).norm(), 0.03 * s3 / 2 - 0.01 * s3, 1e-9);
  }
  const Grasp* bottom = nullptr;
  for (const auto& g : grasps) {
    if (std::abs(g.theta) < 1e-12) bottom = &g;
  }
  ASSERT_NE(bottom, nullptr);
  EXPECT_NEAR(bottom->delta_range.lo, 0.015, 1e-9);
  EXPECT_NEAR(bottom->delta_range.hi, 0.045, 1e-9);
  EXPECT_NEAR(bottom->contacts[1].a.x(), 0.03, 1e-12);
  EXPECT_NEAR(bottom->contacts[1].a.y(), 0.03 * s3, 1e-12);
}

TEST(GraspTest, LBracket) {
  // Arms 0.02 thick, 0.08 long, L = 0.03. Trapezoids (w flat while both jaws lie on their
  // edges, the paper's rule, trimmed where a finger body would enter the part):
  //  bottom / inner horizontal (x in [0.02, 0.08]): w 0.02, delta in [0.035, 0.065];
  //  inner vertical / left: w 0.02, delta = y in [0.035, 0.065] likewise.
  // Across the arms' ends (w 0.08) the 2 cm ends must lie under the 3 cm jaw (delta in
  // [0.005, 0.015]) and the jaw on the long edge (delta >= 0.015): a single delta, no
  // tolerance, no grasp. The inner corner is a C, but no edge is in its open orientation
  // window: no tunnel.
  const auto s =
      NormalizedPolygon({{0, 0}, {0.08, 0}, {0.08, 0.02}, {0.02, 0.02}, {0.02, 0.08}, {0, 0.08}});
  const auto grasps = FindGrasps(s, Default());
  ASSERT_EQ(grasps.size(), 2u) << Describe(grasps);
  for (const auto& g : grasps) {
    EXPECT_EQ(g.type, GraspType::kTrapezoid);
    EXPECT_NEAR(g.aperture, 0.02, 1e-12);
    EXPECT_NEAR(g.delta_range.lo, 0.035, 1e-9) << Describe(grasps);
    EXPECT_NEAR(g.delta_range.hi, 0.065, 1e-9);
  }
}

TEST(GraspTest, LBracketOverhanging) {
  // The overhanging model (M = 0). Arms 0.02 thick, 0.08 long. Trapezoids (w flat while both jaws
  // overlap the common part of the two edges' projections, trimmed where a finger body would enter
  // the part):
  //  bottom / inner horizontal: w 0.02, common part x in [0.02, 0.08], so delta in
  //    (0.005, 0.095), trimmed to [0.035, 0.095) by the vertical arm (finger 2's body lies
  //    above the inner edge and must stay right of x = 0.02);
  //  inner vertical / left: w 0.02, delta = y in [0.035, 0.095) likewise;
  //  bottom / top of the vertical arm (x in [0, 0.02]): w 0.08, delta in (-0.015, 0.035);
  //  right end (y in [0, 0.02]) / left: w 0.08, delta in (-0.015, 0.035).
  // The inner corner is a C, but no edge is in its open orientation window: no tunnel.
  const auto s =
      NormalizedPolygon({{0, 0}, {0.08, 0}, {0.08, 0.02}, {0.02, 0.02}, {0.02, 0.08}, {0, 0.08}});
  const auto grasps = FindGrasps(s, Overhanging(Default()));
  ASSERT_EQ(grasps.size(), 4u) << Describe(grasps);
  EXPECT_EQ(Count(grasps, GraspType::kTrapezoid), 4);
  int thin = 0, wide = 0;
  for (const auto& g : grasps) {
    if (std::abs(g.aperture - 0.02) < 1e-12) {
      ++thin;
      EXPECT_NEAR(g.delta_range.lo, 0.035, 1e-9) << Describe(grasps);
      EXPECT_NEAR(g.delta_range.hi, 0.095, 1e-9);
    } else if (std::abs(g.aperture - 0.08) < 1e-12) {
      ++wide;
      EXPECT_NEAR(g.delta_range.lo, -0.015, 1e-9) << Describe(grasps);
      EXPECT_NEAR(g.delta_range.hi, 0.035, 1e-9);
    }
  }
  EXPECT_EQ(thin, 2);
  EXPECT_EQ(wide, 2);
}

// The U of examples/silhouettes/u_channel.json.
Silhouette UChannel() {
  return NormalizedPolygon({{0, 0},
                            {0.1, 0},
                            {0.1, 0.06},
                            {0.07, 0.06},
                            {0.07, 0.02},
                            {0.03, 0.02},
                            {0.03, 0.06},
                            {0, 0.06}});
}

TEST(GraspTest, UChannelBridgesItsSlotWhenTheFingerIsLonger) {
  // Slot 0.04 wide between arms 0.03 wide, 0.04 deep, base 0.02 thick.
  const auto s = UChannel();
  {
    // L = 0.03 < slot: no bridge; a finger fits in the slot (width 0.04 > 0.01). The
    // paper's rule: the slot floor with the bottom (w 0.02, delta in [0.045, 0.055]: the
    // jaw on the floor); each slot wall (y in [0.02, 0.06]) with the outer wall behind it:
    // w 0.03, delta = y in [0.035, 0.045]; the two outer walls (l = 0.06): w 0.1, delta in
    // [0.015, 0.045], l - L = 3 cm wide. The arm tops are exactly L long: the jaw fits
    // them at one delta only, no tolerance, no grasp. Four in all.
    const auto grasps = FindGrasps(s, Default(0.03));
    ASSERT_EQ(grasps.size(), 4u) << Describe(grasps);
    const Grasp* floor = Find(grasps, GraspType::kTrapezoid, 0.02);
    ASSERT_NE(floor, nullptr) << Describe(grasps);
    EXPECT_NEAR(floor->delta_range.lo, 0.045, 1e-9);
    EXPECT_NEAR(floor->delta_range.hi, 0.055, 1e-9);
    int walls = 0;
    for (const auto& g : grasps) {
      if (std::abs(g.aperture - 0.03) < 1e-12) {
        ++walls;
        EXPECT_NEAR(g.delta_range.lo, 0.035, 1e-9);
        EXPECT_NEAR(g.delta_range.hi, 0.045, 1e-9);
      }
    }
    EXPECT_EQ(walls, 2);
    const Grasp* across = Find(grasps, GraspType::kTrapezoid, 0.1);
    ASSERT_NE(across, nullptr) << Describe(grasps);
    EXPECT_NEAR(across->delta_range.Width(), 0.03, 1e-12);
    EXPECT_NEAR(std::abs(across->delta), 0.03, 1e-12);  // y = 0.03, whichever finger first
  }
  {
    // L = 0.05 > slot: the jaw bridges the slot resting on the corners (0.07, 0.06) and
    // (0.03, 0.06): a trapezoid with the bottom, w 0.06. A bridge touches only while the
    // jaw covers both corners (x in [0.03, 0.07]): delta in [0.07 - 0.025, 0.03 + 0.025] =
    // [0.045, 0.055]. The slot floor is out of reach (the jaw is longer than the slot).
    const auto grasps = FindGrasps(s, Default(0.05));
    bool bridge = false;
    for (const auto& g : grasps) {
      EXPECT_GT(g.aperture, 0.0201) << Describe(grasps);
      if (g.type == GraspType::kTrapezoid && std::abs(g.aperture - 0.06) < 1e-12 &&
          std::abs(g.delta_range.lo - 0.045) < 1e-9 && std::abs(g.delta_range.hi - 0.055) < 1e-9) {
        bridge = true;
        EXPECT_NEAR(g.contacts[1].a.y(), 0.06, 1e-12);
        EXPECT_NEAR(std::abs(g.contacts[1].b.x() - g.contacts[1].a.x()), 0.04, 1e-12);
      }
    }
    EXPECT_TRUE(bridge) << Describe(grasps);
    const auto primitives = SegmentPrimitives(s, Default(0.05));
    EXPECT_EQ(std::count_if(primitives.begin(), primitives.end(),
                            [](const Primitive& p) { return p.bridge; }),
              1);
  }
}

TEST(GraspTest, UChannelOverhanging) {
  // The overhanging model (M = 0) on the same U.
  const auto s = UChannel();
  {
    // L = 0.03 < slot: no bridge; a finger fits in the slot (width 0.04 > 0.01): the slot
    // floor with the bottom (w 0.02, delta in [0.045, 0.055]: the jaw inside the floor);
    // each arm top (x in [0, 0.03] and [0.07, 0.1]) with the bottom: w 0.06, delta in
    // (-0.015, 0.045) and (0.055, 0.115); each slot wall (y in [0.02, 0.06]) with the outer
    // wall behind it: w 0.03, delta = y in (0.005, 0.075) trimmed to [0.035, 0.075) by the
    // slot floor under the finger body; the two outer walls: w 0.1. Six in all.
    const auto grasps = FindGrasps(s, Overhanging(Default(0.03)));
    ASSERT_EQ(grasps.size(), 6u) << Describe(grasps);
    const Grasp* floor = Find(grasps, GraspType::kTrapezoid, 0.02);
    ASSERT_NE(floor, nullptr) << Describe(grasps);
    EXPECT_NEAR(floor->delta_range.lo, 0.045, 1e-9);
    EXPECT_NEAR(floor->delta_range.hi, 0.055, 1e-9);
    std::vector<double> tops;
    int walls = 0;
    for (const auto& g : grasps) {
      if (std::abs(g.aperture - 0.06) < 1e-12) tops.push_back(g.delta);
      if (std::abs(g.aperture - 0.03) < 1e-12) {
        ++walls;
        EXPECT_NEAR(g.delta_range.lo, 0.035, 1e-9);
        EXPECT_NEAR(g.delta_range.hi, 0.075, 1e-9);
      }
    }
    std::sort(tops.begin(), tops.end());
    ASSERT_EQ(tops.size(), 2u) << Describe(grasps);
    EXPECT_NEAR(tops[0], 0.015, 1e-9);
    EXPECT_NEAR(tops[1], 0.085, 1e-9);
    EXPECT_EQ(walls, 2);
    const Grasp* across = Find(grasps, GraspType::kTrapezoid, 0.1);
    ASSERT_NE(across, nullptr) << Describe(grasps);
    EXPECT_NEAR(across->delta_range.Width(), 0.09, 1e-9);  // l + L: down to a corner
  }
}

TEST(GraspTest, RingGraspsItsWallsFromInsideTheHole) {
  // Outer square 0.1, square hole 0.04 (walls 0.03): two outer trapezoids (w 0.1) and four
  // wall trapezoids (w 0.03) with one finger inside the hole; the hole's jaw must stay
  // within its 0.04 edge: delta in [0.045, 0.055].
  Silhouette ring;
  ring.contours.push_back({{{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}}, true});
  ring.contours.push_back({{{0.03, 0.03}, {0.07, 0.03}, {0.07, 0.07}, {0.03, 0.07}}, true});
  const auto s = NormalizeSilhouette(ring);
  const auto grasps = FindGrasps(s, Default());
  ASSERT_EQ(grasps.size(), 6u) << Describe(grasps);
  int walls = 0, outer = 0;
  for (const auto& g : grasps) {
    EXPECT_EQ(g.type, GraspType::kTrapezoid);
    if (std::abs(g.aperture - 0.03) < 1e-12) {
      ++walls;
      EXPECT_NEAR(g.delta_range.Width(), 0.01, 1e-9) << Describe(grasps);
    }
    if (std::abs(g.aperture - 0.1) < 1e-12) ++outer;
  }
  EXPECT_EQ(walls, 4);
  EXPECT_EQ(outer, 2);
  // A hole too small for a finger body (0.008 < thickness 0.01): no wall grasp.
  Silhouette tight;
  tight.contours.push_back({{{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}}, true});
  tight.contours.push_back(
      {{{0.046, 0.046}, {0.054, 0.046}, {0.054, 0.054}, {0.046, 0.054}}, true});
  for (const auto& g : FindGrasps(NormalizeSilhouette(tight), Default())) {
    EXPECT_NEAR(g.aperture, 0.1, 1e-12);
  }
}

TEST(GraspTest, TunnelAcrossAVNotch) {
  // Pentagon with a V notch on top: apex (0.03, 0.03), legs rising at slope 2/3 to
  // (0, 0.05) and (0.06, 0.05). A jaw of L = 0.03 from above rests on both legs 0.015 to
  // each side of the apex, at height 0.03 + 0.015 * 2/3 = 0.04: aperture 0.04 against the
  // bottom edge, delta* = 0.03 (symmetric). Capture: the jaw inside the mouth [0, 0.06]:
  // +-0.015.
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.05}, {0.03, 0.03}, {0, 0.05}});
  const auto grasps = FindGrasps(s, Default());
  const Grasp* t = Find(grasps, GraspType::kTunnel, 0.04);
  ASSERT_NE(t, nullptr) << Describe(grasps);
  EXPECT_EQ(Count(grasps, GraspType::kTunnel), 1);
  EXPECT_NEAR(t->theta, 0.0, 1e-12);
  EXPECT_NEAR(t->delta, 0.03, 1e-12);
  EXPECT_NEAR(t->delta_range.lo, 0.015, 1e-9);
  EXPECT_NEAR(t->delta_range.hi, 0.045, 1e-9);
  EXPECT_NEAR(t->contacts[1].a.y(), 0.04, 1e-12);
  EXPECT_NEAR(std::abs(t->contacts[1].a.x() - t->contacts[1].b.x()), 0.03, 1e-12);
  EXPECT_NEAR(t->center.x(), 0.03, 1e-12);
  EXPECT_NEAR(t->center.y(), 0.02, 1e-12);
}

TEST(GraspTest, ButterflyBetweenTwoVNotches) {
  // A bow tie: V notches top and bottom (apexes (0.03, 0.03) and (0.03, 0.02)), legs of
  // slope 2/3. Each jaw rests 0.01 beyond its apex: w = 0.05 - 2 * 0.01 + ... computed:
  // top bridge at y = 0.04, bottom bridge at y = 0.01: w = 0.03 at theta = 0, delta 0.03.
  const auto s =
      NormalizedPolygon({{0, 0}, {0.03, 0.02}, {0.06, 0}, {0.06, 0.05}, {0.03, 0.03}, {0, 0.05}});
  const auto grasps = FindGrasps(s, Default());
  const Grasp* b = Find(grasps, GraspType::kButterfly, 0.03, 1e-9);
  ASSERT_NE(b, nullptr) << Describe(grasps);
  EXPECT_NEAR(
      std::abs(WrapAngle(b->theta - 0.0)) < 1e-6 || std::abs(WrapAngle(b->theta - M_PI)) < 1e-6
          ? 0.0
          : 1.0,
      0.0, 0.5);
  EXPECT_NEAR(b->center.x(), 0.03, 1e-9);
  EXPECT_NEAR(b->center.y(), 0.025, 1e-9);
  // Turned by h, both jaws still bridge their notches until they are parallel to a leg
  // (slope 2/3; the legs, 3.6 cm, are longer than the jaw's reach along them): Delta theta
  // = 2 atan(2/3), less the planner's 1e-7 rad margin at each end.
  EXPECT_NEAR(b->theta_range.Width(), 2.0 * std::atan(2.0 / 3.0), 3e-7) << Describe(grasps);
}

}  // namespace
}  // namespace binpick::core

namespace binpick::core {
namespace {

bool SameGrasps(const std::vector<Grasp>& a, const std::vector<Grasp>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].type != b[i].type || a[i].primitives != b[i].primitives) return false;
    if (a[i].theta != b[i].theta || a[i].aperture != b[i].aperture) return false;
    if (a[i].delta_range.lo != b[i].delta_range.lo) return false;
    if (a[i].delta_range.hi != b[i].delta_range.hi) return false;
  }
  return true;
}

TEST(GraspTest, SortedPairingEqualsAllPairsOnRandomPolygons) {
  int total = 0;
  int with_tunnel_or_butterfly = 0;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    const int n = 5 + static_cast<int>(seed % 40);
    const Silhouette s = RandomStar(seed, n, 0.05, seed % 3 == 0 ? 0.6 : 0.3, seed % 4 == 0);
    Grasper g = Default();
    g.friction = seed % 5 == 0 ? 0.2 : 0.0;
    const auto fast = FindGrasps(s, g);
    const auto slow = FindGraspsAllPairs(s, g);
    ASSERT_TRUE(SameGrasps(fast, slow)) << "seed " << seed << "\n"
                                        << Describe(fast) << "--\n"
                                        << Describe(slow);
    total += static_cast<int>(fast.size());
    with_tunnel_or_butterfly +=
        Count(fast, GraspType::kTunnel) + Count(fast, GraspType::kButterfly);
    for (const auto& grasp : fast) {
      EXPECT_GT(grasp.aperture, 0.0);
      EXPECT_LE(grasp.aperture, g.max_opening);
      EXPECT_NEAR(grasp.theta_range.Mid(), grasp.theta, 1e-12);
      EXPECT_NEAR(grasp.delta_range.Mid(), grasp.delta, 1e-12);
    }
  }
  // The sample exercises every pairing, not just trapezoids.
  EXPECT_GT(total, 300);
  EXPECT_GT(with_tunnel_or_butterfly, 10);
}

// Larger jagged outlines, the planner benchmark's own (tests/support/jagged_outlines.h): the
// spatial buckets, the orientation join (ends-within-legs sets for C) and the position
// filters of FindGrasps must keep every grasp FindGraspsAllPairs finds.
using test_support::GearRim;
using test_support::StarRing;

TEST(GraspTest, SortedPairingEqualsAllPairsOnLargeJaggedOutlines) {
  const std::vector<std::pair<std::string, Silhouette>> shapes = {
      {"star ring", StarRing(400, 100, 7)},
      {"gear rim", GearRim(80, 80)},
      {"random star", RandomStar(11, 300, 0.1, 0.5, false)},
      {"random star with hole", RandomStar(12, 200, 0.08, 0.3, true)},
      {"spiky star", test_support::SpikyStar(600, 0.05, 0.1, 3)}};
  int total = 0, tunnels = 0, butterflies = 0;
  for (const auto& [name, s] : shapes) {
    for (const double L : {0.03, 0.012}) {
      for (const double mu : {0.0, 0.3}) {
        Grasper g = Default(L);
        g.friction = mu;
        const auto fast = FindGrasps(s, g);
        const auto slow = FindGraspsAllPairs(s, g);
        ASSERT_TRUE(SameGrasps(fast, slow)) << name << " L " << L << " mu " << mu << "\n"
                                            << Describe(fast) << "--\n"
                                            << Describe(slow);
        total += static_cast<int>(fast.size());
        tunnels += Count(fast, GraspType::kTunnel);
        butterflies += Count(fast, GraspType::kButterfly);
      }
    }
  }
  EXPECT_GT(total, 1000);
  EXPECT_GT(tunnels, 100);
  EXPECT_GT(butterflies, 20);
}

// Butterfly f(t) = finger 1's bridge centre at u(t) + finger 2's at -u(t) (frame t), in long
// double from the legs as stored (an independent evaluation of the geometry, not the
// planner's code).
long double BridgeCenterLong(const planner::PrimitiveGeometry& g, long double c, long double s,
                             long double L) {
  const long double b1x = g.unit1.x(), b1y = g.unit1.y(), b2x = g.unit2.x(), b2y = g.unit2.y();
  const long double wx = (g.leg2.a.x() - static_cast<long double>(g.leg1.a.x())) - L * c;
  const long double wy = (g.leg2.a.y() - static_cast<long double>(g.leg1.a.y())) - L * s;
  const long double x = b1x * b2y - b1y * b2x;
  const long double tau1 = (wx * b2y - wy * b2x) / x, tau2 = (wx * b1y - wy * b1x) / x;
  const long double e1 = (g.leg1.a.x() + tau1 * b1x) * c + (g.leg1.a.y() + tau1 * b1y) * s;
  const long double e2 = (g.leg2.a.x() + tau2 * b2x) * c + (g.leg2.a.y() + tau2 * b2y) * s;
  return 0.5L * (e1 + e2);
}

TEST(GraspTest, ButterflyOrientationsAreRootsToTheRounding) {
  // Each butterfly's theta is a root of f (the two bridge centres at one delta): f changes
  // sign within 1e-13 rad of it, f evaluated in long double (the planner's roots were within
  // 4.4e-15 rad of long-double roots over 7,700 butterflies of the planner's hash corpus).
  const std::vector<std::pair<std::string, Silhouette>> shapes = {
      {"gear rim of 100 vertices", GearRim(20, 20, 0.06)},
      {"star ring", StarRing(400, 100, 7)},
      {"random star", RandomStar(11, 300, 0.1, 0.5, false)},
      {"random star with hole", RandomStar(12, 200, 0.08, 0.3, true)}};
  int checked = 0;
  for (const auto& [name, s] : shapes) {
    for (const double L : {0.03, 0.012}) {
      const Grasper g = Default(L);
      const planner::PrimitiveSet set = planner::BuildPrimitives(s, g);
      for (const Grasp& grasp : FindGrasps(s, g)) {
        if (grasp.type != GraspType::kButterfly) continue;
        const auto& gp = set.geometry[static_cast<size_t>(grasp.primitives[0])];
        const auto& gq = set.geometry[static_cast<size_t>(grasp.primitives[1])];
        const auto f = [&](long double t) {
          const long double c = std::cos(t), sn = std::sin(t);
          return BridgeCenterLong(gp, c, sn, L) + BridgeCenterLong(gq, -c, -sn, L);
        };
        const long double lo = f(static_cast<long double>(grasp.theta) - 1e-13L);
        const long double hi = f(static_cast<long double>(grasp.theta) + 1e-13L);
        EXPECT_TRUE((lo <= 0.0L && hi >= 0.0L) || (lo >= 0.0L && hi <= 0.0L))
            << name << " L " << L << " primitives " << grasp.primitives[0] << ", "
            << grasp.primitives[1] << " theta " << grasp.theta << ": f " << static_cast<double>(lo)
            << " .. " << static_cast<double>(hi);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

// The orientation tolerance of a butterfly (both bridges) or of a tunnel with friction (its
// C's bridge, within the friction cone): theta_range is symmetric about theta, the bridges
// are valid (BridgeAt) at its ends, and it reaches to within 1.2e-6 rad of where a scan in
// steps of 1e-6 rad first finds one invalid (the planner's resolution is 1e-7 rad), or of
// the cone. In eighths of the search range, the 100-vertex gear's 20 butterflies (bridges
// that hold over +-2.3 mrad, in C sets pi / 2 wide) had a tolerance of 0, and so had 33 of
// the 57 tunnels of five star rings at mu = 0.3.
void ExpectToleranceWhereBridgesHold(GraspType type, double mu, int min_limited, int min_chained) {
  const std::vector<std::pair<std::string, Silhouette>> shapes = {
      {"gear rim of 100 vertices", GearRim(20, 20, 0.06)},
      {"star ring", StarRing(400, 100, 7)},
      {"random star", RandomStar(11, 300, 0.1, 0.5, false)},
      {"random star with hole", RandomStar(12, 200, 0.08, 0.3, true)}};
  const double cone = std::atan(mu);
  int limited = 0, chained = 0;
  for (const auto& [name, s] : shapes) {
    for (const double L : {0.03, 0.012}) {
      Grasper g = Default(L);
      g.friction = mu;
      const planner::PrimitiveSet set = planner::BuildPrimitives(s, g);
      for (const Grasp& grasp : FindGrasps(s, g)) {
        if (grasp.type != type) continue;
        const auto& gp = set.geometry[static_cast<size_t>(grasp.primitives[0])];
        const auto& gq = set.geometry[static_cast<size_t>(grasp.primitives[1])];
        const bool butterfly = type == GraspType::kButterfly;
        const auto valid = [&](double t) {
          return (!butterfly || planner::BridgeAt(gp, t, L).valid) &&
                 planner::BridgeAt(gq, t + M_PI, L).valid;
        };
        const double limit = butterfly ? M_PI : cone;
        const std::string what =
            name + " L " + std::to_string(L) + " theta " + std::to_string(grasp.theta);
        const double half = 0.5 * grasp.theta_range.Width();
        EXPECT_NEAR(grasp.theta_range.Mid(), grasp.theta, 1e-12) << what;
        double reach = 0.0;  // the scan: valid at theta -+ (reach + 1e-6)
        while (reach + 1e-6 <= limit && valid(grasp.theta - reach - 1e-6) &&
               valid(grasp.theta + reach + 1e-6)) {
          reach += 1e-6;
        }
        EXPECT_LE(half, std::min(reach + 1e-6, limit)) << what;
        for (const double t : {grasp.theta_range.lo, grasp.theta_range.hi}) {
          EXPECT_TRUE(valid(t)) << what << ": a bridge is invalid at " << t;
        }
        EXPECT_GE(half, reach - 1.2e-6) << what;
        chained += (butterfly && !gp.chain.empty()) || !gq.chain.empty();
        limited += reach + 1e-6 < limit;
      }
    }
  }
  EXPECT_GE(limited, min_limited);  // a bridge ends short of the search range
  EXPECT_GE(chained, min_chained);  // notches whose chain vertex may limit a bridge
}

TEST(GraspTest, ButterflyToleranceIsWhereBothBridgesHold) {
  ExpectToleranceWhereBridgesHold(GraspType::kButterfly, 0.0, 40, 5);
  // The bow tie's (ButterflyBetweenTwoVNotches) is 2 atan(2/3), by hand.
}

TEST(GraspTest, TunnelToleranceWithFrictionIsWhereTheBridgeHolds) {
  ExpectToleranceWhereBridgesHold(GraspType::kTunnel, 0.3, 40, 1);
}

TEST(GraspTest, BucketingStaysBoundedForFarVerticesAndTinyGraspers) {
  // A 1222 km edge (a fuzzer finding: cells of the grasp reach would be ~1e7 for this one
  // primitive), coordinates near 1e17 m (cell coordinates must not overflow), and a
  // 1e-7 m grasper on a 10 cm rectangle: each returns promptly, with the grasps of the
  // all-pairs reference.
  const std::vector<Silhouette> shapes = {
      NormalizedPolygon({{5, 0}, {1222222.0, 1}, {0.1, 0.05}, {0, 0.05}}),
      NormalizedPolygon({{-1e17, -1e17}, {1e17, -1e17}, {1e17, 1e17}, {-1e17, 1e17}}),
      NormalizedPolygon({{0, 0}, {0.1, 0}, {0.1, 0.05}, {0, 0.05}})};
  Grasper tiny = Default(1e-7);
  tiny.finger_thickness = 1e-7;
  tiny.max_opening = 0.06;
  for (const Grasper& g : {Default(), tiny}) {
    for (const auto& s : shapes) {
      const auto fast = FindGrasps(s, g);
      EXPECT_TRUE(SameGrasps(fast, FindGraspsAllPairs(s, g))) << Describe(fast);
    }
  }
  // The rectangle: one trapezoid, across its 5 cm width (its 10 cm length exceeds the opening).
  EXPECT_EQ(Count(FindGrasps(shapes[2], tiny), GraspType::kTrapezoid), 1);
}

TEST(GraspTest, FinelySampledCircleHasOneTrapezoidPerPairOfOppositeEdges) {
  // A regular 4,000-gon of 5 cm radius: edges of 0.08 mm against a 3 cm finger (the finger
  // collision grid must not shrink to the edges: 0.16 mm cells made every finger query walk
  // thousands of cells, 1.3 s per call in Release). Opposite edges are parallel, 2 r cos(pi / n)
  // apart, within the 12 cm opening; no vertex is opposite an edge, so the grasps are the
  // 2,000 trapezoids, each between edges i and i + 2,000 (primitives 0..n-1 are the edges).
  constexpr int kN = 4000;
  constexpr double kR = 0.05;
  std::vector<Vec2> points;
  for (int i = 0; i < kN; ++i) {
    const double a = 2.0 * M_PI * i / kN;
    points.push_back({kR * std::cos(a), kR * std::sin(a)});
  }
  const auto grasps = FindGrasps(NormalizedPolygon(points), Default());
  ASSERT_EQ(grasps.size(), static_cast<size_t>(kN / 2));
  for (const Grasp& g : grasps) {
    EXPECT_EQ(g.type, GraspType::kTrapezoid);
    EXPECT_NEAR(g.aperture, 2.0 * kR * std::cos(M_PI / kN), 1e-12);
    EXPECT_EQ(std::abs(g.primitives[0] - g.primitives[1]), kN / 2);
  }
}

TEST(GraspTest, FrictionWidensTheOrientationToleranceByTheCone) {
  // Rectangle: with mu the trapezoids' theta range becomes [theta - atan mu, theta + atan mu]
  // (parallel edges), mu = 0 gives exactly the frictionless result.
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}});
  Grasper g = Default();
  const auto plain = FindGrasps(s, g);
  g.friction = 0.0;
  EXPECT_TRUE(SameGrasps(plain, FindGrasps(s, g)));
  g.friction = 0.3;
  const auto rough = FindGrasps(s, g);
  ASSERT_EQ(rough.size(), plain.size());
  for (size_t i = 0; i < rough.size(); ++i) {
    EXPECT_NEAR(rough[i].theta, plain[i].theta, 1e-12);
    EXPECT_NEAR(rough[i].theta_range.Width(), 2.0 * std::atan(0.3), 1e-8);
    EXPECT_NEAR(rough[i].aperture, plain[i].aperture, 1e-12);
  }
  // Two edges 0.1 rad from antiparallel (the top rises by 0.06 tan 0.1): no trapezoid
  // without friction, one once the two cones overlap, at the mean of the two directions.
  const auto wedge =
      NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04 + 0.06 * std::tan(0.1)}, {0, 0.04}});
  g.friction = 0.0;
  EXPECT_EQ(Count(FindGrasps(wedge, g), GraspType::kTrapezoid), 1);  // only the sides
  g.friction = 0.049;  // 2 atan(0.049) = 0.0979 < 0.1: the cones do not meet
  EXPECT_EQ(Count(FindGrasps(wedge, g), GraspType::kTrapezoid), 1);
  g.friction = 0.051;  // 2 atan(0.051) = 0.1019 > 0.1: they overlap
  const auto tilted = FindGrasps(wedge, g);
  ASSERT_EQ(Count(tilted, GraspType::kTrapezoid), 2) << Describe(tilted);
  for (const auto& grasp : tilted) {
    if (std::abs(grasp.theta) < 0.2) {
      // The top edge is 0.1 rad from antiparallel: bottom cone [-phi, phi], the top edge's
      // [0.1 - phi, 0.1 + phi]; their overlap is centred on 0.05.
      EXPECT_NEAR(grasp.theta, 0.05, 1e-9);
      EXPECT_NEAR(grasp.theta_range.Width(), 2.0 * std::atan(0.051) - 0.1, 1e-8);
    }
  }
}

TEST(GraspTest, RejectsBadGrasper) {
  const auto s = NormalizedPolygon({{0, 0}, {0.06, 0}, {0.06, 0.04}, {0, 0.04}});
  Grasper g = Default();
  g.finger_length = std::nan("");
  EXPECT_THROW(FindGrasps(s, g), InputError);
  g = Default();
  g.max_opening = 0.0;
  EXPECT_THROW(FindGrasps(s, g), InputError);
  g = Default();
  g.friction = -0.1;
  try {
    FindGrasps(s, g);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-0.1"), std::string::npos);
  }
}

}  // namespace
}  // namespace binpick::core
