#include "sim/pick/lift_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

namespace binpick::sim {
namespace {

using core::BreakpointResult;
using core::MeasurementKind;
using core::MeasurementRecord;

// A 20 x 20 cm part's outline centred on the origin, counter-clockwise.
core::Silhouette Square(double half) {
  core::Contour c;
  c.closed = true;
  c.points = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  return core::Silhouette{{c}};
}

MeasurementRecord Reading(double x, double y, std::optional<double> z) {
  MeasurementRecord m;
  m.target_W = {x, y};
  if (z) m.p_WS = core::Vec3(x, y, *z);
  m.kind = MeasurementKind::kMarch;
  return m;
}

// The hand over (0.05, 0), fingers along x: palm 2 x 14 cm.
const HandFootprint kHand{{0.05, 0.0}, 0.0, {0.02, 0.07}};

TEST(LiftCheckTest, TheFootprintIsTheRotatedRectangleGrownByTheMargin) {
  EXPECT_TRUE(kHand.Covers({0.05, 0.0}, 0.0));
  EXPECT_TRUE(kHand.Covers({0.069, 0.069}, 0.0));
  EXPECT_FALSE(kHand.Covers({0.075, 0.0}, 0.0));
  EXPECT_TRUE(kHand.Covers({0.075, 0.0}, 0.01));
  // Fingers along y: the palm's long side (across the fingers) lies along x.
  const HandFootprint turned{{0.0, 0.0}, 0.5 * M_PI, {0.02, 0.07}};
  EXPECT_TRUE(turned.Covers({0.06, 0.0}, 0.0));
  EXPECT_FALSE(turned.Covers({0.0, 0.06}, 0.0));
}

TEST(LiftCheckTest, TheProbesAreTheTopReadingsNearestTheOriginOutsideTheHand) {
  BreakpointResult search;
  search.origin_W = {0.0, 0.0, 0.10};
  search.trace = {
      Reading(-0.01, 0.0, 0.10),     // 1 cm from the origin
      Reading(0.05, 0.01, 0.10),     // under the hand
      Reading(-0.03, 0.0, 0.05),     // far below the top: what lies beside the part
      Reading(0.0, -0.02, 0.095),    // 2 cm, a little lower: still the top
      Reading(-0.0985, 0.0, 0.10),   // 1.5 mm from the outline
      Reading(-0.02, 0.12, 0.10),    // outside the outline
      Reading(0.0, 0.04, std::nullopt),  // no return
      Reading(-0.01, 0.0, 0.101),    // the first spot again
      Reading(0.004, -0.023, 0.10),  // 5 mm from the second: closer than the spacing
      Reading(-0.05, -0.05, 0.10),   // 7.1 cm
      Reading(-0.09, -0.09, 0.10),   // 12.7 cm: beyond 8 cm
      Reading(-0.03, 0.03, 0.10),    // 4.2 cm
  };
  // The default keeps the two within 3 cm of the origin.
  EXPECT_EQ(SelectLiftProbes(search, Square(0.1), kHand, LiftProbeOptions{}).size(), 2u);
  LiftProbeOptions options;
  options.max_distance = 0.08;
  const std::vector<LiftProbe> probes =
      SelectLiftProbes(search, Square(0.1), kHand, options);
  ASSERT_EQ(probes.size(), 4u);
  EXPECT_EQ(probes[0].xy_W, Eigen::Vector2d(-0.01, 0.0));
  EXPECT_DOUBLE_EQ(probes[0].z_before, 0.10);
  EXPECT_EQ(probes[1].xy_W, Eigen::Vector2d(0.0, -0.02));
  EXPECT_EQ(probes[2].xy_W, Eigen::Vector2d(-0.03, 0.03));
  EXPECT_EQ(probes[3].xy_W, Eigen::Vector2d(-0.05, -0.05));
  // At most `count`, nearest first.
  options.count = 2;
  EXPECT_EQ(SelectLiftProbes(search, Square(0.1), kHand, options).size(), 2u);
  // An outline that bounds no area does not restrict the probes to its inside.
  core::Silhouette open = Square(0.1);
  open.contours[0].closed = false;
  open.contours[0].points.pop_back();  // the edge at y = 0.1 is gone
  options.count = 10;
  options.max_distance = 0.2;
  EXPECT_EQ(SelectLiftProbes(search, open, kHand, options).size(), 7u);
}

// The probes keep to the origin's side of the closed contours: outside them all when the
// outline's outer boundary stayed open round a closed hole, or when the contour that closed
// is a neighbour's traced beside the origin.
TEST(LiftCheckTest, TheProbesKeepToTheOriginsSideOfTheClosedContours) {
  BreakpointResult search;
  search.origin_W = {0.0, 0.0, 0.10};
  search.trace = {
      Reading(-0.01, 0.0, 0.10),   // beside the origin
      Reading(0.0, -0.02, 0.10),   // beside the origin
      Reading(-0.02, 0.02, 0.10),  // in the closed contour
  };
  core::Contour closed;  // a bore, or a neighbour: around (-0.02, 0.02), not the origin
  closed.closed = true;
  closed.points = {{-0.03, 0.01}, {-0.01, 0.01}, {-0.01, 0.03}, {-0.03, 0.03}};
  core::Contour open;  // the outer boundary, run into the bin wall
  open.closed = false;
  open.points = {{0.08, 0.08}, {-0.08, 0.08}, {-0.08, -0.08}, {0.08, -0.08}};
  const core::Silhouette outline{{closed, open}};
  ASSERT_FALSE(core::SilhouetteContains(outline, {-0.01, 0.0}));
  const std::vector<LiftProbe> probes =
      SelectLiftProbes(search, outline, kHand, LiftProbeOptions{});
  ASSERT_EQ(probes.size(), 2u);
  EXPECT_EQ(probes[0].xy_W, Eigen::Vector2d(-0.01, 0.0));
  EXPECT_EQ(probes[1].xy_W, Eigen::Vector2d(0.0, -0.02));
}

TEST(LiftCheckTest, AProbeRoseLeftStayedOrMoved) {
  std::vector<LiftProbe> probes;
  for (int i = 0; i < 7; ++i) probes.push_back({{0.01 * i, 0.0}, 0.10});
  const std::map<int, std::optional<double>> after = {
      {0, 0.149},              // at least 0.8 of the 5 cm lift higher: rose fully
      {1, 0.126},              // at least half of it: rose
      {2, 0.02},               // as far lower: the part has gone from there: left
      {3, 0.124},              // a part lifted at one end pivots: moved
      {4, 0.0985},             // within the sensor's few mm: stayed
      {5, 0.085},              // a neighbour dragged down a little: moved
      {6, std::nullopt}};
  const LiftReading reading = ReadLift(probes, 0.05, [&](const Eigen::Vector2d& xy) {
    return after.at(static_cast<int>(std::lround(xy.x() * 100)));
  });
  EXPECT_EQ(reading.rose, 2);
  EXPECT_EQ(reading.rose_fully, 1);
  EXPECT_EQ(reading.left, 1);
  EXPECT_EQ(reading.stayed, 1);
  EXPECT_EQ(reading.moved, 2);
  EXPECT_EQ(reading.moved_up, 1);  // the pivoting one, not the dragged one
  EXPECT_EQ(reading.unread, 1);
  EXPECT_DOUBLE_EQ(reading.lift, 0.05);
}

TEST(LiftCheckTest, FewerThanHalfRisenPutsThePartBack) {
  // {rose, left, stayed, moved, unread, lift}
  EXPECT_EQ(JudgeLift({0, 0, 3, 0, 0, 0.05}), LiftVerdict::kPutBack);
  EXPECT_EQ(JudgeLift({1, 0, 0, 2, 1, 0.05}), LiftVerdict::kPutBack);
  EXPECT_EQ(JudgeLift({1, 0, 1, 0, 0, 0.05}), LiftVerdict::kHolds);  // half: not fewer
  // Gone from there: the part slid off the neighbour the hand lifted from under it.
  EXPECT_EQ(JudgeLift({0, 2, 1, 1, 0, 0.05}), LiftVerdict::kPutBack);
  EXPECT_EQ(JudgeLift({2, 4, 0, 0, 0, 0.05}), LiftVerdict::kPutBack);
  EXPECT_EQ(JudgeLift({3, 3, 0, 0, 0, 0.05}), LiftVerdict::kHolds);  // half rose
  EXPECT_EQ(JudgeLift({4, 0, 1, 1, 0, 0.05}), LiftVerdict::kHolds);
  // Too few readings to tell: the part is not put back.
  EXPECT_EQ(JudgeLift({0, 0, 1, 0, 5, 0.05}), LiftVerdict::kHolds);
  EXPECT_EQ(JudgeLift({0, 0, 0, 0, 0, 0.05}), LiftVerdict::kHolds);
  EXPECT_EQ(LiftCheckReason({1, 0, 3, 1, 0, 0.05}),
            "lift check: 1 of the 5 readings next to the origin rose with the hand "
            "(lifted 50 mm); put back");
  EXPECT_EQ(LiftCheckReason({1, 4, 0, 0, 0, 0.05}),
            "lift check: 1 of the 5 readings next to the origin rose with the hand, 4 fell "
            "away (lifted 50 mm); put back");
}

// Before the last look, probes that rose part of the way ask for another look higher up;
// at the last look, or with none risen, the verdict is the put-back.
TEST(LiftCheckTest, PartlyRisenProbesAskForAnotherLook) {
  LiftReading pivoting{0, 0, 1, 3, 0, 0.05};
  pivoting.moved_up = 3;
  EXPECT_EQ(JudgeLift(pivoting, /*last_look=*/false), LiftVerdict::kLookAgain);
  EXPECT_EQ(JudgeLift(pivoting, /*last_look=*/true), LiftVerdict::kPutBack);
  EXPECT_EQ(JudgeLift(pivoting), LiftVerdict::kPutBack);
  LiftReading dragged_down{0, 0, 1, 3, 0, 0.05};  // moved, none of them up
  EXPECT_EQ(JudgeLift(dragged_down, false), LiftVerdict::kPutBack);
  LiftReading stayed{0, 0, 4, 0, 0, 0.05};
  EXPECT_EQ(JudgeLift(stayed, false), LiftVerdict::kPutBack);
  LiftReading risen{3, 0, 0, 1, 0, 0.05};
  risen.moved_up = 1;
  risen.rose_fully = 2;
  EXPECT_EQ(JudgeLift(risen, false), LiftVerdict::kHolds);
}

// Probes that rose, most of them by less than 0.8 of the lift, may be a part riding on the
// neighbour the hand lifted: another look before the last, held at the last.
TEST(LiftCheckTest, ProbesRisenOnlyPartOfTheWayAreReadAgain) {
  LiftReading riding{4, 0, 0, 0, 0, 0.05};
  riding.rose_fully = 1;
  EXPECT_EQ(JudgeLift(riding, /*last_look=*/false), LiftVerdict::kLookAgain);
  EXPECT_EQ(JudgeLift(riding, /*last_look=*/true), LiftVerdict::kHolds);
  riding.rose_fully = 2;  // half rose fully
  EXPECT_EQ(JudgeLift(riding, false), LiftVerdict::kHolds);
}

// The hand lifted what the part at the origin lay on: the lower probes, on that, rose;
// the highest, on the part, sank as it slid off. Most of them sinking puts it back.
TEST(LiftCheckTest, TheHighestProbesSinkingPutsThePartBack) {
  const std::vector<LiftProbe> probes = {{{0.00, 0.0}, 0.033}, {{0.01, 0.0}, 0.037},
                                         {{0.02, 0.0}, 0.031}, {{0.03, 0.0}, 0.017},
                                         {{0.04, 0.0}, 0.015}, {{0.05, 0.0}, 0.019}};
  const std::vector<double> change = {-0.016, -0.036, -0.012, 0.054, 0.052, 0.052};
  const auto lifted = [&](const Eigen::Vector2d& xy) -> std::optional<double> {
    const auto i = static_cast<size_t>(std::lround(xy.x() * 100));
    return probes[i].z_before + change[i];
  };
  const LiftReading reading = ReadLift(probes, 0.05, lifted);
  EXPECT_EQ(reading.rose, 3);  // half rose: the count alone would hold
  EXPECT_EQ(reading.top_read, 2);  // 0.037 and 0.033 lie within 5 mm of the highest
  EXPECT_EQ(reading.top_sank, 2);
  EXPECT_EQ(JudgeLift(reading), LiftVerdict::kPutBack);
  EXPECT_EQ(JudgeLift(reading, /*last_look=*/false), LiftVerdict::kPutBack);
  EXPECT_EQ(LiftCheckReason(reading),
            "lift check: 3 of the 6 readings next to the origin rose with the hand, 1 fell "
            "away, 2 of the 2 highest sank (lifted 50 mm); put back");
  // One of several top readings sinking (a neighbour's edge nudged) is not enough.
  LiftReading nudged{5, 0, 0, 1, 0, 0.05};
  nudged.rose_fully = 5;
  nudged.top_read = 5;
  nudged.top_sank = 1;
  EXPECT_EQ(JudgeLift(nudged), LiftVerdict::kHolds);
  // Half is no majority: one of two top readings sank while the other rose.
  LiftReading split{1, 0, 0, 1, 0, 0.05};
  split.rose_fully = 1;
  split.top_read = 2;
  split.top_sank = 1;
  EXPECT_EQ(JudgeLift(split), LiftVerdict::kHolds);
  // A single top reading tells nothing on its own.
  nudged.top_read = 1;
  EXPECT_EQ(JudgeLift(nudged), LiftVerdict::kHolds);
}

TEST(LiftCheckTest, NoProbesWhenTheHandHidesTheOrigin) {
  BreakpointResult search;
  search.origin_W = {0.05, 0.0, 0.10};  // under kHand
  search.trace = {Reading(-0.01, 0.0, 0.10), Reading(-0.02, 0.02, 0.10)};
  EXPECT_TRUE(SelectLiftProbes(search, Square(0.1), kHand, LiftProbeOptions{}).empty());
}

}  // namespace
}  // namespace binpick::sim
