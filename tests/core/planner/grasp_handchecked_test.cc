// Hand-checked grasps: a rectangle, an equilateral triangle, an L, a U and a ring. Each
// expected grasp below is derived by hand (see the comments); the analytic planner must
// list exactly these, and the numeric oracle must agree that each is a local minimum of
// the aperture with that value, and find no strict minimum outside them (apart from
// vertex-versus-bridged-notch minima, which are not one of the paper's four types).
//
// Delta ranges are the flat valleys: every lateral position where both jaws rest on their
// contacts as the finger rule asks and no jaw collides. Each shape is checked under the
// paper's rule (the default: a jaw on an edge at least as long lies wholly on it, an edge
// shorter than the jaw wholly under it, |delta - d| <= |l - L| / 2) and under the
// overhanging model with min_jaw_overlap = 0 (the planner's rule before 0.2.0: partly off
// an edge is fine, up to where a jaw end just touches a corner).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "tests/support/aperture_oracle.h"
#include "tests/support/test_polygons.h"

namespace binpick::core::oracle {
namespace {

using test_support::ClosedPolygon;
using test_support::MakeGrasper;

constexpr double kTol = 1e-9;

struct Expected {
  GraspType type;
  double theta;  ///< modulo pi
  Vec2 center;
  double aperture;
  Vec2 range_a, range_b;  ///< grasp centre at the two ends of delta_range (any order)
};

// The overhanging model: any positive overlap of a jaw with its edge.
Grasper Overhanging(Grasper g) {
  g.min_jaw_overlap = 0.0;
  return g;
}

double AngleModPi(double a, double b) {
  double x = std::fmod(a - b, M_PI);
  if (x < 0) x += M_PI;
  return std::min(x, M_PI - x);
}

std::string Describe(const Grasp& g) {
  std::ostringstream out;
  out.precision(10);
  out << GraspTypeName(g.type) << " theta=" << g.theta << " center=(" << g.center.x() << ","
      << g.center.y() << ") aperture=" << g.aperture << " delta=[" << g.delta_range.lo << ","
      << g.delta_range.hi << "]";
  return out.str();
}

// The planner's grasps against the hand-derived list, then against the oracle.
void CheckGrasps(const Silhouette& silhouette, const Grasper& grasper,
                 const std::vector<Expected>& expected) {
  const std::vector<Grasp> grasps = FindGrasps(NormalizeSilhouette(silhouette), grasper);
  std::string listing;
  for (const Grasp& g : grasps) listing += "\n  " + Describe(g);
  ASSERT_EQ(grasps.size(), expected.size()) << listing;
  std::vector<bool> used(grasps.size(), false);
  for (const Expected& e : expected) {
    bool found = false;
    for (size_t k = 0; k < grasps.size() && !found; ++k) {
      const Grasp& g = grasps[k];
      if (used[k] || AngleModPi(g.theta, e.theta) > kTol || (g.center - e.center).norm() > kTol ||
          std::abs(g.aperture - e.aperture) > kTol) {
        continue;
      }
      found = used[k] = true;
      EXPECT_EQ(g.type, e.type) << Describe(g);
      EXPECT_NEAR(g.theta_range.Width(), 0.0, kTol) << Describe(g);  // S flush, mu = 0
      const Vec2 u = Direction(g.theta);
      const Vec2 a = g.center + (g.delta_range.lo - g.delta) * u;
      const Vec2 b = g.center + (g.delta_range.hi - g.delta) * u;
      const bool same = ((a - e.range_a).norm() <= kTol && (b - e.range_b).norm() <= kTol) ||
                        ((a - e.range_b).norm() <= kTol && (b - e.range_a).norm() <= kTol);
      EXPECT_TRUE(same) << Describe(g) << " range ends (" << a.x() << "," << a.y() << ") (" << b.x()
                        << "," << b.y() << ")";
    }
    EXPECT_TRUE(found) << "missing " << GraspTypeName(e.type) << " theta=" << e.theta << " center=("
                       << e.center.x() << "," << e.center.y() << ") aperture=" << e.aperture
                       << listing;
  }

  // The oracle: every grasp is a local minimum of w with its aperture...
  const ApertureOracle oracle(silhouette, grasper);
  for (const Grasp& g : grasps) {
    const double mid = g.center.dot(LeftNormal(g.theta));
    const LocalMinimumCheck check =
        oracle.CheckLocalMinimum(g.theta, g.delta, mid - 0.5 * g.aperture, mid + 0.5 * g.aperture);
    EXPECT_TRUE(check.is_local_minimum) << Describe(g) << ": " << check.Describe();
    EXPECT_NEAR(check.w, g.aperture, kTol) << Describe(g);
  }
  // ... and every strict grid minimum is one of them (or a vertex opposite a bridged notch).
  const GridResult grid = oracle.GridMinima({});
  for (const GridMinimum& m : grid.strict_minima) {
    bool covered = false;
    for (const Grasp& g : grasps) {
      covered = covered || (AngleModPi(m.theta, g.theta) <= 2 * grid.theta_step &&
                            (m.center - g.center).norm() <= 4 * grid.delta_step + 0.01);
    }
    if (covered) continue;
    const GridMinimum r = oracle.Refine(m, grid.theta_step, grid.delta_step);
    const ContactKind k1 = oracle.ClassifyContact(r.theta, r.delta, 1, r.t1, 1e-8);
    const ContactKind k2 = oracle.ClassifyContact(r.theta, r.delta, 2, r.t2, 1e-8);
    const bool vertex_bridge = (k1 == ContactKind::kVertex && k2 == ContactKind::kBridge) ||
                               (k1 == ContactKind::kBridge && k2 == ContactKind::kVertex);
    EXPECT_TRUE(vertex_bridge) << "strict minimum theta=" << r.theta << " w=" << r.w << " center=("
                               << r.center.x() << "," << r.center.y() << ") contacts "
                               << ContactKindName(k1) << "/" << ContactKindName(k2) << listing;
  }
}

TEST(GraspHandcheckedTest, Rectangle) {
  // 0.06 x 0.04 about the origin, L = 0.03. Jaws flush on the long sides: w = 0.04 with
  // both jaws on the edges, |delta| <= (0.06 - L)/2. On the short sides: w = 0.06,
  // |delta| <= (0.04 - L)/2. Corners are never V contacts: at theta = 0 the opposite
  // finger is flush on the next edge. So two trapezoids.
  CheckGrasps(ClosedPolygon({{-0.03, -0.02}, {0.03, -0.02}, {0.03, 0.02}, {-0.03, 0.02}}),
              MakeGrasper(0.03, 0.01, 0.12),
              {{GraspType::kTrapezoid, 0.0, {0, 0}, 0.04, {-0.015, 0}, {0.015, 0}},
               {GraspType::kTrapezoid, M_PI / 2, {0, 0}, 0.06, {0, -0.005}, {0, 0.005}}});
}

TEST(GraspHandcheckedTest, RectangleOverhanging) {
  // Overhanging: w = 0.04 while the strip meets the long edges, |delta| <= 0.03 + L/2; on
  // the short sides |delta| <= 0.02 + L/2.
  CheckGrasps(ClosedPolygon({{-0.03, -0.02}, {0.03, -0.02}, {0.03, 0.02}, {-0.03, 0.02}}),
              Overhanging(MakeGrasper(0.03, 0.01, 0.12)),
              {{GraspType::kTrapezoid, 0.0, {0, 0}, 0.04, {-0.045, 0}, {0.045, 0}},
               {GraspType::kTrapezoid, M_PI / 2, {0, 0}, 0.06, {0, -0.035}, {0, 0.035}}});
}

// One triangle grasp per side of an equilateral triangle of side s, L = 0.03, with
// |delta - d| <= half (d the side's midpoint, over which the opposite vertex lies).
std::vector<Expected> TriangleGrasps(double s, double half) {
  const double h = s * std::sqrt(3.0) / 2;
  const Vec2 centroid(s / 2, h / 3);
  std::vector<Expected> expected;
  for (int k = 0; k < 3; ++k) {
    const double turn = 2 * M_PI * k / 3;
    const auto rotate = [&](const Vec2& p) {
      const Vec2 d = p - centroid;
      return Vec2(centroid + d.x() * Direction(turn) + d.y() * LeftNormal(turn));
    };
    expected.push_back({GraspType::kTriangle, turn, rotate({s / 2, h / 2}), h,
                        rotate({s / 2 - half, h / 2}), rotate({s / 2 + half, h / 2})});
  }
  return expected;
}

TEST(GraspHandcheckedTest, EquilateralTriangle) {
  // Side s = 0.05, height h = s sqrt(3)/2. Finger 1 flush on a side, its jaw wholly on it
  // (|delta - d| <= (s - L)/2 = 0.01), finger 2 on the opposite vertex, which projects on
  // the side's midpoint d and so lies under the jaw: w = h. One triangle per side, the
  // others by rotations of 2pi/3 about the centroid.
  const double s = 0.05, h = s * std::sqrt(3.0) / 2;
  CheckGrasps(ClosedPolygon({{0, 0}, {s, 0}, {s / 2, h}}), MakeGrasper(0.03, 0.01, 0.12),
              TriangleGrasps(s, 0.01));
}

TEST(GraspHandcheckedTest, EquilateralTriangleOverhanging) {
  // Overhanging: w = h while the vertex is in the strip and over the part of the side
  // under the jaw: |delta - d| <= L/2 = 0.015.
  const double s = 0.05, h = s * std::sqrt(3.0) / 2;
  CheckGrasps(ClosedPolygon({{0, 0}, {s, 0}, {s / 2, h}}),
              Overhanging(MakeGrasper(0.03, 0.01, 0.12)), TriangleGrasps(s, 0.015));
}

TEST(GraspHandcheckedTest, LShape) {
  // Arms 0.03 wide, 0.08 long: (0,0) (0.08,0) (0.08,0.03) (0.03,0.03) (0.03,0.08) (0,0.08),
  // L = 0.02. Across each arm (w = 0.03): the inner jaw lies on the inner edge (0.03..0.08
  // along the arm: centre 0.04..0.07), the outer one on the outer edge (0..0.08: centre
  // 0.01..0.07): centre 0.04..0.07. Along the arms' ends (w = 0.08): the bottom edge
  // against the vertical arm's top (0 <= x <= 0.03): centre x in 0.01..0.02, and the left
  // edge against the horizontal arm's end: y in 0.01..0.02.
  CheckGrasps(
      ClosedPolygon({{0, 0}, {0.08, 0}, {0.08, 0.03}, {0.03, 0.03}, {0.03, 0.08}, {0, 0.08}}),
      MakeGrasper(0.02, 0.005, 0.12),
      {{GraspType::kTrapezoid, 0.0, {0.055, 0.015}, 0.03, {0.04, 0.015}, {0.07, 0.015}},
       {GraspType::kTrapezoid, M_PI / 2, {0.015, 0.055}, 0.03, {0.015, 0.04}, {0.015, 0.07}},
       {GraspType::kTrapezoid, 0.0, {0.015, 0.04}, 0.08, {0.01, 0.04}, {0.02, 0.04}},
       {GraspType::kTrapezoid, M_PI / 2, {0.04, 0.015}, 0.08, {0.04, 0.01}, {0.04, 0.02}}});
}

TEST(GraspHandcheckedTest, LShapeOverhanging) {
  // Overhanging. Arms 0.03 wide, 0.08 long: (0,0) (0.08,0) (0.08,0.03) (0.03,0.03) (0.03,0.08)
  // (0,0.08), L = 0.02. Across each arm (w = 0.03): the inner finger must clear the other arm (jaw
  // start >= 0.03, centre >= 0.04) and touch the inner edge (centre <= 0.08 + L/2): centre
  // 0.04..0.09 along the arm. Along the arms' ends (w = 0.08): bottom edge against the vertical
  // arm's top (0 <= x <= 0.03): centre x in -0.01..0.04, and the left edge against the horizontal
  // arm's end: y in -0.01..0.04.
  CheckGrasps(
      ClosedPolygon({{0, 0}, {0.08, 0}, {0.08, 0.03}, {0.03, 0.03}, {0.03, 0.08}, {0, 0.08}}),
      Overhanging(MakeGrasper(0.02, 0.005, 0.12)),
      {{GraspType::kTrapezoid, 0.0, {0.065, 0.015}, 0.03, {0.04, 0.015}, {0.09, 0.015}},
       {GraspType::kTrapezoid, M_PI / 2, {0.015, 0.065}, 0.03, {0.015, 0.04}, {0.015, 0.09}},
       {GraspType::kTrapezoid, 0.0, {0.015, 0.04}, 0.08, {-0.01, 0.04}, {0.04, 0.04}},
       {GraspType::kTrapezoid, M_PI / 2, {0.04, 0.015}, 0.08, {0.04, -0.01}, {0.04, 0.04}}});
}

// 0.09 x 0.06 with a slot 0.03 wide and 0.04 deep from the top.
Silhouette UShape() {
  return ClosedPolygon({{0, 0},
                        {0.09, 0},
                        {0.09, 0.06},
                        {0.06, 0.06},
                        {0.06, 0.02},
                        {0.03, 0.02},
                        {0.03, 0.06},
                        {0, 0.06}});
}

TEST(GraspHandcheckedTest, UShape) {
  // 0.09 x 0.06 with a slot 0.03 wide and 0.04 deep from the top: prongs 0 <= x <= 0.03 and
  // 0.06 <= x <= 0.09, slot bottom at y = 0.02. L = 0.02, fingers 0.005 thick (one fits in
  // the slot). Across a prong (w = 0.03, one finger in the slot): its jaw on the slot wall
  // (0.02..0.06: centre y 0.03..0.05), the other on the outer side (0..0.06: 0.01..0.05):
  // y in 0.03..0.05. Across the whole U (w = 0.09): y in 0.01..0.05. Bottom against a prong
  // top (w = 0.06): the jaw on that 3 cm top, x in 0.01..0.02 or 0.07..0.08. Bottom
  // against the slot bottom (w = 0.02, a finger down the slot, its jaw on the slot bottom
  // and between the walls): x in 0.04..0.05. The slot walls face each other across free
  // space: no grasp.
  CheckGrasps(UShape(), MakeGrasper(0.02, 0.005, 0.12),
              {{GraspType::kTrapezoid, M_PI / 2, {0.015, 0.04}, 0.03, {0.015, 0.03}, {0.015, 0.05}},
               {GraspType::kTrapezoid, M_PI / 2, {0.075, 0.04}, 0.03, {0.075, 0.03}, {0.075, 0.05}},
               {GraspType::kTrapezoid, M_PI / 2, {0.045, 0.03}, 0.09, {0.045, 0.01}, {0.045, 0.05}},
               {GraspType::kTrapezoid, 0.0, {0.015, 0.03}, 0.06, {0.01, 0.03}, {0.02, 0.03}},
               {GraspType::kTrapezoid, 0.0, {0.075, 0.03}, 0.06, {0.07, 0.03}, {0.08, 0.03}},
               {GraspType::kTrapezoid, 0.0, {0.045, 0.01}, 0.02, {0.04, 0.01}, {0.05, 0.01}}});
}

TEST(GraspHandcheckedTest, UShapeOverhanging) {
  // Overhanging. 0.09 x 0.06 with a slot 0.03 wide and 0.04 deep from the top: prongs 0 <= x <=
  // 0.03 and 0.06 <= x <= 0.09, slot bottom at y = 0.02. L = 0.02, fingers 0.005 thick (one fits in
  // the slot). Across a prong (w = 0.03, one finger in the slot): its jaw clears the slot
  // bottom (centre y >= 0.02 + L/2) and may stick out above the U (y <= 0.06 + L/2): y in
  // 0.03..0.07. Across the whole U (w = 0.09): y in -0.01..0.07. Bottom against a prong top
  // (w = 0.06): the strip meets that top, x in -0.01..0.04 or 0.05..0.10 (in between it
  // lies in the slot, where a finger goes down to the slot bottom). Bottom against the slot
  // bottom (w = 0.02, a finger down the slot, its jaw between the walls): x in 0.04..0.05.
  // The slot walls face each other across free space: no grasp.
  CheckGrasps(
      UShape(), Overhanging(MakeGrasper(0.02, 0.005, 0.12)),
      {{GraspType::kTrapezoid, M_PI / 2, {0.015, 0.05}, 0.03, {0.015, 0.03}, {0.015, 0.07}},
       {GraspType::kTrapezoid, M_PI / 2, {0.075, 0.05}, 0.03, {0.075, 0.03}, {0.075, 0.07}},
       {GraspType::kTrapezoid, M_PI / 2, {0.045, 0.03}, 0.09, {0.045, -0.01}, {0.045, 0.07}},
       {GraspType::kTrapezoid, 0.0, {0.015, 0.03}, 0.06, {-0.01, 0.03}, {0.04, 0.03}},
       {GraspType::kTrapezoid, 0.0, {0.075, 0.03}, 0.06, {0.05, 0.03}, {0.10, 0.03}},
       {GraspType::kTrapezoid, 0.0, {0.045, 0.01}, 0.02, {0.04, 0.01}, {0.05, 0.01}}});
}

TEST(GraspHandcheckedTest, Ring) {
  // Square 0.08 with a centred square hole 0.04 (clockwise), L = 0.03, fingers 0.01 thick.
  // Across the ring (w = 0.08): both jaws on the outer sides, |delta| <= (0.08 - L)/2,
  // twice. Each of the four walls (w = 0.02) with one finger in the hole: its jaw on the
  // hole's side and between the hole's side walls, |delta| <= (0.04 - L)/2 = 0.005.
  Silhouette ring = ClosedPolygon({{-0.04, -0.04}, {0.04, -0.04}, {0.04, 0.04}, {-0.04, 0.04}});
  ring.contours.push_back({{{-0.02, -0.02}, {-0.02, 0.02}, {0.02, 0.02}, {0.02, -0.02}}, true});
  CheckGrasps(ring, MakeGrasper(0.03, 0.01, 0.12),
              {{GraspType::kTrapezoid, 0.0, {0, 0}, 0.08, {-0.025, 0}, {0.025, 0}},
               {GraspType::kTrapezoid, M_PI / 2, {0, 0}, 0.08, {0, -0.025}, {0, 0.025}},
               {GraspType::kTrapezoid, 0.0, {0, -0.03}, 0.02, {-0.005, -0.03}, {0.005, -0.03}},
               {GraspType::kTrapezoid, 0.0, {0, 0.03}, 0.02, {-0.005, 0.03}, {0.005, 0.03}},
               {GraspType::kTrapezoid, M_PI / 2, {-0.03, 0}, 0.02, {-0.03, -0.005}, {-0.03, 0.005}},
               {GraspType::kTrapezoid, M_PI / 2, {0.03, 0}, 0.02, {0.03, -0.005}, {0.03, 0.005}}});
}

TEST(GraspHandcheckedTest, RingOverhanging) {
  // Overhanging, the same ring. Across the ring (w = 0.08): while the strip meets it, |delta| <=
  // 0.04 + L/2, twice. Each of the four walls (w = 0.02) with one finger in the hole: its jaw
  // between the hole's side walls, |delta| <= 0.02 - L/2 = 0.005.
  Silhouette ring = ClosedPolygon({{-0.04, -0.04}, {0.04, -0.04}, {0.04, 0.04}, {-0.04, 0.04}});
  ring.contours.push_back({{{-0.02, -0.02}, {-0.02, 0.02}, {0.02, 0.02}, {0.02, -0.02}}, true});
  CheckGrasps(ring, Overhanging(MakeGrasper(0.03, 0.01, 0.12)),
              {{GraspType::kTrapezoid, 0.0, {0, 0}, 0.08, {-0.055, 0}, {0.055, 0}},
               {GraspType::kTrapezoid, M_PI / 2, {0, 0}, 0.08, {0, -0.055}, {0, 0.055}},
               {GraspType::kTrapezoid, 0.0, {0, -0.03}, 0.02, {-0.005, -0.03}, {0.005, -0.03}},
               {GraspType::kTrapezoid, 0.0, {0, 0.03}, 0.02, {-0.005, 0.03}, {0.005, 0.03}},
               {GraspType::kTrapezoid, M_PI / 2, {-0.03, 0}, 0.02, {-0.03, -0.005}, {-0.03, 0.005}},
               {GraspType::kTrapezoid, M_PI / 2, {0.03, 0}, 0.02, {0.03, -0.005}, {0.03, 0.005}}});
  // A finger thicker than the hole: only the two grasps across the ring remain.
  const std::vector<Grasp> thick =
      FindGrasps(NormalizeSilhouette(ring), MakeGrasper(0.03, 0.045, 0.12));
  ASSERT_EQ(thick.size(), 2u);
  for (const Grasp& g : thick) EXPECT_NEAR(g.aperture, 0.08, kTol);
}

}  // namespace
}  // namespace binpick::core::oracle
