#include "core/planner/ranking.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"

namespace binpick::core {
namespace {

Silhouette Bar() {  // 0.1 x 0.02 bar along x
  Silhouette s;
  s.contours.push_back({{{0, 0}, {0.1, 0}, {0.1, 0.02}, {0, 0.02}}, true});
  return NormalizeSilhouette(s);
}

TEST(RankingTest, RegistryHasTheBuiltInsAndRejectsUnknownNames) {
  for (const char* name : {"paper", "tolerance", "centroid", "inertia"}) {
    EXPECT_EQ(FindCriterion(name).name, name);
    EXPECT_FALSE(FindCriterion(name).description.empty());
  }
  try {
    FindCriterion("best");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'best'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("paper"), std::string::npos);
  }
  RegisterCriterion({"narrowest", "smallest aperture first",
                     [](const Grasp& g, const RankingContext&) { return -g.aperture; }});
  EXPECT_EQ(FindCriterion("narrowest").name, "narrowest");
  EXPECT_THROW(RegisterCriterion({"paper", "dup", nullptr}), InputError);
}

TEST(RankingTest, InertiaPrefersClosingAcrossTheLongAxis) {
  // The bar's two trapezoids: closing across its width (w 0.02, theta 0) beats closing
  // along its length (w 0.1). The anisotropy of a 5:1 bar is (25 - 1) / (25 + 1).
  const Silhouette s = Bar();
  Grasper g;
  auto grasps = FindGrasps(s, g);
  ASSERT_EQ(grasps.size(), 2u);
  const RankingContext context(s, g);
  EXPECT_NEAR(context.anisotropy, 24.0 / 26.0, 1e-9);
  RankGrasps(FindCriterion("inertia"), context, &grasps);
  EXPECT_NEAR(grasps[0].aperture, 0.02, 1e-12);
  EXPECT_NEAR(grasps[0].score, 1.0, 1e-12);
  EXPECT_NEAR(grasps[1].score, 1.0 - 24.0 / 26.0, 1e-9);
  // Centroid: both grasps are centred on the centroid.
  RankGrasps(FindCriterion("centroid"), context, &grasps);
  EXPECT_NEAR(grasps[0].score, 1.0, 1e-9);
  EXPECT_NEAR(grasps[1].score, 1.0, 1e-9);
}

TEST(RankingTest, ToleranceIsLambdaTPlusMuDThetaPlusNuDDelta) {
  const Silhouette s = Bar();
  Grasper g;
  RankingWeights w;
  w.lambda = 2.0;
  w.nu = 0.5;
  const RankingContext context(s, g, w);
  Grasp grasp;
  grasp.type = GraspType::kTunnel;
  grasp.theta_range = {0.1, 0.3};
  grasp.delta_range = {0.0, 0.015};
  const double expected = 2.0 * w.type_score[3] + 1.0 * 0.2 + 0.5 * 0.5;
  EXPECT_NEAR(FindCriterion("tolerance").score(grasp, context), expected, 1e-12);
  // paper = tolerance + centroid + 0.5 * inertia.
  grasp.center = context.moments.centroid;
  grasp.theta = 0.0;
  EXPECT_NEAR(FindCriterion("paper").score(grasp, context), expected + 1.0 + 0.5, 1e-9);
}

}  // namespace
}  // namespace binpick::core
