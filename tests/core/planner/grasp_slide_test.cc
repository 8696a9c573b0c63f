// A trapezoid or a triangle moved along its jaws (GraspAtDelta, SlideOffsets): hand-checked
// on a rectangle and a triangle, and on seeded star polygons against FindGrasps' own grasps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/errors.h"
#include "core/planner/grasp.h"
#include "tests/support/test_polygons.h"

namespace binpick::core {
namespace {

using test_support::MakeGrasper;
using test_support::NormalizedPolygon;
using test_support::RandomStar;

// A 0.10 x 0.04 rectangle, L = 0.03, and its trapezoid across the long edges.
struct Rectangle {
  Grasper grasper = MakeGrasper(0.03, 0.01, 0.12);
  Silhouette silhouette = NormalizedPolygon({{0, 0}, {0.1, 0}, {0.1, 0.04}, {0, 0.04}});
  std::optional<Grasp> across;  // aperture 0.04
  Rectangle() {
    for (const Grasp& g : FindGrasps(silhouette, grasper)) {
      if (g.type == GraspType::kTrapezoid && std::abs(g.aperture - 0.04) < 1e-9) across = g;
    }
  }
};

TEST(GraspSlideTest, RectangleTrapezoidSlidesAlongItsEdges) {
  // 0.10 x 0.04, L = 0.03: the bottom/top trapezoid has delta in [0.015, 0.085], centre
  // (0.05, 0.02). At delta 0.07 the jaws cover x in [0.055, 0.085] on both edges.
  const Rectangle r;
  ASSERT_TRUE(r.across.has_value());
  const Grasp* g = &*r.across;
  ASSERT_NEAR(g->delta, 0.05, 1e-12);
  const Grasp slid =
      GraspAtDelta(*g, 0.07, SegmentPrimitives(r.silhouette, r.grasper), r.grasper);
  EXPECT_NEAR(slid.center.x(), 0.07, 1e-12);
  EXPECT_NEAR(slid.center.y(), 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(slid.aperture, g->aperture);
  EXPECT_DOUBLE_EQ(slid.theta, g->theta);
  for (const Segment2& c : slid.contacts) {
    EXPECT_NEAR(std::min(c.a.x(), c.b.x()), 0.055, 1e-12);
    EXPECT_NEAR(std::max(c.a.x(), c.b.x()), 0.085, 1e-12);
  }
  EXPECT_NEAR(slid.contacts[0].a.y() + slid.contacts[1].a.y(), 0.04, 1e-12);
}

TEST(GraspSlideTest, TriangleKeepsItsVertexContact) {
  // Side 0.08, L = 0.03: the bottom edge against the apex (0.04, 0.04 sqrt 3), delta in
  // [0.025, 0.055]. Sliding moves the jaw on the edge; the apex stays the other contact.
  const Grasper grasper = MakeGrasper(0.03, 0.01, 0.12);
  const double s3 = std::sqrt(3.0);
  const Silhouette s = NormalizedPolygon({{0, 0}, {0.08, 0}, {0.04, 0.04 * s3}});
  const auto grasps = FindGrasps(s, grasper);
  const Grasp* bottom = nullptr;
  for (const Grasp& g : grasps) {
    if (g.type == GraspType::kTriangle && std::abs(g.theta) < 1e-12) bottom = &g;
  }
  ASSERT_NE(bottom, nullptr);
  const Grasp slid = GraspAtDelta(*bottom, 0.03, SegmentPrimitives(s, grasper), grasper);
  EXPECT_NEAR(slid.center.x(), 0.03, 1e-12);
  EXPECT_NEAR(std::min(slid.contacts[0].a.x(), slid.contacts[0].b.x()), 0.015, 1e-12);
  EXPECT_NEAR(slid.contacts[1].a.x(), 0.04, 1e-12);
  EXPECT_NEAR(slid.contacts[1].a.y(), 0.04 * s3, 1e-12);
}

TEST(GraspSlideTest, AtItsOwnDeltaEveryTrapezoidAndTriangleIsUnchanged) {
  int slid = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const Silhouette s = RandomStar(seed, 5 + static_cast<int>(seed % 30), 0.06, 0.4, false);
    const Grasper grasper = MakeGrasper(0.03, 0.01, 0.12);
    const std::vector<Primitive> primitives = SegmentPrimitives(s, grasper);
    for (const Grasp& g : FindGrasps(s, grasper)) {
      if (!SlidesAlongJaws(g)) {
        EXPECT_THROW(GraspAtDelta(g, g.delta, primitives, grasper), InputError);
        continue;
      }
      const Grasp same = GraspAtDelta(g, g.delta, primitives, grasper);
      EXPECT_NEAR((same.center - g.center).norm(), 0.0, 1e-12) << "seed " << seed;
      for (int f = 0; f < 2; ++f) {
        EXPECT_NEAR((same.contacts[f].a - g.contacts[f].a).norm(), 0.0, 1e-9) << "seed " << seed;
        EXPECT_NEAR((same.contacts[f].b - g.contacts[f].b).norm(), 0.0, 1e-9) << "seed " << seed;
      }
      // Anywhere in the range the contacts stay on the jaw's line, within the jaw.
      for (const double delta : {g.delta_range.lo, g.delta_range.hi}) {
        const Grasp moved = GraspAtDelta(g, delta, primitives, grasper);
        const Vec2 u(std::cos(g.theta), std::sin(g.theta));
        for (const Segment2& c : moved.contacts) {
          for (const Vec2& p : {c.a, c.b}) {
            EXPECT_LE(std::abs((p - moved.center).dot(u)), 0.5 * grasper.finger_length + 1e-9)
                << "seed " << seed;
          }
        }
        ++slid;
      }
    }
  }
  EXPECT_GT(slid, 200);
}

TEST(GraspSlideTest, OffsetsAreNearestFirstWithinTheShrunkRange) {
  Grasp g;
  g.type = GraspType::kTrapezoid;
  g.delta = 0.05;
  g.delta_range = {0.015, 0.085};
  // Margin 0.005: [0.02, 0.08]; steps of 0.01 nearest first, + before -.
  const std::vector<double> all = SlideOffsets(g, 0.01, 0.005, 100);
  const std::vector<double> expected = {0.06, 0.04, 0.07, 0.03, 0.08, 0.02};
  ASSERT_EQ(all.size(), expected.size());
  for (size_t i = 0; i < all.size(); ++i) EXPECT_NEAR(all[i], expected[i], 1e-12);
  EXPECT_EQ(SlideOffsets(g, 0.01, 0.005, 3).size(), 3u);
  EXPECT_TRUE(SlideOffsets(g, 0.0, 0.005, 10).empty());
  EXPECT_TRUE(SlideOffsets(g, 0.01, 0.04, 10).empty());  // no room once shrunk
  g.type = GraspType::kTunnel;
  EXPECT_TRUE(SlideOffsets(g, 0.01, 0.005, 10).empty());
}

TEST(GraspSlideTest, RejectsADeltaOutsideItsRange) {
  const Rectangle r;
  ASSERT_TRUE(r.across.has_value());
  const Grasp& g = *r.across;
  const auto primitives = SegmentPrimitives(r.silhouette, r.grasper);
  EXPECT_THROW(GraspAtDelta(g, 0.09, primitives, r.grasper), InputError);
  EXPECT_THROW(GraspAtDelta(g, std::nan(""), primitives, r.grasper), InputError);
  EXPECT_THROW(GraspAtDelta(g, 0.05, {}, r.grasper), InputError);
}

}  // namespace
}  // namespace binpick::core
