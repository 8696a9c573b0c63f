// The hold check in a simulated pick (sim/pick/hold_check.h): a grip far from a heavy
// part's centre of mass is put back before the lift; a central grip passes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/pick/execution.h"
#include "sim/pick/hold_check.h"
#include "tests/sim/pick/pick_test_scenes.h"

namespace binpick::sim {
namespace {

using testing::Num;

// A steel angle (an L): a base 10 x 20 x 2 cm lying along +y from y = 0, an upright fin
// 10 x 1 x 8 cm on it at y in [0, 1 cm], its top at z = 10 cm. 3.8 kg, its centre of mass
// about 84 mm along y from the fin: gripped across the fin (closing along y), the weight
// hangs 84 mm along the closing axis from the pads (3.1 N m about x).
std::string AnglePart() {
  const auto box = [](const char* name, double y, double z, double hy, double hz) {
    return std::string("  <geom name=\"") + name + "\" type=\"box\" pos=\"0 " + Num(y) + " " +
           Num(z) + "\" size=\"0.05 " + Num(hy) + " " + Num(hz) +
           "\" density=\"7850\" friction=\"0.4 0.005 0.0001\"/>\n";
  };
  return "<body name=\"part0\" pos=\"0 0 0\">\n  <freejoint/>\n" +
         box("part0_base", 0.1, 0.01, 0.1, 0.01) + box("part0_fin", 0.005, 0.06, 0.005, 0.04) +
         "</body>\n";
}

// Settles `parts`, then picks part0 at `center`, theta 0 (fingers along x, closing along
// y), with the hold check on or off.
PickResult Pick(const std::string& parts, const Eigen::Vector2d& center, double aperture,
                double part_top_z, bool hold_check) {
  const GripperDef def;
  testing::LoadedScene scene = testing::LoadScene(testing::SceneXml(parts, def));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  testing::Settle(m, d, 0.2);
  PickRequest request;
  request.center_W = center;
  request.theta = 0.0;
  request.aperture = aperture;
  request.part_top_z = part_top_z;
  request.tip_z = DescentTipHeight(def, part_top_z, 0.0);
  request.target_body = mj_name2id(&m, mjOBJ_BODY, "part0");
  request.part_bodies = {request.target_body};
  request.rim_z = 0.1;
  request.hold_check = hold_check;
  const PickResult r = ExecutePick(m, d, FindGripperIds(m), def, request);
  std::printf("%s (%s) hold %.3f / %.3f N m\n", PickOutcomeName(r.outcome), r.detail.c_str(),
              r.hold_torque, r.hold_limit);
  EXPECT_EQ(testing::WarningCount(*d), 0);
  return r;
}

TEST(HoldCheckSimTest, AGripAcrossTheFinFarFromTheCentreOfMassIsPutBack) {
  const PickResult r = Pick(AnglePart(), {0.0, 0.005}, 0.01, 0.10, true);
  EXPECT_EQ(r.outcome, PickOutcome::kMissed) << r.detail;
  EXPECT_TRUE(r.hold_check_failed);
  EXPECT_EQ(r.detail.rfind("hold check: ", 0), 0u) << r.detail;
  // The lift stopped on the first reading past the limit, long before the torque reached
  // the weight's full moment (3.8 kg at 84 mm: 3.1 N m); the limit is that of a 10 mm
  // grip, F h + (2 mu F - W) a / 2, for the load the wrist felt then.
  EXPECT_GT(r.hold_torque, r.hold_limit);
  EXPECT_LT(r.hold_torque, 1.1 * r.hold_limit);
  EXPECT_GT(r.hold_limit, 0.9);
  EXPECT_LT(r.hold_limit, HoldTorqueLimit(HoldGripOf(GripperDef{}), 0.01, 0.0));
  // Put back, not carried away.
  EXPECT_TRUE(r.lifted_bodies.empty());
  EXPECT_FALSE(r.after_lift.has_value());
}

TEST(HoldCheckSimTest, WithoutTheCheckTheSameGripDropsThePart) {
  const PickResult r = Pick(AnglePart(), {0.0, 0.005}, 0.01, 0.10, false);
  EXPECT_EQ(r.outcome, PickOutcome::kDroppedLift) << r.detail;
  EXPECT_FALSE(r.hold_check_failed);
}

TEST(HoldCheckSimTest, AHeavyPartGrippedAcrossItsMiddlePassesTheCheck) {
  // A 10 x 4 x 4 cm steel block (1.26 kg) gripped across its 4 cm at its centre.
  const std::string block = testing::BoxPart("part0", {0.05, 0.02, 0.02}, 0.0, 0.0);
  const PickResult r = Pick(block, {0.0, 0.0}, 0.04, 0.04, true);
  EXPECT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;
  EXPECT_FALSE(r.hold_check_failed);
  EXPECT_TRUE(std::isfinite(r.hold_torque));
  EXPECT_LT(r.hold_torque, 0.2 * r.hold_limit);
}

TEST(HoldCheckSimTest, WithoutTheCheckNoReadingIsRecorded) {
  const std::string block = testing::BoxPart("part0", {0.05, 0.02, 0.02}, 0.0, 0.0);
  const PickResult r = Pick(block, {0.0, 0.0}, 0.04, 0.04, false);
  EXPECT_EQ(r.outcome, PickOutcome::kSuccess) << r.detail;
  EXPECT_FALSE(r.hold_check_failed);
  EXPECT_TRUE(std::isnan(r.hold_torque));
  EXPECT_TRUE(std::isnan(r.hold_limit));
}

}  // namespace
}  // namespace binpick::sim
