#include "sim/pick/grasp_source.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"
#include "sim/scene/scene.h"

namespace binpick::sim {
namespace {

namespace fs = std::filesystem;

std::string Planner(const std::string& name) {
  return "sh " + std::string(BINPICK_SOURCE_DIR) + "/tests/data/planners/" + name;
}

Scenario Tiny() {
  return LoadScenario(std::string(BINPICK_SOURCE_DIR) + "/tests/data/trials_tiny.json");
}

PlannedGrasp TopDown(double x, double y, double z, const Eigen::Vector3d& closing, double opening) {
  PlannedGrasp g;
  g.position_W = Eigen::Vector3d(x, y, z);
  g.closing_W = closing;
  g.opening = opening;
  return g;
}

TEST(GraspSourceTest, ToPickRequestMapsTopDownGrasps) {
  const GripperDef gripper;
  std::string why;
  auto r = ToPickRequest(TopDown(0.1, -0.05, 0.02, {0, 1, 0}, 0.04), gripper, 0.035, &why);
  ASSERT_TRUE(r.has_value()) << why;
  EXPECT_EQ(r->center_W, Eigen::Vector2d(0.1, -0.05));
  EXPECT_NEAR(r->theta, 0.0, 1e-12);  // closing (0, 1) = (-sin 0, cos 0)
  EXPECT_DOUBLE_EQ(r->aperture, 0.04);
  EXPECT_DOUBLE_EQ(r->tip_z, 0.02);
  EXPECT_DOUBLE_EQ(r->part_top_z, 0.035);
  r = ToPickRequest(TopDown(0, 0, 0.02, {1, 0, 0}, 0.04), gripper, std::nan(""));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(-std::sin(r->theta), 1.0, 1e-12);
  EXPECT_NEAR(std::cos(r->theta), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r->part_top_z, 0.02 + gripper.insertion_depth);  // no depth: assumed
  // Not executable: tilted approach, closing not horizontal, too wide, zero width, NaN.
  PlannedGrasp tilted = TopDown(0, 0, 0.02, {0, 1, 0}, 0.04);
  tilted.approach_W = Eigen::Vector3d(std::sin(0.3), 0, -std::cos(0.3));
  EXPECT_FALSE(ToPickRequest(tilted, gripper, 0.03, &why));
  EXPECT_EQ(why, "not top-down");
  tilted.approach_W = Eigen::Vector3d(std::sin(0.1), 0, -std::cos(0.1));  // within 10 degrees
  EXPECT_TRUE(ToPickRequest(tilted, gripper, 0.03));
  EXPECT_FALSE(ToPickRequest(TopDown(0, 0, 0.02, {0, 1, 1}, 0.04), gripper, 0.03, &why));
  EXPECT_FALSE(ToPickRequest(TopDown(0, 0, 0.02, {0, 1, 0}, gripper.max_opening - 0.001), gripper,
                             0.03, &why));
  EXPECT_EQ(why, "opening too wide");
  EXPECT_FALSE(ToPickRequest(TopDown(0, 0, 0.02, {0, 1, 0}, 0.0), gripper, 0.03));
  EXPECT_FALSE(ToPickRequest(TopDown(std::nan(""), 0, 0.02, {0, 1, 0}, 0.04), gripper, 0.03));
}

TEST(GraspSourceTest, PreGraspOpeningIsCheckedAndPassedOn) {
  const GripperDef gripper;
  PlannedGrasp g = TopDown(0, 0, 0.02, {0, 1, 0}, 0.04);
  EXPECT_TRUE(std::isnan(ToPickRequest(g, gripper, 0.03)->pre_opening));  // the default rule
  g.pre_grasp_opening = 0.07;
  EXPECT_DOUBLE_EQ(ToPickRequest(g, gripper, 0.03)->pre_opening, 0.07);
  std::string why;
  g.pre_grasp_opening = gripper.max_opening + 0.001;
  EXPECT_FALSE(ToPickRequest(g, gripper, 0.03, &why));
  EXPECT_EQ(why, "pre_grasp_opening wider than max_opening");
  g.pre_grasp_opening = 0.04 + 2 * kMinOpeningClearance - 1e-4;
  EXPECT_FALSE(ToPickRequest(g, gripper, 0.03, &why));
  EXPECT_EQ(why, "pre_grasp_opening narrower than opening + 2 x 0.004");
}

TEST(GraspSourceTest, PartTopIsTheHighestPointBetweenTheFingers) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X_WC.translation() = Eigen::Vector3d(0, 0, 1.6);
  core::DepthImage im = core::MakeDepthImage({640, 480, 525, 525, 319.5, 239.5}, X_WC);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d p = im.PointW(u, v, 1.56);
      im.At(u, v) = std::abs(p.x()) < 0.02 && std::abs(p.y()) < 0.03 ? 1.56 : 1.6;  // a 4 cm top
    }
  }
  const GripperDef gripper;
  EXPECT_NEAR(PartTopFromDepth(im, TopDown(0, 0, 0.025, {1, 0, 0}, 0.04), gripper), 0.04, 1e-9);
  EXPECT_NEAR(PartTopFromDepth(im, TopDown(0.2, 0.1, 0.0, {1, 0, 0}, 0.04), gripper), 0.0, 1e-9);
  EXPECT_TRUE(
      std::isnan(PartTopFromDepth(core::DepthImage(), TopDown(0, 0, 0, {1, 0, 0}, 0.04), gripper)));
}

TEST(GraspSourceTest, NamesAndErrors) {
  const Scenario scenario = Tiny();
  EXPECT_EQ(MakeGraspSource("paper", scenario), nullptr);
  EXPECT_FALSE(IsGraspSourceName("paper"));
  EXPECT_TRUE(IsGraspSourceName("dense-antipodal"));
  EXPECT_TRUE(IsGraspSourceName("exec:./planner --fast"));
  EXPECT_EQ(MakeGraspSource("dense-antipodal", scenario)->name(), "dense-antipodal");
  EXPECT_EQ(MakeGraspSource("exec:true", scenario)->name(), "exec:true");
  EXPECT_THROW(MakeGraspSource("exec:", scenario), core::InputError);
  EXPECT_THROW(MakeGraspSource("exec:  ", scenario), core::InputError);
  EXPECT_THROW(MakeGraspSource("exec:true", scenario, 0.0), core::InputError);
  // NAME=exec:COMMAND: the source is called NAME.
  EXPECT_TRUE(IsGraspSourceName("my-planner_2.0=exec:python3 w.py --x=1"));
  EXPECT_EQ(GraspSourceLabel("my-planner_2.0=exec:python3 w.py"), "my-planner_2.0");
  EXPECT_EQ(MakeGraspSource("mine=exec:true", scenario)->name(), "mine");
  EXPECT_EQ(GraspSourceLabel("exec:env A=exec:b"), "exec:env A=exec:b");
  EXPECT_FALSE(IsGraspSourceName("a b=exec:true"));
  EXPECT_FALSE(IsGraspSourceName("=exec:true"));
  EXPECT_FALSE(IsGraspSourceName("x=dense-antipodal"));
  EXPECT_FALSE(IsGraspSourceName("mine=exec:"));
}

class GraspSourceSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = Tiny();
    trial_ = std::make_unique<PickTrial>(scenario_);
    pile_ = trial_->SettledPile(11, 0);
    ASSERT_EQ(pile_.status, PileStatus::kSettled) << pile_.detail;
  }
  Scenario scenario_;
  std::unique_ptr<PickTrial> trial_;
  PileResult pile_;
};

TEST_F(GraspSourceSceneTest, ExternalPlannerRoundTripAndFailures) {
  const std::string tmp = ::testing::TempDir() + "binpick_grasp_source_tmp";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old != nullptr ? old : "";
  setenv("TMPDIR", tmp.c_str(), 1);
  const auto plan = [&](const std::string& planner, double timeout) {
    return MakeGraspSource("exec:" + Planner(planner), scenario_, timeout)
        ->Plan(trial_->scene(), *pile_.data, 5);
  };
  const SourcePlan good = plan("good.sh", 30.0);
  EXPECT_EQ(good.error, "");
  ASSERT_EQ(good.grasps.size(), 2u);
  EXPECT_EQ(good.grasps[0].position_W, Eigen::Vector3d(0.01, -0.02, 0.015));
  EXPECT_EQ(good.grasps[0].approach_W, Eigen::Vector3d(0, 0, -1));
  EXPECT_DOUBLE_EQ(good.grasps[0].score, 0.9);
  EXPECT_EQ(good.points, 640 * 480);
  EXPECT_DOUBLE_EQ(good.sensing_time_s, scenario_.depth_camera.frame_time);
  EXPECT_GT(good.planning_time_s, 0.0);
  EXPECT_EQ(good.depth.width(), 640);
  // The first is executable, the second (45 degrees off vertical) is not.
  EXPECT_TRUE(ToPickRequest(good.grasps[0], scenario_.gripper, std::nan("")));
  EXPECT_FALSE(ToPickRequest(good.grasps[1], scenario_.gripper, std::nan("")));

  EXPECT_NE(plan("hang.sh", 0.5).error.find("timed out"), std::string::npos);
  EXPECT_NE(plan("crash.sh", 30.0).error.find("signal 11"), std::string::npos);
  const SourcePlan garbage = plan("garbage.sh", 30.0);
  EXPECT_NE(garbage.error.find("malformed reply"), std::string::npos) << garbage.error;
  EXPECT_TRUE(garbage.grasps.empty());
  // Every request's folder is gone.
  EXPECT_TRUE(fs::is_empty(tmp));
  if (old != nullptr)
    setenv("TMPDIR", saved.c_str(), 1);
  else
    unsetenv("TMPDIR");
}

TEST_F(GraspSourceSceneTest, TheExamplePlannerGraspsTheTopSurface) {
  const std::string command =
      "exec:python3 " + std::string(BINPICK_SOURCE_DIR) + "/examples/planners/top_surface.py";
  const SourcePlan plan =
      MakeGraspSource(command, scenario_)->Plan(trial_->scene(), *pile_.data, 5);
  EXPECT_EQ(plan.error, "");
  ASSERT_FALSE(plan.grasps.empty());
  std::string why;
  EXPECT_TRUE(ToPickRequest(plan.grasps.front(), scenario_.gripper, std::nan(""), &why)) << why;
  EXPECT_GE(TargetPartAt(trial_->scene(), *pile_.data, plan.grasps.front()), 0);
}

TEST_F(GraspSourceSceneTest, DenseAntipodalFindsExecutableGraspsOnAPile) {
  auto source = MakeGraspSource("dense-antipodal", scenario_);
  const SourcePlan plan = source->Plan(trial_->scene(), *pile_.data, 5);
  EXPECT_EQ(plan.error, "");
  ASSERT_FALSE(plan.grasps.empty());
  EXPECT_EQ(plan.points, 640 * 480);
  for (size_t i = 1; i < plan.grasps.size(); ++i)
    EXPECT_LE(plan.grasps[i].score, plan.grasps[i - 1].score);
  const PlannedGrasp& best = plan.grasps.front();
  std::string why;
  const auto request = ToPickRequest(best, scenario_.gripper,
                                     PartTopFromDepth(plan.depth, best, scenario_.gripper), &why);
  ASSERT_TRUE(request.has_value()) << why;
  EXPECT_GT(request->part_top_z, request->tip_z);
  // It aims at a part of the pile.
  EXPECT_GE(TargetPartAt(trial_->scene(), *pile_.data, best), 0);
  // Deterministic from the seed.
  const SourcePlan again = source->Plan(trial_->scene(), *pile_.data, 5);
  ASSERT_EQ(again.grasps.size(), plan.grasps.size());
  EXPECT_EQ(again.grasps.front().position_W, best.position_W);
}

}  // namespace
}  // namespace binpick::sim
