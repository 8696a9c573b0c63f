#include "core/geometry/polyline_approximation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/errors.h"

namespace binpick::core {
namespace {

double MaxDeviation(const std::vector<Vec2>& points, const std::vector<Vec2>& poly, bool closed) {
  double worst = 0.0;
  const size_t edges = closed ? poly.size() : poly.size() - 1;
  for (const Vec2& p : points) {
    double best = 1e9;
    for (size_t i = 0; i < edges; ++i) {
      best = std::min(best, DistanceToSegment(p, poly[i], poly[(i + 1) % poly.size()]));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

double Area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) a += Cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

TEST(PolylineApproximationTest, DistanceToSegment) {
  EXPECT_DOUBLE_EQ(DistanceToSegment({0.5, 1.0}, {0, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment({2.0, 0.0}, {0, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment({3.0, 4.0}, {0, 0}, {0, 0}), 5.0);
}

TEST(PolylineApproximationTest, StraightOpenChainKeepsEnds) {
  std::vector<Vec2> pts;
  for (int i = 0; i <= 10; ++i) pts.push_back({0.01 * i, 0.0001 * ((i % 2) ? 1 : -1)});
  const auto out = ApproximatePolyline(pts, 0.001, false);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.front(), pts.front());
  EXPECT_EQ(out.back(), pts.back());
}

TEST(PolylineApproximationTest, SquareRingGivesItsCorners) {
  std::vector<Vec2> pts;
  const Vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 10; ++k)
      pts.push_back(corners[c] + 0.1 * k * (corners[(c + 1) % 4] - corners[c]));
  }
  const auto out = ApproximatePolyline(pts, 0.01, true);
  EXPECT_EQ(out.size(), 4u);
  EXPECT_NEAR(Area(out), 1.0, 1e-12);
  const auto fit = FitPolyline(pts, 0.01, true, 0.5);
  EXPECT_EQ(fit.size(), 4u);
  EXPECT_NEAR(Area(fit), 1.0, 1e-9);
}

TEST(PolylineApproximationTest, ToleranceIsHonouredOnACircle) {
  std::vector<Vec2> pts;
  for (int i = 0; i < 360; ++i) pts.push_back(0.1 * Direction(2.0 * M_PI * i / 360));
  for (double tol : {0.0005, 0.002, 0.005}) {
    const auto out = ApproximatePolyline(pts, tol, true);
    EXPECT_LE(MaxDeviation(pts, out, true), tol + 1e-12);
    EXPECT_LT(out.size(), pts.size());
    // Every chord is inside the circle: the subsequence loses area ...
    const double dp_loss = M_PI * 0.01 - Area(out);
    EXPECT_GT(dp_loss, 0.0);
    // ... the fitted polyline straddles the circle and loses much less.
    const auto fit = FitPolyline(pts, tol, true, 0.05);
    EXPECT_EQ(fit.size(), out.size());
    EXPECT_LT(std::abs(M_PI * 0.01 - Area(fit)), 0.5 * dp_loss) << tol;
    EXPECT_LE(MaxDeviation(pts, fit, true), tol + 1e-12);
  }
}

TEST(PolylineApproximationTest, ClosedChainNeverCollapses) {
  // A thin triangle whose apex is within tolerance of the base still stays a triangle.
  const std::vector<Vec2> pts{{0, 0}, {1, 0}, {0.5, 0.001}};
  const auto out = ApproximatePolyline(pts, 0.01, true);
  EXPECT_EQ(out.size(), 3u);
}

TEST(PolylineApproximationTest, FitAveragesNoiseAlongAnEdge) {
  // Noisy points along y = 0 from x = 0 to 1: the fitted ends lie on the best line.
  std::vector<Vec2> pts;
  for (int i = 0; i <= 100; ++i) pts.push_back({0.01 * i, (i % 2 ? 0.002 : -0.002) + 0.001});
  const auto fit = FitPolyline(pts, 0.01, false, 0.1);
  ASSERT_EQ(fit.size(), 2u);
  EXPECT_NEAR(fit[0].y(), 0.00098, 1e-4);
  EXPECT_NEAR(fit[1].y(), 0.00098, 1e-4);
}

TEST(PolylineApproximationTest, SmallInputsUnchangedAndBadInputsThrow) {
  EXPECT_EQ(ApproximatePolyline({}, 0.1, true).size(), 0u);
  EXPECT_EQ(ApproximatePolyline({{0, 0}, {1, 1}}, 0.1, true).size(), 2u);
  EXPECT_EQ(ApproximatePolyline({{0, 0}}, 0.1, false).size(), 1u);
  EXPECT_THROW(ApproximatePolyline({{0, 0}, {1, 1}}, -1.0, false), InputError);
  EXPECT_THROW(ApproximatePolyline({{0, 0}, {NAN, 1}}, 0.1, false), InputError);
  EXPECT_THROW(FitPolyline({{0, 0}, {1, 1}}, 0.1, false, -1.0), InputError);
}

}  // namespace
}  // namespace binpick::core
