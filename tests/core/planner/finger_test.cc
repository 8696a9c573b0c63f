#include "core/planner/internal/finger.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace binpick::core::planner {
namespace {

// A 4 cm square centred at the origin; the default finger (L = 3 cm, 1 cm thick).
Silhouette Square() {
  Silhouette s;
  s.contours.push_back({{{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}}, true});
  return NormalizeSilhouette(s);
}

int BottomEdge(const Context& ctx) {
  for (size_t k = 0; k < ctx.set.primitives.size(); ++k) {
    const Primitive& p = ctx.set.primitives[k];
    if (p.type == PrimitiveType::kStraight && !p.bridge && p.segment.a.y() == -0.02 &&
        p.segment.b.y() == -0.02) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

// Flush against the bottom edge (y = -2 cm: the finger body below it only touches the
// part), every window is free.
TEST(FreeWindows, AFingerTouchingThePartIsFreeEverywhere) {
  const Grasper g;
  Scratch scratch;
  const Context ctx(Square(), g, &scratch);
  std::vector<Interval> free;
  FreeWindows(ctx, FrameAt(0.0), -0.02, -0.05, 0.05, &free);
  ASSERT_EQ(free.size(), 1u);
  EXPECT_NEAR(free[0].lo, -0.05, 1e-12);
  EXPECT_NEAR(free[0].hi, 0.05, 1e-12);
  EXPECT_TRUE(FingerFree(ctx, FrameAt(0.0), -0.02, 0.0));
}

// 5 mm into the part the finger body (y in (-2.5, -1.5) cm) meets the bottom edge wherever
// its window [c - 1.5 cm, c + 1.5 cm] overlaps the edge's [-2, 2] cm: free only for
// |c| >= 3.5 cm.
TEST(FreeWindows, AFingerInsideThePartIsFreeOnlyClearOfIt) {
  const Grasper g;
  Scratch scratch;
  const Context ctx(Square(), g, &scratch);
  std::vector<Interval> free, forbidden;
  FreeWindows(ctx, FrameAt(0.0), -0.015, -0.05, 0.05, &free, &forbidden);
  ASSERT_EQ(free.size(), 2u);
  EXPECT_NEAR(free[0].lo, -0.05, 1e-9);
  EXPECT_NEAR(free[0].hi, -0.035, 1e-9);
  EXPECT_NEAR(free[1].lo, 0.035, 1e-9);
  EXPECT_NEAR(free[1].hi, 0.05, 1e-9);
  EXPECT_FALSE(FingerFree(ctx, FrameAt(0.0), -0.015, 0.0));
  EXPECT_TRUE(FingerFree(ctx, FrameAt(0.0), -0.015, 0.04));
  // The forbidden intervals left by the call answer the same questions.
  EXPECT_FALSE(FreeAmong(forbidden, 0.0));
  EXPECT_TRUE(FreeAmong(forbidden, 0.04));
}

// The jaw flush under the bottom edge touches it along its window, at the edge's height.
TEST(ContactAt, AFlushJawTouchesTheEdgeAlongItsWindow) {
  const Grasper g;
  Scratch scratch;
  const Context ctx(Square(), g, &scratch);
  const int k = BottomEdge(ctx);
  ASSERT_GE(k, 0);
  const FingerContact c = ContactAt(ctx, k, FrameAt(0.0), 0.005);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.height, -0.02, 1e-15);
  EXPECT_NEAR(c.s_lo, -0.01, 1e-15);
  EXPECT_NEAR(c.s_hi, 0.02, 1e-15);  // the window [-1, 2] cm clipped by the edge's end
  EXPECT_TRUE(Flush(ctx, k, 0.0));
  // A window beyond the edge's end does not touch it.
  EXPECT_FALSE(ContactAt(ctx, k, FrameAt(0.0), 0.04).valid);
  // The valley, the paper's rule (the default): the whole 3 cm jaw on the 4 cm edge,
  // |delta - d| <= (l - L) / 2 = 5 mm.
  const Interval valley = ValleyRange(ctx, k, FrameAt(0.0));
  EXPECT_NEAR(valley.lo, -0.005, 1e-15);
  EXPECT_NEAR(valley.hi, 0.005, 1e-15);
}

// The overhanging model: the jaw rests on the edge by at least M; M = 0 means any positive
// overlap (shrunk by eps); M >= L is the paper's rule again.
TEST(ValleyRange, AMinimumJawOverlapLetsTheJawOverhangTheEdge) {
  Grasper g;
  for (const double m : {0.0, 0.01, 0.03, 0.5}) {
    g.min_jaw_overlap = m;
    Scratch scratch;
    const Context ctx(Square(), g, &scratch);
    const int k = BottomEdge(ctx);
    ASSERT_GE(k, 0);
    const Interval valley = ValleyRange(ctx, k, FrameAt(0.0));
    const double half = 0.02 + 0.015 - std::min(m, 0.03);  // l/2 + L/2 - min(M, l, L)
    EXPECT_NEAR(valley.lo, -half, 1e-9) << "M = " << m;
    EXPECT_NEAR(valley.hi, half, 1e-9) << "M = " << m;
    if (m == 0.0) {
      EXPECT_LT(valley.hi, half);  // positive overlap: open, shrunk by eps
    }
  }
}

// An edge shorter than the jaw: under the paper's rule the whole edge lies under the
// jaw, |delta - d| <= (L - l) / 2.
TEST(ValleyRange, AnEdgeShorterThanTheJawLiesWhollyUnderIt) {
  Grasper g;
  g.finger_length = 0.05;  // longer than the square's 4 cm edges
  Scratch scratch;
  const Context ctx(Square(), g, &scratch);
  const int k = BottomEdge(ctx);
  ASSERT_GE(k, 0);
  const Interval valley = ValleyRange(ctx, k, FrameAt(0.0));
  EXPECT_NEAR(valley.lo, -0.005, 1e-15);
  EXPECT_NEAR(valley.hi, 0.005, 1e-15);
}

}  // namespace
}  // namespace binpick::core::planner
