#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/planner/internal/primitives_geometry.h"
#include "tests/support/test_polygons.h"

namespace binpick::core {
namespace {

using test_support::NormalizedPolygon;

int Count(const std::vector<Primitive>& p, PrimitiveType t) {
  return static_cast<int>(
      std::count_if(p.begin(), p.end(), [t](const Primitive& x) { return x.type == t; }));
}

TEST(PrimitivesTest, LBracketHasSixEdgesFiveCornersOneNotch) {
  const auto s =
      NormalizedPolygon({{0, 0}, {0.08, 0}, {0.08, 0.02}, {0.02, 0.02}, {0.02, 0.08}, {0, 0.08}});
  const auto p = SegmentPrimitives(s, Grasper{});
  EXPECT_EQ(Count(p, PrimitiveType::kStraight), 6);
  EXPECT_EQ(Count(p, PrimitiveType::kConvex), 5);
  EXPECT_EQ(Count(p, PrimitiveType::kConcave), 1);
  // Parameters of the bottom edge: l 0.08, a 0, d = M.u = 0.04, h = M.v = 0.
  EXPECT_NEAR(p[0].l, 0.08, 1e-15);
  EXPECT_NEAR(p[0].a, 0.0, 1e-15);
  EXPECT_NEAR(p[0].d, 0.04, 1e-15);
  EXPECT_NEAR(p[0].h, 0.0, 1e-15);
  // Top of the inner horizontal edge (0.08,0.02)->(0.02,0.02): a = pi, d = -0.05, h = -0.02.
  EXPECT_NEAR(std::abs(p[2].a), M_PI, 1e-15);
  EXPECT_NEAR(p[2].d, -0.05, 1e-15);
  EXPECT_NEAR(p[2].h, -0.02, 1e-15);
}

TEST(PrimitivesTest, BridgeOverARightAngleNotchInClosedForm) {
  // Notch apex (0, 0), legs from (-0.05, -0.05) and to (0.05, -0.05). A jaw at phi = 0 of
  // length L rests L/2 to each side of the apex: height -L/2, centre 0.
  const auto s =
      NormalizedPolygon({{-0.05, -0.05}, {0, 0}, {0.05, -0.05}, {0.05, 0.1}, {-0.05, 0.1}});
  Grasper g;
  g.finger_length = 0.03;
  const auto set = planner::BuildPrimitives(s, g);
  const auto it =
      std::find_if(set.primitives.begin(), set.primitives.end(), [](const Primitive& x) {
        return x.type == PrimitiveType::kConcave && x.vertex == x.end_vertex;
      });
  ASSERT_NE(it, set.primitives.end());
  const auto& geometry = set.geometry[static_cast<size_t>(it - set.primitives.begin())];
  const planner::Bridge b = planner::BridgeAt(geometry, 0.0, 0.03);
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.height, -0.015, 1e-15);
  EXPECT_NEAR(b.center, 0.0, 1e-15);
  EXPECT_NEAR((b.end2 - b.end1).norm(), 0.03, 1e-15);
  // Tilted by 0.3 rad: law of sines in the triangle (apex, ends), apex angle pi/2: the
  // ends lie L sin(pi/4 -+ 0.3) from the apex along the legs.
  const planner::Bridge t = planner::BridgeAt(geometry, 0.3, 0.03);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR((t.end2 - t.end1).norm(), 0.03, 1e-14);
  EXPECT_NEAR(t.end1.norm(), 0.03 * std::sin(M_PI / 4 + 0.3), 1e-14);
  EXPECT_NEAR(t.end2.norm(), 0.03 * std::sin(M_PI / 4 - 0.3), 1e-14);
  // Beyond the orientation window (|phi| >= pi/4 the second leg no longer leans out).
  EXPECT_FALSE(planner::BridgeAt(geometry, 0.8, 0.03).valid);
  // A finger longer than the legs allow: the ends fall off the 0.0707 legs.
  EXPECT_FALSE(planner::BridgeAt(geometry, 0.0, 0.2).valid);
}

TEST(PrimitivesTest, EndsWithinLegsContainsEveryValidBridge) {
  // Jagged star outlines with many notches (adjacent and up to four edges apart): for
  // every C primitive, every orientation at which BridgeAt is valid lies in its closed-
  // form ends-within-legs set, and the set is no wider than the orientation set.
  uint64_t state = 0x5eedULL;
  const auto unit = [&state] {
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  int valid = 0, outside = 0, concave = 0;
  for (int shape = 0; shape < 40; ++shape) {
    const int n = 12 + shape;
    std::vector<Vec2> points;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * (i + 0.6 * unit()) / n;
      const double r = 0.05 * (0.5 + 0.5 * unit());
      points.push_back({r * std::cos(a), r * std::sin(a)});
    }
    Grasper g;
    g.finger_length = shape % 2 == 0 ? 0.03 : 0.012;
    const auto set = planner::BuildPrimitives(NormalizedPolygon(points), g);
    for (size_t k = 0; k < set.primitives.size(); ++k) {
      if (set.primitives[k].type != PrimitiveType::kConcave) continue;
      ++concave;
      const auto& geometry = set.geometry[k];
      ASSERT_FALSE(geometry.ends_within.Empty());
      EXPECT_GE(geometry.ends_within.lo, geometry.orientation.lo - 1e-12);
      EXPECT_LE(geometry.ends_within.hi, geometry.orientation.hi + 1e-12);
      constexpr int kSamples = 400;
      for (int j = 0; j <= kSamples; ++j) {
        const double phi = geometry.orientation.lo + geometry.orientation.Width() * j / kSamples;
        if (!planner::BridgeAt(geometry, phi, g.finger_length).valid) continue;
        ++valid;
        if (!planner::AngleIn(phi, geometry.ends_within)) ++outside;
      }
    }
  }
  EXPECT_GT(concave, 100);
  EXPECT_GT(valid, 10000);
  EXPECT_EQ(outside, 0);
}

TEST(PrimitivesTest, SlotNarrowerThanTheFingerGetsABridge) {
  // Slot 0.02 wide, 0.03 deep between two arms.
  const auto s = NormalizedPolygon({{0, 0},
                                    {0.1, 0},
                                    {0.1, 0.05},
                                    {0.06, 0.05},
                                    {0.06, 0.02},
                                    {0.04, 0.02},
                                    {0.04, 0.05},
                                    {0, 0.05}});
  Grasper g;
  g.finger_length = 0.03;
  const auto p = SegmentPrimitives(s, g);
  const auto it = std::find_if(p.begin(), p.end(), [](const Primitive& x) { return x.bridge; });
  ASSERT_NE(it, p.end());
  EXPECT_EQ(it->vertex, 3);
  EXPECT_EQ(it->end_vertex, 6);
  EXPECT_NEAR(it->l, 0.02, 1e-15);
  g.finger_length = 0.015;  // shorter than the slot: no bridge
  const auto q = SegmentPrimitives(s, g);
  EXPECT_EQ(std::count_if(q.begin(), q.end(), [](const Primitive& x) { return x.bridge; }), 0);
}

TEST(PrimitivesTest, CircularIntersectionHandlesTheWrap) {
  const Interval a{3.0, 3.3};
  const Interval b{-3.1, -2.9};  // = [3.18, 3.38] mod 2 pi
  const Interval c = planner::IntersectCircular(a, b);
  EXPECT_NEAR(c.lo, -3.1 + 2 * M_PI, 1e-12);
  EXPECT_NEAR(c.hi, 3.3, 1e-12);
  EXPECT_TRUE(planner::IntersectCircular({0.0, 0.1}, {0.2, 0.3}).Empty());
}

TEST(PrimitivesTest, CosSinSmallIsWithinAnUlpOfTheTrueValues) {
  // Against long-double cos and sin on [-0.8, 0.8] (the planner's use: |d| <= pi / 4).
  double worst = 0.0;
  for (int i = -4000; i <= 4000; ++i) {
    const double d = 0.8 * i / 4000.0;
    double c = 0.0, s = 0.0;
    planner::CosSinSmall(d, &c, &s);
    const long double ld = d;
    worst = std::max({worst, static_cast<double>(std::abs(c - std::cos(ld))),
                      static_cast<double>(std::abs(s - std::sin(ld)))});
  }
  EXPECT_LT(worst, 2.3e-16);  // one ulp of 1
}

TEST(PrimitivesTest, BridgeAtCosSinIsBridgeAtBitForBit) {
  Silhouette s;
  Contour c;
  c.points = {{0, 0}, {0.05, 0}, {0.05, 0.04}, {0.03, 0.02}, {0.02, 0.025}, {0, 0.04}};
  c.closed = true;
  s.contours.push_back(c);
  const Grasper g;
  const planner::PrimitiveSet set = planner::BuildPrimitives(NormalizeSilhouette(s), g);
  int compared = 0;
  for (size_t k = 0; k < set.primitives.size(); ++k) {
    if (set.primitives[k].type != PrimitiveType::kConcave) continue;
    const auto& geometry = set.geometry[k];
    for (int i = 0; i <= 200; ++i) {
      const double phi = geometry.orientation.lo + geometry.orientation.Width() * i / 200.0;
      const planner::Bridge a = planner::BridgeAt(geometry, phi, g.finger_length);
      const planner::Bridge b =
          planner::BridgeAtCosSin(geometry, std::cos(phi), std::sin(phi), g.finger_length);
      ASSERT_EQ(a.defined, b.defined);
      ASSERT_EQ(a.valid, b.valid);
      ASSERT_EQ(std::memcmp(&a.height, &b.height, sizeof a.height), 0);
      ASSERT_EQ(std::memcmp(&a.center, &b.center, sizeof a.center), 0);
      ASSERT_EQ(a.end1, b.end1);
      ASSERT_EQ(a.end2, b.end2);
      compared += a.valid ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 10);
}

}  // namespace
}  // namespace binpick::core
