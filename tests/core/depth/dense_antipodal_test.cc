#include "core/depth/dense_antipodal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/checks.h"
#include "core/depth/depth_image.h"
#include "core/errors.h"

namespace binpick::core {
namespace {

// A camera 1.6 m above the floor looking straight down (the default depth camera).
DepthImage Floor(int width = 640, int height = 480) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X_WC.translation() = Eigen::Vector3d(0, 0, 1.6);
  const double f = 525.0 * width / 640.0;
  DepthImage im =
      MakeDepthImage({width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1)}, X_WC);
  for (double& z : im.depth) z = 1.6;
  return im;
}

// Adds a box of size (a, b) x height on the floor, centred at c, turned by yaw (its top
// face only: the camera looks straight down).
void AddBox(DepthImage* im, const Eigen::Vector2d& c, double a, double b, double height,
            double yaw) {
  const Eigen::Vector2d ea(std::cos(yaw), std::sin(yaw)), eb(-std::sin(yaw), std::cos(yaw));
  for (int v = 0; v < im->height(); ++v) {
    for (int u = 0; u < im->width(); ++u) {
      const Eigen::Vector3d p = im->PointW(u, v, 1.6 - height);  // on the top's plane
      const Eigen::Vector2d r = p.head<2>() - c;
      if (std::abs(r.dot(ea)) <= 0.5 * a && std::abs(r.dot(eb)) <= 0.5 * b) {
        im->At(u, v) = std::min(im->At(u, v), 1.6 - height);
      }
    }
  }
}

double AxisAngle(double theta_closing_a, double theta_b) {
  double d = std::fmod(std::abs(theta_closing_a - theta_b), kPi);
  return std::min(d, kPi - d);
}

TEST(DenseAntipodalTest, FindsTheObviousGraspOnABox) {
  DepthImage im = Floor();
  const Eigen::Vector2d c(0.05, -0.02);
  const double yaw = 30.0 * kPi / 180.0;
  AddBox(&im, c, 0.06, 0.04, 0.03, yaw);
  DenseAntipodalParams p;
  DenseAntipodalStats stats;
  const std::vector<DenseGrasp> grasps = PlanDenseAntipodal(im, p, 5, &stats);
  ASSERT_FALSE(grasps.empty());
  EXPECT_GT(stats.edge_pixels, 40);  // the top's outline: about 66 pixels
  EXPECT_GT(stats.antipodal_pairs, 0);
  const DenseGrasp& g = grasps.front();
  // Centre on the box's top, fingertips insertion_depth below it.
  const Eigen::Vector2d r = g.center_W.head<2>() - c;
  EXPECT_LE(std::abs(r.dot(Eigen::Vector2d(std::cos(yaw), std::sin(yaw)))), 0.03);
  EXPECT_LE(std::abs(r.dot(Eigen::Vector2d(-std::sin(yaw), std::cos(yaw)))), 0.02);
  EXPECT_NEAR(g.center_W.z(), 0.03 - p.insertion_depth, 0.004);
  EXPECT_NEAR(g.top_z, 0.03, 0.002);
  // Closing along one of the box's axes, the width being that side's.
  const double closing = g.theta + 0.5 * kPi;
  const bool across_b = AxisAngle(closing, yaw + 0.5 * kPi) < 0.15;
  const bool across_a = AxisAngle(closing, yaw) < 0.15;
  EXPECT_TRUE(across_a || across_b) << "theta " << g.theta;
  EXPECT_NEAR(g.opening, across_b ? 0.04 : 0.06, 0.006);
  EXPECT_GE(g.robustness, 0.5);
  for (const DenseGrasp& h : grasps) {
    EXPECT_GE(h.robustness, 0.0);
    EXPECT_LE(h.robustness, 1.0);
    EXPECT_LE(h.robustness, g.robustness);
  }
  // Deterministic from the seed.
  const std::vector<DenseGrasp> again = PlanDenseAntipodal(im, p, 5);
  ASSERT_EQ(again.size(), grasps.size());
  for (size_t i = 0; i < grasps.size(); ++i) {
    EXPECT_EQ(again[i].center_W, grasps[i].center_W);
    EXPECT_EQ(again[i].theta, grasps[i].theta);
  }
}

TEST(DenseAntipodalTest, NoGraspOnAFlatFloor) {
  DenseAntipodalStats stats;
  EXPECT_TRUE(PlanDenseAntipodal(Floor(), DenseAntipodalParams(), 1, &stats).empty());
  EXPECT_EQ(stats.edge_pixels, 0);
}

TEST(DenseAntipodalTest, NoGraspOnABoxWiderThanTheGripper) {
  DepthImage im = Floor();
  AddBox(&im, Eigen::Vector2d(0, 0), 0.16, 0.14, 0.05, 0.2);
  EXPECT_TRUE(PlanDenseAntipodal(im, DenseAntipodalParams(), 1).empty());
}

TEST(DenseAntipodalTest, NoGraspWhenANeighbourLeavesNoRoomForAFinger) {
  // Two boxes 5 mm apart along the grasp axis: the finger cannot come down between them
  // across that axis; along the other axis the 6 cm side stays graspable.
  DepthImage im = Floor();
  AddBox(&im, Eigen::Vector2d(0, 0), 0.06, 0.04, 0.03, 0.0);
  AddBox(&im, Eigen::Vector2d(0, 0.045), 0.06, 0.04, 0.03, 0.0);
  AddBox(&im, Eigen::Vector2d(0, -0.045), 0.06, 0.04, 0.03, 0.0);
  const std::vector<DenseGrasp> grasps = PlanDenseAntipodal(im, DenseAntipodalParams(), 3);
  for (const DenseGrasp& g : grasps) {
    // Closing along y would put a finger into a 5 mm gap: never.
    EXPECT_GT(AxisAngle(g.theta + 0.5 * kPi, 0.5 * kPi), 0.3) << g.theta;
  }
}

TEST(DenseAntipodalTest, MissingReturnsAreFilledFromTheNearSide) {
  DepthImage im = Floor();
  AddBox(&im, Eigen::Vector2d(0, 0), 0.06, 0.04, 0.03, 0.0);
  // Knock out every third pixel: the box must still be found.
  for (size_t i = 0; i < im.depth.size(); i += 3) im.depth[i] = 0.0;
  EXPECT_FALSE(PlanDenseAntipodal(im, DenseAntipodalParams(), 2).empty());
}

TEST(DenseAntipodalTest, RejectsBadParameters) {
  DenseAntipodalParams p;
  p.max_opening = 0.0;
  EXPECT_THROW(PlanDenseAntipodal(Floor(8, 8), p, 1), InputError);
  p = DenseAntipodalParams();
  p.friction = std::nan("");
  EXPECT_THROW(PlanDenseAntipodal(Floor(8, 8), p, 1), InputError);
}

}  // namespace
}  // namespace binpick::core
