#include "core/geometry/silhouette.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"

namespace binpick::core {
namespace {

Silhouette One(std::vector<Vec2> points, bool closed = true) {
  Silhouette s;
  s.contours.push_back({std::move(points), closed});
  return s;
}

std::string ErrorOf(const Silhouette& s) {
  try {
    NormalizeSilhouette(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SilhouetteTest, OrientsOuterCounterClockwiseAndHolesClockwise) {
  Silhouette s;
  s.contours.push_back({{{0, 0}, {0, 1}, {1, 1}, {1, 0}}, true});  // clockwise outer
  s.contours.push_back({{{0.2, 0.2}, {0.8, 0.2}, {0.8, 0.8}, {0.2, 0.8}}, true});  // ccw hole
  s.contours.push_back({{{0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}, {0.4, 0.6}}, true});  // island
  const Silhouette n = NormalizeSilhouette(s);
  EXPECT_GT(SignedArea(n.contours[0]), 0.0);
  EXPECT_LT(SignedArea(n.contours[1]), 0.0);
  EXPECT_GT(SignedArea(n.contours[2]), 0.0);  // inside two others: outer again
  EXPECT_NEAR(ComputeAreaMoments(n).area, 1.0 - 0.36 + 0.04, 1e-12);
}

TEST(SilhouetteTest, OrientationHoldsFarFromTheOrigin) {
  // A counter-clockwise 1 cm triangle at (1e6, -7e5) m (true area +5.4e-5 m^2): the cross
  // products of its absolute coordinates cancel to -6.1e-5, which reversed it; and a 7 mm
  // square hole there in a 5 cm plate, which came out with zero area.
  const Vec2 o(1e6, -7e5);
  const Silhouette tri = NormalizeSilhouette(
      One({o + Vec2(0.01961, 0.0689), o + Vec2(0.02961, 0.0729), o + Vec2(0.02261, 0.0809)}));
  EXPECT_GT(SignedArea(tri.contours[0]), 0.0);
  EXPECT_NEAR(SignedArea(tri.contours[0]), 5.4e-5, 1e-6);
  EXPECT_EQ(tri.contours[0].points[1], o + Vec2(0.02961, 0.0729));  // not reversed
  Silhouette plate;
  plate.contours.push_back({{o, o + Vec2(0.05, 0), o + Vec2(0.05, 0.05), o + Vec2(0, 0.05)}, true});
  plate.contours.push_back(
      {{o + Vec2(0.02, 0.02), o + Vec2(0.027, 0.02), o + Vec2(0.027, 0.027), o + Vec2(0.02, 0.027)},
       true});
  const Silhouette n = NormalizeSilhouette(plate);
  EXPECT_GT(SignedArea(n.contours[0]), 0.0);
  EXPECT_NEAR(SignedArea(n.contours[1]), -4.9e-5, 1e-9);
}

TEST(SilhouetteTest, RemovesDuplicatesAndCollinearPoints) {
  const Silhouette n = NormalizeSilhouette(
      One({{0, 0}, {0.5, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0, 1}, {0, 0}}));
  ASSERT_EQ(n.contours[0].points.size(), 4u);
  // Open chains keep their direction and their end points.
  const Silhouette o = NormalizeSilhouette(One({{1, 0}, {0.5, 0}, {0, 0}, {0, 1}}, false));
  ASSERT_EQ(o.contours[0].points.size(), 3u);
  EXPECT_EQ(o.contours[0].points.front(), Vec2(1, 0));
  EXPECT_FALSE(o.contours[0].closed);
}

TEST(SilhouetteTest, ErrorsNameTheProblem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(ErrorOf(One({{0, 0}, {1, nan}, {0, 1}})).find("contour 0 point 1"), std::string::npos);
  EXPECT_NE(ErrorOf(One({{0, 0}, {inf, 0}, {0, 1}})).find("not finite"), std::string::npos);
  EXPECT_NE(ErrorOf(One({{0, 0}, {1, 0}})).find("at least 3"), std::string::npos);
  EXPECT_NE(ErrorOf(One({{0, 0}, {0, 0}}, false)).find("at least 2"), std::string::npos);
  EXPECT_NE(ErrorOf(One({{0, 0}, {1, 0}, {2, 0}})).find("doubles back"), std::string::npos);
  EXPECT_NE(ErrorOf(One({{0, 0}, {1, 0}, {0, 1}, {1, 1}})).find("crosses"), std::string::npos);
  EXPECT_NE(ErrorOf(One({{0, 0}, {2, 0}, {1, 0}, {1, 1}})).find("doubles back"), std::string::npos);
  Silhouette two;
  two.contours.push_back({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, true});
  two.contours.push_back({{{0.5, 0.5}, {2, 0.5}, {2, 0.7}}, true});
  EXPECT_NE(ErrorOf(two).find("contour 1"), std::string::npos);
  EXPECT_NE(ErrorOf(Silhouette{}).find("no contours"), std::string::npos);
}

TEST(SilhouetteTest, NearlyCollinearDisjointEdgesDoNotCross) {
  // Two halves of one base edge with a notch between them (slopes 0.3750, 0.3755).
  const Silhouette s = One({{-0.02, -0.02},
                            {-0.0035554694575602036, 0.008312860561268785},
                            {0.013815049206874, 0.014835893191907472},
                            {0.011062398653438447, 0.024959845969932677},
                            {0.015227382353768699, 0.026523893947323192},
                            {0.019818967653411467, 0.017090503816669326},
                            {0.035525275146545049, 0.022988586554654883},
                            {0.0, 0.06}});
  EXPECT_EQ(ErrorOf(s), "");
}

TEST(SilhouetteTest, CrossingCheckIsFastOnLargeContours) {
  // 100,000 vertices on a serrated circle: the grid keeps the check near-linear.
  Contour c;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const double r = 1.0 + 0.5 * (2.0 * M_PI / n) * (i % 2);
    c.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  Silhouette s;
  s.contours.push_back(c);
  EXPECT_EQ(NormalizeSilhouette(s).contours[0].points.size(), static_cast<size_t>(n));
}

TEST(SilhouetteTest, InsideAndDistanceToTheOutlineCountHolesAndOpenChains) {
  Silhouette s = One({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  s.contours.push_back({{{1, 1}, {1, 3}, {3, 3}, {3, 1}}, true});  // a hole
  EXPECT_TRUE(HasClosedContour(s));
  EXPECT_TRUE(SilhouetteContains(s, {0.5, 2.0}));
  EXPECT_FALSE(SilhouetteContains(s, {2.0, 2.0}));  // in the hole
  EXPECT_FALSE(SilhouetteContains(s, {5.0, 2.0}));
  EXPECT_DOUBLE_EQ(DistanceToOutline(s, {0.5, 2.0}), 0.5);
  EXPECT_DOUBLE_EQ(DistanceToOutline(s, {2.0, 2.0}), 1.0);  // the hole's edges count
  EXPECT_DOUBLE_EQ(DistanceToOutline(s, {6.0, 2.0}), 2.0);
  // An open chain bounds nothing, but its edges are outline.
  const Silhouette open = One({{0, 0}, {4, 0}}, false);
  EXPECT_FALSE(HasClosedContour(open));
  EXPECT_FALSE(SilhouetteContains(open, {2.0, 0.0}));
  EXPECT_DOUBLE_EQ(DistanceToOutline(open, {2.0, 3.0}), 3.0);
  EXPECT_EQ(DistanceToOutline(Silhouette{}, {0.0, 0.0}), std::numeric_limits<double>::infinity());
}

TEST(SilhouetteTest, ThePartsSideIsLeftOfEveryClosedContour) {
  // A closed outline (counter-clockwise) with a hole (clockwise): inside it, outside the
  // hole.
  Silhouette ring = One({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  ring.contours.push_back({{{1, 1}, {1, 3}, {3, 3}, {3, 1}}, true});
  EXPECT_TRUE(OnPartSide(ring, {0.5, 2.0}));
  EXPECT_FALSE(OnPartSide(ring, {2.0, 2.0}));
  EXPECT_FALSE(OnPartSide(ring, {5.0, 2.0}));
  // The outer boundary open (it ran into the bin wall), the hole closed: the part is
  // everywhere but the hole, though SilhouetteContains says "outside" for all of it.
  Silhouette open_ring = One({{0, 4}, {0, 0}, {4, 0}, {4, 4}}, false);
  open_ring.contours.push_back({{{1, 1}, {1, 3}, {3, 3}, {3, 1}}, true});
  EXPECT_FALSE(SilhouetteContains(open_ring, {0.5, 2.0}));
  EXPECT_TRUE(OnPartSide(open_ring, {0.5, 2.0}));
  EXPECT_TRUE(OnPartSide(open_ring, {9.0, 2.0}));
  EXPECT_FALSE(OnPartSide(open_ring, {2.0, 2.0}));
  // A thin strip (a plate standing on edge): a point just outside it stays outside,
  // whichever side the search's origin fell on.
  const Silhouette strip = One({{0, 0}, {4, 0}, {4, 0.01}, {0, 0.01}});
  EXPECT_TRUE(OnPartSide(strip, {2.0, 0.005}));
  EXPECT_FALSE(OnPartSide(strip, {2.0, 0.02}));
  // Nothing closed: nothing to tell.
  EXPECT_TRUE(OnPartSide(One({{0, 0}, {4, 0}}, false), {9.0, 9.0}));
}

TEST(SilhouetteTest, AreaMomentsOfARectangle) {
  // 4 x 2 rectangle centred at (3, 1): ixx = b h^3 / 12 = 4 * 8 / 12, iyy = 2 * 64 / 12.
  const Silhouette n = NormalizeSilhouette(One({{1, 0}, {5, 0}, {5, 2}, {1, 2}}));
  const AreaMoments m = ComputeAreaMoments(n);
  EXPECT_NEAR(m.area, 8.0, 1e-12);
  EXPECT_NEAR(m.centroid.x(), 3.0, 1e-12);
  EXPECT_NEAR(m.centroid.y(), 1.0, 1e-12);
  EXPECT_NEAR(m.ixx, 32.0 / 12.0, 1e-9);
  EXPECT_NEAR(m.iyy, 128.0 / 12.0, 1e-9);
  EXPECT_NEAR(m.ixy, 0.0, 1e-9);
  EXPECT_NEAR(m.principal_axis, 0.0, 1e-12);  // longest along x
}

}  // namespace
}  // namespace binpick::core
