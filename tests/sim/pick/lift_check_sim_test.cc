// The lift check in a simulated pick (sim/pick/lift_check.h), measured by the laser
// sensor: two blocks side by side, traced as one; the readings next to the origin lie on
// the long block. A grasp on the long block lifts them; a grasp on its neighbour does not,
// and is put back.
#include <gtest/gtest.h>

#include "sim/pick/execution.h"
#include "sim/pick/lift_check.h"
#include "sim/sensor/laser_sensor.h"
#include "tests/sim/pick/pick_test_scenes.h"

namespace binpick::sim {
namespace {

// The long block: 16 x 6 x 4 cm, x in [-0.162, -0.002]; its neighbour 6 x 4 x 4 cm,
// x in [0.002, 0.062]. Both tops at z = 4 cm.
std::string TwoBlocks() {
  return testing::BoxPart("part0", {0.08, 0.03, 0.02}, -0.082, 0.0) +
         testing::BoxPart("part1", {0.03, 0.02, 0.02}, 0.032, 0.0);
}

// The merged outline and a trace with top readings at both ends of the long block.
core::BreakpointResult MergedTrace() {
  core::BreakpointResult search;
  search.origin_W = {-0.035, 0.0, 0.04};
  for (const double x : {-0.03, -0.04, -0.135, -0.145}) {
    for (const double y : {-0.015, 0.015}) {
      core::MeasurementRecord m;
      m.target_W = {x, y};
      m.p_WS = core::Vec3(x, y, 0.04);
      search.trace.push_back(m);
    }
  }
  return search;
}

core::Silhouette MergedOutline() {
  core::Contour c;
  c.closed = true;
  c.points = {{-0.162, -0.03}, {0.062, -0.03}, {0.062, 0.03}, {-0.162, 0.03}};
  return core::Silhouette{{c}};
}

// Settles the blocks and grips across y at (x, 0), aperture `aperture`, with the lift check.
PickResult PickWithLiftCheck(double x, double aperture, int* probes_used) {
  const GripperDef def;
  testing::LoadedScene scene = testing::LoadScene(testing::SceneXml(TwoBlocks(), def));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  testing::Settle(m, d, 0.2);
  mj_forward(&m, d);
  const GripperIds ids = FindGripperIds(m);
  LaserSensor sensor(m, *d, SensorDef{}, 7,
                     {ids.hand_body, ids.finger_body[0], ids.finger_body[1]});
  PickRequest request;
  request.center_W = {x, 0.0};
  request.theta = 0.0;
  request.aperture = aperture;
  request.part_top_z = 0.04;
  request.tip_z = DescentTipHeight(def, 0.04, 0.0);
  request.target_body = mj_name2id(&m, mjOBJ_BODY, "part0");
  request.part_bodies = {request.target_body, mj_name2id(&m, mjOBJ_BODY, "part1")};
  request.rim_z = 0.1;
  const HandFootprint hand{request.center_W, 0.0, PalmHalfExtents(def)};
  const std::vector<LiftProbe> probes =
      SelectLiftProbes(MergedTrace(), MergedOutline(), hand, LiftProbeOptions{});
  *probes_used = static_cast<int>(probes.size());
  request.lift_check = MakeLiftCheck(probes, &sensor);
  const PickResult r = ExecutePick(m, d, ids, def, request);
  EXPECT_EQ(testing::WarningCount(*d), 0);
  return r;
}

TEST(LiftCheckSimTest, TheTracedPartRisesWithTheHand) {
  int probes = 0;
  const PickResult r = PickWithLiftCheck(-0.082, 0.06, &probes);
  EXPECT_GE(probes, 4);
  EXPECT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;
  EXPECT_FALSE(r.lift_check_failed);
}

TEST(LiftCheckSimTest, AGraspOnTheNeighbourIsPutBack) {
  int probes = 0;
  const PickResult r = PickWithLiftCheck(0.032, 0.04, &probes);
  EXPECT_GE(probes, 4);
  EXPECT_EQ(r.outcome, PickOutcome::kMissed) << r.detail;
  EXPECT_TRUE(r.lift_check_failed);
  EXPECT_EQ(r.detail.rfind("lift check: 0 of the ", 0), 0u) << r.detail;
  EXPECT_TRUE(r.lifted_bodies.empty());
}

}  // namespace
}  // namespace binpick::sim
