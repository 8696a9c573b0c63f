#include "core/planner/criteria/convex_hull3.h"

#include <gtest/gtest.h>

#include <cmath>

namespace binpick::core {
namespace {

std::vector<Vec3> Box(double a, double b, double c) {
  std::vector<Vec3> p;
  for (double x : {-a, a}) {
    for (double y : {-b, b}) {
      for (double z : {-c, c}) p.emplace_back(x, y, z);
    }
  }
  return p;
}

TEST(ConvexHull3Test, BoxHasSixFacetsItsVolumeAndDepth) {
  std::vector<Vec3> p = Box(1.0, 2.0, 0.5);
  p.emplace_back(0.1, 0.2, 0.3);  // inside: changes nothing
  const auto facets = HullFacets(p);
  EXPECT_EQ(facets.size(), 6u);
  for (const auto& f : facets) EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(HullVolume(p), 2.0 * 4.0 * 1.0, 1e-12);
  EXPECT_NEAR(OriginDepth(p), 0.5, 1e-12);
}

TEST(ConvexHull3Test, TetrahedronVolumeIsASixthOfTheDeterminant) {
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  EXPECT_EQ(HullFacets(p).size(), 4u);
  EXPECT_NEAR(HullVolume(p), 1.0, 1e-12);  // 1 * 2 * 3 / 6
  EXPECT_EQ(OriginDepth(p), 0.0);          // the origin is a vertex, not inside
}

TEST(ConvexHull3Test, FlatOrTinySetsHaveNoHull) {
  EXPECT_TRUE(HullFacets({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).empty());
  const std::vector<Vec3> flat{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}};
  EXPECT_TRUE(HullFacets(flat).empty());
  EXPECT_EQ(HullVolume(flat), 0.0);
  EXPECT_EQ(OriginDepth(flat), 0.0);
}

TEST(ConvexHull3Test, OriginOutsideHasZeroDepth) {
  std::vector<Vec3> p = Box(1.0, 1.0, 1.0);
  for (Vec3& v : p) v.x() += 3.0;
  EXPECT_EQ(OriginDepth(p), 0.0);
  EXPECT_NEAR(HullVolume(p), 8.0, 1e-12);
}

}  // namespace
}  // namespace binpick::core
