// Hand computations for the literature criteria, and checks where criteria must agree.
#include "core/planner/criteria/criteria.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "core/planner/criteria/learned.h"
#include "core/planner/criteria/wrench_space.h"

namespace binpick::core {
namespace {

constexpr double kSide = 0.02;

Silhouette Square() {
  Silhouette s;
  const double h = 0.5 * kSide;
  s.contours.push_back({{{-h, -h}, {h, -h}, {h, h}, {-h, h}}, true});
  return NormalizeSilhouette(s);
}

Silhouette Bar() {  // 0.1 x 0.02 along x
  Silhouette s;
  s.contours.push_back({{{0, 0}, {0.1, 0}, {0.1, 0.02}, {0, 0.02}}, true});
  return NormalizeSilhouette(s);
}

// Point contacts at the middles of the bottom and top sides, closing along y (theta 0).
Grasp PointGrasp(double x_offset) {
  const double h = 0.5 * kSide;
  Grasp g;
  g.theta = 0.0;
  g.center = {x_offset, 0.0};
  g.aperture = kSide;
  g.contacts = {Segment2{{x_offset, -h}, {x_offset, -h}}, Segment2{{x_offset, h}, {x_offset, h}}};
  return g;
}

Grasper Pads(double mu) {
  Grasper g;
  g.friction = mu;
  return g;
}

TEST(CriteriaTest, EpsilonAndVolumeOfTheSymmetricTwoContactGraspOnASquare) {
  // Wrenches (+-mu, +-1, +-k mu) with an even number of minus signs, k = h / r_g =
  // sqrt(3/2): a tetrahedron whose four facets x/mu + y - z/(k mu) = 1 (and its mirror
  // images) lie at 1 / sqrt(1/mu^2 + 1 + 1/(k mu)^2); volume |det| / 6 = 8 k mu^2 / 3.
  const double mu = 0.5, k = std::sqrt(1.5);
  const RankingContext context(Square(), Pads(mu));
  EXPECT_NEAR(context.radius_of_gyration, kSide / std::sqrt(6.0), 1e-12);
  const Grasp g = PointGrasp(0.0);
  EXPECT_NEAR(EpsilonScore(g, context),
              1.0 / std::sqrt(1.0 / (mu * mu) + 1.0 + 1.0 / (k * mu * k * mu)), 1e-9);
  EXPECT_NEAR(VolumeScore(g, context), 8.0 * k * mu * mu / 3.0, 1e-9);
  EXPECT_NEAR(FindCriterion("epsilon").score(g, context), EpsilonScore(g, context), 0.0);
}

TEST(CriteriaTest, EpsilonGrowsWithFrictionAndFallsBackWhenThereIsNone) {
  const Grasp g = PointGrasp(0.0);
  const double low = EpsilonScore(g, RankingContext(Square(), Pads(0.3)));
  const double high = EpsilonScore(g, RankingContext(Square(), Pads(0.8)));
  EXPECT_LT(low, high);
  EXPECT_NEAR(EpsilonScore(g, RankingContext(Square(), Pads(0.0))),
              EpsilonScore(g, RankingContext(Square(), Pads(kFallbackFriction))), 0.0);
}

TEST(CriteriaTest, FlushContactsBeatPointContactsAndOffCentreLoses) {
  // The whole sides hold every point contact's wrenches and more.
  const RankingContext context(Square(), Pads(0.5));
  const double h = 0.5 * kSide;
  Grasp flush = PointGrasp(0.0);
  flush.contacts = {Segment2{{-h, -h}, {h, -h}}, Segment2{{-h, h}, {h, h}}};
  EXPECT_GT(EpsilonScore(flush, context), EpsilonScore(PointGrasp(0.0), context));
  EXPECT_GT(VolumeScore(flush, context), VolumeScore(PointGrasp(0.0), context));
  // Off the centroid, gravity's torque is harder to hold.
  EXPECT_LT(EpsilonScore(PointGrasp(0.6 * h), context), EpsilonScore(PointGrasp(0.0), context));
  EXPECT_LT(ComDistanceScore(PointGrasp(0.6 * h), context), 1.0);
  EXPECT_NEAR(ComDistanceScore(PointGrasp(0.6 * h), context),
              1.0 - 0.6 * h / context.radius_of_gyration, 1e-12);
}

TEST(CriteriaTest, OppositeSidesOfARectangleAreAntipodalAndThroughTheCentroid) {
  const Silhouette s = Bar();
  const Grasper pads = Pads(0.5);
  const auto grasps = FindGrasps(s, pads);
  ASSERT_EQ(grasps.size(), 2u);
  const RankingContext context(s, pads);
  for (const Grasp& g : grasps) {
    EXPECT_NEAR(AntipodalScore(g, context), 1.0, 1e-9);
    EXPECT_NEAR(ComDistanceScore(g, context), 1.0, 1e-9);  // distance 0
    EXPECT_GT(EpsilonScore(g, context), 0.0);
  }
}

TEST(CriteriaTest, TiltedContactLineIsLessAntipodal) {
  const RankingContext context(Square(), Pads(0.5));
  Grasp g = PointGrasp(0.0);
  g.contacts[1] = Segment2{{0.01, 0.01}, {0.01, 0.01}};  // contact line at 26.6 deg to n
  EXPECT_NEAR(AntipodalScore(g, context), 0.02 / std::hypot(0.01, 0.02), 1e-12);
}

TEST(CriteriaTest, RobustEpsilonWithoutPerturbationIsEpsilon) {
  RankingWeights still;
  still.robust_angle_sigma = 0.0;
  still.robust_centroid_sigma = 0.0;
  still.robust_silhouette_sigma = 0.0;
  const Silhouette s = Bar();
  const Grasper pads = Pads(0.5);
  const RankingContext context(s, pads, still);
  for (const Grasp& g : FindGrasps(s, pads)) {
    EXPECT_NEAR(RobustEpsilonScore(g, context), EpsilonScore(g, context), 1e-12);
  }
}

TEST(CriteriaTest, RobustEpsilonIsDeterministicPerSeedAndBelowTheNominal) {
  const Silhouette s = Square();
  RankingContext a(s, Pads(0.5)), b(s, Pads(0.5));
  const Grasp g = PointGrasp(0.0);
  a.seed = b.seed = RankingSeed(7, 3);
  EXPECT_EQ(RobustEpsilonScore(g, a), RobustEpsilonScore(g, b));
  b.seed = RankingSeed(7, 4);
  EXPECT_NE(RobustEpsilonScore(g, a), RobustEpsilonScore(g, b));
  EXPECT_NE(RankingSeed(7, 3), RankingSeed(8, 3));
  // The centred grasp is the best of its family: moving anything loses on average.
  EXPECT_LT(RobustEpsilonScore(g, a), EpsilonScore(g, a));
  EXPECT_GT(RobustEpsilonScore(g, a), 0.5 * EpsilonScore(g, a));
}

TEST(CriteriaTest, EveryLiteratureCriterionIsRegisteredAndDescribed) {
  for (const char* name : {"epsilon", "volume", "robust_epsilon", "antipodal", "com_distance"}) {
    EXPECT_EQ(FindCriterion(name).name, name);
    EXPECT_FALSE(FindCriterion(name).description.empty());
  }
}

TEST(CriteriaTest, FactoriesMakePrefixedCriteriaOnceAndNeedTheirArgument) {
  int made = 0;
  RegisterCriterionFactory("scaled", "scaled:K: aperture times K", [&made](const std::string& arg) {
    ++made;
    const double k = std::stod(arg);
    return Criterion{"", "aperture times " + arg,
                     [k](const Grasp& g, const RankingContext&) { return k * g.aperture; }};
  });
  const Criterion& c = FindCriterion("scaled:2");
  EXPECT_EQ(c.name, "scaled:2");
  EXPECT_EQ(&FindCriterion("scaled:2"), &c);
  EXPECT_EQ(made, 1);
  const RankingContext context(Square(), Pads(0.5));
  EXPECT_NEAR(c.score(PointGrasp(0.0), context), 2.0 * kSide, 1e-15);
  EXPECT_THROW(FindCriterion("scaled"), InputError);
  EXPECT_THROW(FindCriterion("nosuch:1"), InputError);
  EXPECT_THROW(RegisterCriterionFactory("scaled", "", nullptr), InputError);
  EXPECT_THROW(RegisterCriterionFactory("a:b", "", nullptr), InputError);
}

TEST(CriteriaTest, LearnedModelScoresItsFeaturesAndRejectsBadModels) {
  const RankingContext context(Square(), Pads(0.5));
  const Grasp g = PointGrasp(0.0);
  const auto x = GraspFeatures(g, context);
  ASSERT_EQ(x.size(), GraspFeatureNames().size());
  LogisticModel m;
  m.features = GraspFeatureNames();
  m.mean.assign(x.size(), 0.0);
  m.scale.assign(x.size(), 1.0);
  m.weights.assign(x.size(), 0.0);
  m.weights[8] = 2.0;  // epsilon
  m.bias = -1.0;
  ValidateLogisticModel(m, "m.json");
  EXPECT_NEAR(LearnedCriterion(m, "").score(g, context), -1.0 + 2.0 * EpsilonScore(g, context),
              1e-12);
  m.scale[3] = 0.0;
  try {
    ValidateLogisticModel(m, "m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.json: scale[3]"), std::string::npos) << e.what();
  }
  m.scale[3] = 1.0;
  m.features[0] = "other";
  EXPECT_THROW(ValidateLogisticModel(m, "m.json"), InputError);
}

}  // namespace
}  // namespace binpick::core
