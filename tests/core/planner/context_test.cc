#include "core/planner/internal/context.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace binpick::core::planner {
namespace {

bool Before(const OrientationPiece& a, const OrientationPiece& b) {
  return a.lo < b.lo || (a.lo == b.lo && a.tagged < b.tagged);
}

/// Pieces with lower ends in [0, 2 pi], many of them equal (the wrapped pieces at 0, and
/// values that share a radix key), each tag once.
std::vector<OrientationPiece> RandomPieces(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0.0, kTwoPi);
  std::vector<OrientationPiece> pieces;
  for (int k = 0; k < n; ++k) {
    double lo = angle(rng);
    if (k % 7 == 0) lo = 0.0;                    // a wrapped piece
    if (k % 11 == 0) lo = 1.0 + 1e-9 * (k % 3);  // same radix key, distinct values
    if (k % 13 == 0) lo = kTwoPi;                // the top end
    const int prim = k / 2;
    pieces.push_back({lo, std::min(lo + 0.1, kTwoPi), k % 2 == 0 ? prim : ~prim, prim});
  }
  std::shuffle(pieces.begin(), pieces.end(), rng);
  return pieces;
}

// SortPieces is a radix sort from 256 pieces on (std::sort below): at every size, and with
// the 8-bit and 11-bit digits (below and above 4,096 pieces), it gives std::sort's order.
TEST(SortPieces, GivesTheOrderOfAComparisonSort) {
  Scratch scratch;
  for (const int n : {0, 1, 100, 255, 256, 1000, 4095, 4096, 20000}) {
    std::vector<OrientationPiece> pieces = RandomPieces(n, 17u + static_cast<uint32_t>(n));
    std::vector<OrientationPiece> expected = pieces;
    std::sort(expected.begin(), expected.end(), Before);
    SortPieces(&pieces, &scratch);
    ASSERT_EQ(pieces.size(), expected.size());
    for (size_t i = 0; i < pieces.size(); ++i) {
      ASSERT_EQ(pieces[i].lo, expected[i].lo) << "n " << n << " at " << i;
      ASSERT_EQ(pieces[i].tagged, expected[i].tagged) << "n " << n << " at " << i;
      ASSERT_EQ(pieces[i].prim, expected[i].prim) << "n " << n << " at " << i;
    }
  }
}

// The context folds the angle tolerance into the orientation sets: S grown, V shrunk.
TEST(Context, FoldsTheAngleToleranceIntoTheOrientationSets) {
  Silhouette s;
  s.contours.push_back({{{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}}, true});
  const Grasper g;
  Scratch scratch;
  const Context ctx(NormalizeSilhouette(s), g, &scratch);
  ASSERT_EQ(ctx.orientation.size(), ctx.set.primitives.size());
  int straight = 0, convex = 0;
  for (size_t i = 0; i < ctx.set.primitives.size(); ++i) {
    const Interval& raw = ctx.set.geometry[i].orientation;
    const Interval& folded = ctx.orientation[i];
    if (ctx.set.primitives[i].type == PrimitiveType::kStraight) {
      ++straight;
      EXPECT_NEAR(folded.lo, raw.lo - kAngleTolerance, 1e-15);  // rounding of lo - 1e-9
      EXPECT_NEAR(folded.hi, raw.hi + kAngleTolerance, 1e-15);
    } else if (ctx.set.primitives[i].type == PrimitiveType::kConvex) {
      ++convex;
      EXPECT_NEAR(folded.lo, raw.lo + kAngleTolerance, 1e-15);
      EXPECT_NEAR(folded.hi, raw.hi - kAngleTolerance, 1e-15);
    }
  }
  EXPECT_EQ(straight, 4);
  EXPECT_EQ(convex, 4);
  EXPECT_GT(ctx.eps, 0.0);
}

}  // namespace
}  // namespace binpick::core::planner
