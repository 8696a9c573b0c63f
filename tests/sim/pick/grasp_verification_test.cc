#include "sim/pick/grasp_verification.h"

#include <gtest/gtest.h>

#include <cmath>

namespace binpick::sim {
namespace {

// A square part 8 cm wide, 5 cm high, centred at the origin, on the floor (z = 0).
core::Silhouette SquareOutline() {
  core::Contour c;
  c.points = {{-0.04, -0.04}, {0.04, -0.04}, {0.04, 0.04}, {-0.04, 0.04}};
  return core::Silhouette{{c}};
}

// A grasp across the square's sides x = +-0.04, closing along x.
core::Grasp AcrossX() {
  core::Grasp g;
  g.center = core::Vec2(0.0, 0.0);
  g.theta = M_PI / 2.0;  // u along y: the fingers close along x
  g.aperture = 0.08;
  g.contacts[0] = {core::Vec2(-0.04, -0.015), core::Vec2(-0.04, 0.015)};
  g.contacts[1] = {core::Vec2(0.04, -0.015), core::Vec2(0.04, 0.015)};
  return g;
}

bool InSquare(const Eigen::Vector2d& p, double half) {
  return std::abs(p.x()) <= half && std::abs(p.y()) <= half;
}

constexpr double kDz = 0.02;
const Eigen::Vector3d kOrigin(0.0, 0.0, 0.05);

TEST(GapToContactsTest, OnePartSurfacePasses) {
  const HeightReading height = [](const Eigen::Vector2d& p) -> std::optional<double> {
    return InSquare(p, 0.04) ? 0.05 : 0.0;
  };
  EXPECT_EQ(GapToContacts(SquareOutline(), kOrigin, AcrossX(), kDz, 0.003, height), "");
}

TEST(GapToContactsTest, TiltedPartPasses) {
  // Falling 4 cm from one contact to the other: no reading below both sides.
  const HeightReading height = [](const Eigen::Vector2d& p) -> std::optional<double> {
    return InSquare(p, 0.04) ? 0.05 - 0.5 * p.x() : 0.0;
  };
  EXPECT_EQ(GapToContacts(SquareOutline(), kOrigin, AcrossX(), kDz, 0.003, height), "");
}

TEST(GapToContactsTest, GapBetweenTwoPartsRejects) {
  // Two parts of the same height touching along x = 0.02 with a V-shaped crevice between
  // them, as the outline traced across both sees no break: contact 2 is on the other part.
  const HeightReading height = [](const Eigen::Vector2d& p) -> std::optional<double> {
    if (!InSquare(p, 0.04)) return 0.0;
    return std::abs(p.x() - 0.02) < 0.004 ? 0.0 : 0.05;
  };
  const std::string why = GapToContacts(SquareOutline(), kOrigin, AcrossX(), kDz, 0.003, height);
  EXPECT_NE(why.find("contact 2"), std::string::npos) << why;
  EXPECT_NE(why.find("gap"), std::string::npos) << why;
}

TEST(GapToContactsTest, BoreOfThePartPasses) {
  // A bore 1.6 cm across between the origin and contact 2: the part closes it on both sides.
  const HeightReading height = [](const Eigen::Vector2d& p) -> std::optional<double> {
    if (!InSquare(p, 0.04)) return 0.0;
    return (p - Eigen::Vector2d(0.02, 0.0)).norm() < 0.008 ? 0.0 : 0.05;
  };
  EXPECT_EQ(GapToContacts(SquareOutline(), kOrigin, AcrossX(), kDz, 0.003, height), "");
}

TEST(GapToContactsTest, ReadingsInATracedHoleAreNotTaken) {
  // The crevice of GapBetweenTwoParts, but traced as a hole: nothing is measured in it.
  core::Silhouette outline = SquareOutline();
  core::Contour hole;
  hole.points = {{0.015, -0.03}, {0.015, 0.03}, {0.025, 0.03}, {0.025, -0.03}};  // clockwise
  outline.contours.push_back(hole);
  int in_hole = 0;
  const HeightReading height = [&](const Eigen::Vector2d& p) -> std::optional<double> {
    if (!InSquare(p, 0.04)) return 0.0;
    if (std::abs(p.x() - 0.02) < 0.004) {
      ++in_hole;
      return 0.0;
    }
    return 0.05;
  };
  EXPECT_EQ(GapToContacts(outline, kOrigin, AcrossX(), kDz, 0.003, height), "");
  EXPECT_EQ(in_hole, 0);
}

TEST(PalmObstructionTest, ClearFootprintPasses) {
  const GripperDef gripper;
  const HeightReading height = [](const Eigen::Vector2d& p) -> std::optional<double> {
    return InSquare(p, 0.04) ? 0.05 : 0.0;
  };
  // Tips 15 mm below the part's top: the palm's bottom is 45 mm above it.
  EXPECT_EQ(PalmObstruction(gripper, AcrossX(), 0.035, height), "");
}

TEST(PalmObstructionTest, NeighbourUnderThePalmRejects) {
  const GripperDef gripper;  // palm 4 x 14 cm: it spans x in [-0.07, 0.07] at this grasp
  const HeightReading height = [](const Eigen::Vector2d& p) -> std::optional<double> {
    if (InSquare(p, 0.04)) return 0.05;
    return p.x() > 0.068 ? 0.12 : 0.0;  // a part standing just inside the palm's reach
  };
  EXPECT_NE(PalmObstruction(gripper, AcrossX(), 0.035, height), "");
  // The same part beyond the footprint's margin is not in the way.
  const HeightReading beyond = [](const Eigen::Vector2d& p) -> std::optional<double> {
    if (InSquare(p, 0.04)) return 0.05;
    return p.x() > 0.08 ? 0.12 : 0.0;
  };
  EXPECT_EQ(PalmObstruction(gripper, AcrossX(), 0.035, beyond), "");
}

TEST(PalmObstructionTest, ReadingsFollowTheSpacing) {
  const GripperDef gripper;
  int readings = 0;
  const HeightReading count = [&readings](const Eigen::Vector2d&) -> std::optional<double> {
    ++readings;
    return 0.0;
  };
  ASSERT_EQ(PalmObstruction(gripper, AcrossX(), 0.035, count, 0.01), "");
  const int fine = readings;
  readings = 0;
  ASSERT_EQ(PalmObstruction(gripper, AcrossX(), 0.035, count, 0.02), "");
  // A 5 x 15 cm footprint: 6 x 16 points at 1 cm, 4 x 9 at 2 cm.
  EXPECT_EQ(fine, 6 * 16);
  EXPECT_EQ(readings, 4 * 9);
}

TEST(ReadingCacheTest, NearReusesAReadingWithinItsRadiusOnly) {
  int measured = 0;
  ReadingCache cache([&measured](const Eigen::Vector2d& p) -> std::optional<double> {
    ++measured;
    if (p.x() > 0.5) return std::nullopt;  // no return there
    return p.x();
  });
  EXPECT_DOUBLE_EQ(*cache.At({0.1, 0.0}), 0.1);
  EXPECT_DOUBLE_EQ(*cache.Near({0.103, 0.0}, 0.005), 0.1);  // the reading 3 mm away
  EXPECT_EQ(measured, 1);
  EXPECT_DOUBLE_EQ(*cache.Near({0.11, 0.0}, 0.005), 0.11);  // 1 cm away: a new reading
  EXPECT_EQ(measured, 2);
  // The nearest of two remembered readings, and a remembered "no return".
  EXPECT_DOUBLE_EQ(*cache.Near({0.108, 0.0}, 0.01), 0.11);
  EXPECT_FALSE(cache.At({0.6, 0.0}).has_value());
  EXPECT_FALSE(cache.Within(0.01)({0.605, 0.0}).has_value());
  EXPECT_EQ(measured, 3);
  // At always measures, even where a reading exists.
  EXPECT_DOUBLE_EQ(*cache.At({0.1, 0.0}), 0.1);
  EXPECT_EQ(measured, 4);
}

TEST(ReadingCacheTest, NewReadingsCountForTheCheckCharged) {
  ReadingCache cache([](const Eigen::Vector2d& p) -> std::optional<double> { return p.x(); });
  cache.Remember({0.0, 0.0}, 0.0);  // the trace's: not counted
  cache.Charge(ReadingPurpose::kLanding);
  cache.Near({0.001, 0.0}, 0.005);  // reuses the trace's reading
  cache.Near({0.1, 0.0}, 0.005);
  cache.Charge(ReadingPurpose::kPalm);
  cache.Near({0.102, 0.0}, 0.005);  // reuses the landing reading
  cache.Near({0.2, 0.0}, 0.005);
  cache.Near({0.3, 0.0}, 0.005);
  cache.Charge(ReadingPurpose::kContacts);
  cache.At({0.3, 0.0});  // At always measures
  EXPECT_EQ(cache.measured().heights, 0);
  EXPECT_EQ(cache.measured().landing, 1);
  EXPECT_EQ(cache.measured().palm, 2);
  EXPECT_EQ(cache.measured().contacts, 1);
  // The sensor's other readings are the lift check's.
  const PointsByCheck points = ReadingsByCheck(cache, 10);
  EXPECT_EQ(points.lift, 6);
  EXPECT_EQ(points.Total(), 10);
}

TEST(ReadingCacheTest, ReadingsWhereNotReusableAreMeasuredButNotOffered) {
  int measured = 0;
  // Readings at x < 0 (say, next to an edge) may not stand for other points.
  ReadingCache cache(
      [&measured](const Eigen::Vector2d& p) -> std::optional<double> {
        ++measured;
        return p.x();
      },
      [](const Eigen::Vector2d& p) { return p.x() >= 0.0; });
  cache.Remember({-0.001, 0.0}, 0.5);  // a trace reading there is dropped
  EXPECT_DOUBLE_EQ(*cache.Near({-0.002, 0.0}, 0.005), -0.002);
  EXPECT_EQ(measured, 1);
  EXPECT_DOUBLE_EQ(*cache.Near({-0.003, 0.0}, 0.005), -0.003);  // not the one just taken
  EXPECT_EQ(measured, 2);
  cache.Remember({0.001, 0.0}, 0.25);
  EXPECT_DOUBLE_EQ(*cache.Near({0.002, 0.0}, 0.005), 0.25);
  EXPECT_EQ(measured, 2);
}

}  // namespace
}  // namespace binpick::sim
