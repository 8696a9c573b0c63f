#include "core/geometry/segment_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "core/planner/internal/primitives_geometry.h"

namespace binpick::core {
namespace {

/// Seeded uniform doubles in [0, 1) (splitmix64).
class Uniform {
 public:
  explicit Uniform(uint64_t seed) : state_(seed) {}
  double operator()() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }

 private:
  uint64_t state_;
};

/// Whether segment s meets the closed box b (Liang-Barsky clipping).
bool SegmentMeetsBox(const Segment2& s, const Box2& b) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = s.b - s.a;
  for (int axis = 0; axis < 2; ++axis) {
    const double p = s.a[axis], v = d[axis];
    if (v == 0.0) {
      if (p < b.lo[axis] || p > b.hi[axis]) return false;
      continue;
    }
    double ta = (b.lo[axis] - p) / v, tb = (b.hi[axis] - p) / v;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Every segment meeting a query box is visited, and each visited segment once, for random
/// boxes around the segments; returns the number of queries checked.
int CheckQueries(const std::vector<Segment2>& segments, uint64_t seed) {
  const SegmentGrid grid(segments, SegmentGrid::SuggestCellSize(segments));
  Box2 all{segments[0].a, segments[0].a};
  for (const auto& s : segments) {
    all.lo = all.lo.cwiseMin(s.a.cwiseMin(s.b));
    all.hi = all.hi.cwiseMax(s.a.cwiseMax(s.b));
  }
  Uniform u(seed);
  const Vec2 extent = all.hi - all.lo;
  int queries = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec2 c = all.lo + Vec2(u() * extent.x(), u() * extent.y());
    const Vec2 half(u() * 3.0 * grid.cell(), u() * 3.0 * grid.cell());
    const Box2 box{c - half, c + half};
    std::vector<int> visits(segments.size(), 0);
    grid.ForEachCandidate(box, [&](int i) { ++visits[static_cast<size_t>(i)]; });
    for (size_t i = 0; i < segments.size(); ++i) {
      EXPECT_LE(visits[i], 1) << "segment " << i << " visited twice";
      if (SegmentMeetsBox(segments[i], box)) {
        EXPECT_EQ(visits[i], 1) << "segment " << i << " meets the box but was not visited";
      }
    }
    ++queries;
  }
  return queries;
}

std::vector<Segment2> Ring(int n, double radius, const Vec2& centre, uint64_t seed) {
  Uniform u(seed);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5 * u()) / n;
    p.push_back(centre + radius * (1.0 + 0.05 * u()) * Vec2(std::cos(a), std::sin(a)));
  }
  std::vector<Segment2> s;
  for (int i = 0; i < n; ++i) s.push_back({p[static_cast<size_t>(i)], p[(i + 1) % n]});
  return s;
}

// A ring: its bounding box holds few cells, so the grid maps cells through a dense array.
TEST(SegmentGridTest, CompactOutlineVisitsEverySegmentMeetingTheBox) {
  EXPECT_EQ(CheckQueries(Ring(400, 0.5, Vec2::Zero(), 1), 11), 300);
}

// Two small rings 1 km apart: far more cells in the bounding box than segments (hash table).
TEST(SegmentGridTest, SparseOutlinesVisitEverySegmentMeetingTheBox) {
  std::vector<Segment2> s = Ring(60, 0.05, Vec2::Zero(), 2);
  const std::vector<Segment2> far = Ring(60, 0.05, Vec2(1000.0, 0.0), 3);
  s.insert(s.end(), far.begin(), far.end());
  EXPECT_EQ(CheckQueries(s, 12), 300);
}

// Far from the origin (the rounding of the coordinates is no longer small against the cell)
// and near it, in negative coordinates too.
TEST(SegmentGridTest, OffsetOutlinesVisitEverySegmentMeetingTheBox) {
  EXPECT_EQ(CheckQueries(Ring(200, 0.3, Vec2(-3.0e9, 7.0e8), 4), 13), 300);
  EXPECT_EQ(CheckQueries(Ring(200, 0.3, Vec2(-0.31, -0.29), 5), 14), 300);
}

// The planner's exact shortcuts agree bit for bit with the library functions they stand in for.
TEST(SegmentGridTest, PlannerFastPathsMatchTheLibraryBitForBit) {
  Uniform u(6);
  const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::vector<double> xs = {0.0,      -0.0,  0.5,          -0.5,     1.5,
                            -2.5,     M_PI,  -M_PI,        2 * M_PI, -2 * M_PI,
                            3 * M_PI, 1e300, 0x1.0p52 + 1, -1e-300,  std::nextafter(0.5, 0.0)};
  for (int k = 0; k < 200000; ++k) xs.push_back((u() - 0.5) * std::ldexp(1.0, k % 12 - 2));
  for (const double x : xs) {
    EXPECT_TRUE(same(planner::Wrap(x), WrapAngle(x))) << x;
    EXPECT_TRUE(same(planner::Round(x), std::round(x))) << x;
  }
}

}  // namespace
}  // namespace binpick::core
