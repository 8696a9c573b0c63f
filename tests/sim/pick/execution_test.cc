#include "sim/pick/execution.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/checks.h"
#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "sim/pick/gripper_model.h"
#include "tests/sim/pick/pick_test_scenes.h"

namespace binpick::sim {
namespace {

using testing::BoxPart;
using testing::LoadScene;
using testing::SceneXml;
using testing::TestPhysics;

struct PickRun {
  PickResult result;
  int warnings = 0;
  double hand_z_end = 0.0;         ///< the hand body's height when the pick returned.
  double neighbour_moved_mm = 0.0;  ///< how far body "part1" moved, if there is one.
};

// Builds the scene, lets the parts settle, then picks `target` with a grasp at `center`,
// `theta`, `aperture`; the part top and tip height come from the target's geometry.
PickRun RunPick(const std::string& parts, const std::string& target, const Eigen::Vector2d& center,
                double theta, double aperture, double part_top_z, const GripperDef& def = {},
                const TestPhysics& physics = {}, double grip_check_tolerance = -1.0,
                bool back_off_on_abort = false) {
  testing::LoadedScene scene = LoadScene(SceneXml(parts, def, physics));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  testing::Settle(m, d, 0.2);
  const GripperIds ids = FindGripperIds(m);
  PickRequest request;
  request.center_W = center;
  request.theta = theta;
  request.aperture = aperture;
  request.part_top_z = part_top_z;
  request.tip_z = DescentTipHeight(def, part_top_z, 0.0);
  request.target_body = mj_name2id(&m, mjOBJ_BODY, target.c_str());
  for (int b = 1; b < m.nbody; ++b) {
    const std::string name = mj_id2name(&m, mjOBJ_BODY, b);
    if (name.rfind("part", 0) == 0) request.part_bodies.push_back(b);
  }
  request.rim_z = 0.1;
  request.grip_check_tolerance = grip_check_tolerance;
  request.back_off_on_abort = back_off_on_abort;
  const int neighbour = mj_name2id(&m, mjOBJ_BODY, "part1");
  const Eigen::Vector3d neighbour_before =
      neighbour >= 0 ? Eigen::Vector3d(d->xpos + 3 * neighbour) : Eigen::Vector3d::Zero();
  PickRun run;
  run.result = ExecutePick(m, d, ids, def, request);
  run.warnings = testing::WarningCount(*d);
  run.hand_z_end = d->xpos[3 * ids.hand_body + 2];
  if (neighbour >= 0) {
    run.neighbour_moved_mm =
        (Eigen::Vector3d(d->xpos + 3 * neighbour) - neighbour_before).norm() * 1e3;
  }
  return run;
}

void Print(const PickResult& r) {
  std::printf("outcome %s (%s) sim %.2f s, %ld steps, wall %.3f s, push %.2f mm %.2f deg\n",
              PickOutcomeName(r.outcome), r.detail.c_str(), r.sim_time, r.steps, r.wall_time,
              r.closing_push_mm, r.closing_push_deg);
  if (r.after_close)
    std::printf("  close p_HP %.5f %.5f %.5f\n", r.after_close->p_HP.x(), r.after_close->p_HP.y(),
                r.after_close->p_HP.z());
  if (r.after_lift)
    std::printf("  lift slip %.3f mm %.3f deg p_HP %.5f %.5f %.5f\n", r.after_lift->slip_mm,
                r.after_lift->slip_deg, r.after_lift->p_HP.x(), r.after_lift->p_HP.y(),
                r.after_lift->p_HP.z());
  if (r.after_transport)
    std::printf("  transport slip %.3f mm %.3f deg\n", r.after_transport->slip_mm,
                r.after_transport->slip_deg);
}

// The box: 6 x 4 x 3 cm steel, fingers along x closing across its 4 cm width (a
// trapezoid grasp on its two long sides).
const Eigen::Vector3d kBoxHalf(0.03, 0.02, 0.015);

// RunPick on the box lying at the origin (top at 3 cm), gripped across its middle at theta 0.
PickRun PickCentredBox(double aperture, const GripperDef& def = {},
                       double grip_check_tolerance = -1.0) {
  return RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0), "part0", {0.0, 0.0}, 0.0, aperture, 0.03,
                 def, {}, grip_check_tolerance);
}

// PickCentredBox at 4 cm with `grip_force` newtons per finger and the given shake.
PickRun PickCentredBoxHeldWith(double grip_force, const ShakeDef& shake = {}) {
  GripperDef def;
  def.grip_force = grip_force;
  def.shake = shake;
  return PickCentredBox(0.04, def);
}

// A 20 x 2 x 2 cm steel bar along x.
const Eigen::Vector3d kBarHalf(0.1, 0.01, 0.01);

class PickPhysicsTest : public ::testing::TestWithParam<int> {
 protected:
  TestPhysics Physics() const {
    TestPhysics physics;
    physics.noslip_iterations = GetParam();
    return physics;
  }
};

TEST_P(PickPhysicsTest, LoneBoxTrapezoidSucceedsWithSubMillimetreSlip) {
  const PickRun run = RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0), "part0", {0.0, 0.0}, 0.0, 0.04,
                              2 * kBoxHalf.z(), GripperDef{}, Physics());
  Print(run.result);
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kSuccess) << run.result.detail;
  EXPECT_TRUE(run.result.target_gripped);
  EXPECT_FALSE(run.result.descent_stopped);
  EXPECT_NEAR(run.result.grip_opening, 0.04, 0.003);  // the pads sink a little at 60 N.
  ASSERT_TRUE(run.result.after_close.has_value());
  ASSERT_TRUE(run.result.after_lift.has_value());
  ASSERT_TRUE(run.result.after_transport.has_value());
  // Gripped at the hand's centre, 1.5 cm below the top (the insertion depth).
  EXPECT_NEAR(run.result.after_close->p_HP.x(), 0.0, 5e-4);
  EXPECT_NEAR(run.result.after_close->p_HP.y(), 0.0, 1e-3);
  EXPECT_NEAR(run.result.after_close->p_HP.z(), 0.0, 1e-3);
  EXPECT_LT(run.result.after_lift->slip_mm, 1.0);
  EXPECT_LT(run.result.after_transport->slip_mm, 1.0);
  EXPECT_LT(run.result.after_transport->slip_deg, 1.0);
  EXPECT_EQ(run.result.table_bodies, std::vector<int>{run.result.lifted_bodies.at(0)});
  EXPECT_GT(run.result.wall_time, 0.0);  // recorded; its size is the benchmark's business
}

TEST_P(PickPhysicsTest, OffCentreBarGraspShowsRotationalSlip) {
  // 10 N grip: friction holds the bar's weight (16 N > 6.2 N) but not its torque about a
  // grasp 8 cm from its centre (0.49 N m), so it turns in the fingers.
  GripperDef def;
  def.grip_force = 10.0;
  const std::string bar = BoxPart("part0", kBarHalf, 0.0, 0.0);
  const PickRun centred =
      RunPick(bar, "part0", {0.0, 0.0}, 0.0, 0.02, 2 * kBarHalf.z(), def, Physics());
  const PickRun off =
      RunPick(bar, "part0", {0.08, 0.0}, 0.0, 0.02, 2 * kBarHalf.z(), def, Physics());
  Print(centred.result);
  Print(off.result);
  EXPECT_EQ(centred.warnings + off.warnings, 0);
  ASSERT_TRUE(centred.result.after_lift.has_value());
  ASSERT_TRUE(off.result.after_lift.has_value());
  EXPECT_LT(centred.result.after_lift->slip_deg, 1.0);
  EXPECT_GT(off.result.after_lift->slip_deg, 30.0);
  EXPECT_GT(off.result.after_lift->slip_mm, 10.0);  // the centre of the bar swings down.
}

INSTANTIATE_TEST_SUITE_P(Noslip, PickPhysicsTest, ::testing::Values(0, 5),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return "noslip" + std::to_string(param.param);
                         });

TEST(PickExecutionTest, OffCentreBarAtFullGripCreepsOnlyWithoutNoslip) {
  // At 60 N the grip can hold the torque: with the noslip solver the bar stays put; without
  // it the soft friction constraint lets it creep a few degrees (README figures).
  const std::string bar = BoxPart("part0", kBarHalf, 0.0, 0.0);
  TestPhysics noslip;
  noslip.noslip_iterations = 5;
  const PickRun soft = RunPick(bar, "part0", {0.08, 0.0}, 0.0, 0.02, 2 * kBarHalf.z());
  const PickRun hard =
      RunPick(bar, "part0", {0.08, 0.0}, 0.0, 0.02, 2 * kBarHalf.z(), GripperDef{}, noslip);
  Print(soft.result);
  Print(hard.result);
  ASSERT_TRUE(soft.result.after_lift.has_value());
  ASSERT_TRUE(hard.result.after_lift.has_value());
  EXPECT_EQ(soft.result.outcome, PickOutcome::kSuccess);
  EXPECT_EQ(hard.result.outcome, PickOutcome::kSuccess);
  EXPECT_LT(hard.result.after_transport->slip_deg, 0.5);
  EXPECT_GT(soft.result.after_transport->slip_deg, 2.0 * hard.result.after_transport->slip_deg);
}

// Top-view outline of a box of half-sizes (hx, hy) at (x, y) turned by yaw.
core::Silhouette BoxOutline(double hx, double hy, double x, double y, double yaw) {
  core::Contour contour;
  const Eigen::Rotation2Dd r(yaw);
  for (const auto& c :
       {core::Vec2(-hx, -hy), core::Vec2(hx, -hy), core::Vec2(hx, hy), core::Vec2(-hx, hy)}) {
    contour.points.push_back(core::Vec2(x, y) + r * c);
  }
  core::Silhouette s;
  s.contours.push_back(contour);
  return core::NormalizeSilhouette(s);
}

TEST(PickExecutionTest, PlannedTrapezoidOnTheBoxOutlineSucceeds) {
  // The planner on the box's true outline; the narrowest trapezoid is across its width.
  const double yaw = 0.3;
  const std::vector<core::Grasp> grasps =
      core::FindGrasps(BoxOutline(kBoxHalf.x(), kBoxHalf.y(), 0.05, -0.02, yaw), ToGrasper({}));
  const core::Grasp* best = nullptr;
  for (const core::Grasp& g : grasps) {
    if (g.type == core::GraspType::kTrapezoid && (!best || g.aperture < best->aperture)) best = &g;
  }
  ASSERT_NE(best, nullptr);
  EXPECT_NEAR(best->aperture, 0.04, 1e-9);
  const PickRun run = RunPick(BoxPart("part0", kBoxHalf, 0.05, -0.02, yaw), "part0", best->center,
                              best->theta, best->aperture, 0.03);
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kSuccess) << run.result.detail;
  ASSERT_TRUE(run.result.after_transport.has_value());
  EXPECT_LT(run.result.after_transport->slip_mm, 1.0);
}

TEST(PickExecutionTest, PartWiderThanTheMaxOpeningGetsNoGrasp) {
  // The planner: a 15 cm square has no aperture within the 12 cm opening; a 10 cm one has.
  EXPECT_TRUE(core::FindGrasps(BoxOutline(0.075, 0.075, 0.0, 0.0, 0.2), ToGrasper({})).empty());
  EXPECT_FALSE(core::FindGrasps(BoxOutline(0.05, 0.05, 0.0, 0.0, 0.2), ToGrasper({})).empty());
}

TEST(PickExecutionTest, ApertureBeyondMaxOpeningIsNoGraspWithoutSimulating) {
  // A 15 cm wide box: no admissible aperture for a 12 cm gripper.
  const PickRun run = RunPick(BoxPart("part0", {0.03, 0.075, 0.015}, 0.0, 0.0), "part0", {0.0, 0.0},
                              0.0, 0.15, 0.03);
  EXPECT_EQ(run.result.outcome, PickOutcome::kNoGrasp);
  EXPECT_EQ(run.result.steps, 0);
  EXPECT_NE(run.result.detail.find("max_opening"), std::string::npos);
}

TEST(PickExecutionTest, UnstableModelEndsAsPhysicsFailure) {
  // A 10 g body on a slide spring of 1e7 N/m (natural period 0.2 ms) under a 2 ms step:
  // explicit integration of the spring diverges within a few steps.
  const std::string parts =
      BoxPart("part0", kBoxHalf, 0.0, 0.0) +
      "<body name=\"wobbler\" pos=\"0.3 0.3 0.05\">\n"
      "  <joint type=\"slide\" axis=\"1 0 0\" stiffness=\"1e7\" ref=\"0.01\"/>\n"
      "  <geom type=\"sphere\" size=\"0.01\" mass=\"0.01\" contype=\"0\" "
      "conaffinity=\"0\"/>\n</body>\n";
  PickRun run;
  ASSERT_NO_THROW(run = RunPick(parts, "part0", {0.0, 0.0}, 0.0, 0.04, 0.03));
  EXPECT_EQ(run.result.outcome, PickOutcome::kPhysicsFailure) << run.result.detail;
  EXPECT_FALSE(run.result.detail.empty());
}

TEST(PickExecutionTest, FingerLandingOnAnotherPartIsApproachCollision) {
  // A taller box right beside the target, under finger 2 (the +y side).
  const std::string parts =
      BoxPart("part0", kBoxHalf, 0.0, 0.0) + BoxPart("part1", {0.03, 0.02, 0.04}, 0.0, 0.065);
  const PickRun run = RunPick(parts, "part0", {0.0, 0.0}, 0.0, 0.04, 0.03);
  Print(run.result);
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kApproachCollision) << run.result.detail;
  EXPECT_TRUE(run.result.descent_stopped);
  EXPECT_EQ(run.result.descent_contact_body, 2);  // part1 (body 0 is the world).
  EXPECT_NEAR(run.result.descent_contact_z, 0.08, 0.002);
}

// Asked to, the hand leaves an aborted descent the way it came: up to guarded_height above
// the part's top, the neighbour it touched left where it was, so that another grasp can
// be tried.
TEST(PickExecutionTest, AnAbortedDescentBacksOffWhenAsked) {
  const std::string parts =
      BoxPart("part0", kBoxHalf, 0.0, 0.0) + BoxPart("part1", {0.03, 0.02, 0.04}, 0.0, 0.065);
  const GripperDef def;
  const PickRun stays = RunPick(parts, "part0", {0.0, 0.0}, 0.0, 0.04, 0.03, def);
  const PickRun leaves = RunPick(parts, "part0", {0.0, 0.0}, 0.0, 0.04, 0.03, def, {}, -1.0,
                                 /*back_off_on_abort=*/true);
  Print(leaves.result);
  EXPECT_EQ(leaves.warnings, 0);
  EXPECT_EQ(leaves.result.outcome, PickOutcome::kApproachCollision) << leaves.result.detail;
  EXPECT_TRUE(leaves.result.backed_off);
  EXPECT_FALSE(stays.result.backed_off);
  EXPECT_NE(leaves.result.detail.find("; backed off"), std::string::npos);
  EXPECT_EQ(stays.result.detail.find("backed off"), std::string::npos);
  // The hand rose from where the finger landed (8 cm) to the guard above the part's top.
  EXPECT_LT(stays.hand_z_end, leaves.hand_z_end - 0.02);
  EXPECT_LT(leaves.neighbour_moved_mm, 2.0);
}

// The hand cannot tell which part it touched: a finger coming down on a neighbour at the
// height of the target's contacts is the same event as one coming down on the target's own
// top, and the pick goes on alike (here: closing above both, nothing lifted).
TEST(PickExecutionTest, LandingOnANeighbourAtTheContactsHeightIsLandingOnTheTarget) {
  // Grasp centred 3 cm off the box along +y: finger 1 comes down on the box's top.
  const Eigen::Vector2d center(0.0, 0.03);
  const PickRun on_target =
      RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0), "part0", center, 0.0, 0.04, 0.03);
  // The same box under finger 1 is now a neighbour; the target lies 20 cm away.
  const PickRun on_neighbour =
      RunPick(BoxPart("part0", kBoxHalf, 0.2, 0.0) + BoxPart("part1", kBoxHalf, 0.0, 0.0), "part0",
              center, 0.0, 0.04, 0.03);
  Print(on_target.result);
  Print(on_neighbour.result);
  for (const PickRun* run : {&on_target, &on_neighbour}) {
    EXPECT_EQ(run->warnings, 0);
    EXPECT_TRUE(run->result.descent_stopped);
    EXPECT_NEAR(run->result.descent_contact_z, 0.03, 0.002);
    EXPECT_NE(run->result.outcome, PickOutcome::kApproachCollision) << run->result.detail;
  }
  EXPECT_EQ(on_target.result.descent_contact_body, 1);     // part0, the target
  EXPECT_EQ(on_neighbour.result.descent_contact_body, 2);  // part1, the neighbour
  EXPECT_EQ(on_neighbour.result.outcome, on_target.result.outcome);
  EXPECT_NEAR(on_neighbour.result.tip_z_reached, on_target.result.tip_z_reached, 5e-4);
  EXPECT_NEAR(on_neighbour.result.grip_opening, on_target.result.grip_opening, 1e-3);
}

// Landing well above the planned contacts aborts whatever was touched: here the target
// itself, 5 cm taller than its measured top says.
TEST(PickExecutionTest, LandingWellAboveTheContactsAbortsEvenOnTheTarget) {
  const PickRun run = RunPick(BoxPart("part0", {0.03, 0.02, 0.04}, 0.0, 0.0), "part0", {0.0, 0.03},
                              0.0, 0.04, 0.03);
  Print(run.result);
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kApproachCollision) << run.result.detail;
  EXPECT_TRUE(run.result.descent_stopped);
  EXPECT_NEAR(run.result.descent_contact_z, 0.08, 0.002);
  EXPECT_EQ(run.result.descent_contact_body, 1);  // the target: the label, not the reason.
  EXPECT_NE(run.result.detail.find("above the part's measured top"), std::string::npos);
}

TEST(PickExecutionTest, ClosingOnEmptyFloorIsMissed) {
  const PickRun run =
      RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0), "part0", {0.0, 0.2}, 0.0, 0.04, 0.03);
  EXPECT_EQ(run.result.outcome, PickOutcome::kMissed) << run.result.detail;
  EXPECT_FALSE(run.result.target_gripped);
  EXPECT_LT(run.result.grip_opening, 0.002);  // closed to the stop.
}

TEST(PickExecutionTest, GraspOnAnotherPartIsWrongPart) {
  const std::string parts =
      BoxPart("part0", kBoxHalf, 0.0, 0.0) + BoxPart("part1", kBoxHalf, 0.0, 0.2);
  const PickRun run = RunPick(parts, "part0", {0.0, 0.2}, 0.0, 0.04, 0.03);
  EXPECT_EQ(run.result.outcome, PickOutcome::kWrongPart) << run.result.detail;
}

TEST(PickExecutionTest, GraspAcrossTwoTouchingBoxesIsDoublePick) {
  // Two 2 cm wide boxes side by side: a 4 cm grasp closes on both.
  const Eigen::Vector3d half(0.03, 0.01, 0.015);
  const std::string parts =
      BoxPart("part0", half, 0.0, -0.0101) + BoxPart("part1", half, 0.0, 0.0101);
  const PickRun run = RunPick(parts, "part0", {0.0, 0.0}, 0.0, 0.0402, 0.03);
  Print(run.result);
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kDoublePick) << run.result.detail;
  EXPECT_EQ(run.result.lifted_bodies.size(), 2u);
}

TEST(PickExecutionTest, GripCheckToleranceIsEightMillimetresOrFifteenPercent) {
  EXPECT_DOUBLE_EQ(GripCheckTolerance(0.02), 0.008);
  EXPECT_DOUBLE_EQ(GripCheckTolerance(0.1), 0.015);
}

TEST(PickExecutionTest, GripCheckReleasesFingersThatClosePastThePlannedContacts) {
  // Planned as if the box were 7 cm wide: the fingers close on its 4 cm, 30 mm inside.
  const PickRun run = PickCentredBox(0.07, {}, GripCheckTolerance(0.07));
  EXPECT_EQ(run.warnings, 0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kMissed) << run.result.detail;
  EXPECT_TRUE(run.result.grip_check_failed);
  EXPECT_NE(run.result.detail.find("grip check"), std::string::npos);
  EXPECT_NEAR(run.result.grip_opening, 0.04, 0.003);
  EXPECT_TRUE(run.result.lifted_bodies.empty());
  EXPECT_FALSE(run.result.after_lift.has_value());
  // The same grasp without the check lifts the box (the fingers did hold it).
  const PickRun unchecked = PickCentredBox(0.07);
  EXPECT_FALSE(unchecked.result.grip_check_failed);
  EXPECT_FALSE(unchecked.result.lifted_bodies.empty()) << unchecked.result.detail;
}

TEST(PickExecutionTest, GripCheckPassesAGripOnThePlannedContacts) {
  const PickRun run = PickCentredBox(0.04, {}, GripCheckTolerance(0.04));
  EXPECT_EQ(run.result.outcome, PickOutcome::kSuccess) << run.result.detail;
  EXPECT_FALSE(run.result.grip_check_failed);
}

TEST(PickExecutionTest, WeakGripDropsThePartDuringLift) {
  // 1 N per finger: friction 1.6 N cannot carry the 5.5 N box.
  const PickRun run = PickCentredBoxHeldWith(1.0);
  EXPECT_EQ(run.result.outcome, PickOutcome::kDroppedLift) << run.result.detail;
  EXPECT_TRUE(run.result.target_gripped);
}

TEST(PickExecutionTest, ShakeLosesALooselyHeldPartDuringTheLiftPhase) {
  // 6 N per finger holds the box at rest (9.6 N > 5.5 N) but a 4 cm, 4 Hz shake
  // (25 m/s^2 peak) shakes it out.
  const PickRun still = PickCentredBoxHeldWith(6.0);
  ShakeDef shake;
  shake.amplitude = 0.04;
  shake.frequency = 4.0;
  const PickRun shaken = PickCentredBoxHeldWith(6.0, shake);
  EXPECT_EQ(still.result.outcome, PickOutcome::kSuccess) << still.result.detail;
  EXPECT_EQ(shaken.result.outcome, PickOutcome::kDroppedLift) << shaken.result.detail;
}

TEST(PickExecutionTest, SameStartGivesIdenticalResults) {
  const PickRun a =
      RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0, 0.3), "part0", {0.0, 0.0}, 0.3, 0.04, 0.03);
  const PickRun b =
      RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0, 0.3), "part0", {0.0, 0.0}, 0.3, 0.04, 0.03);
  EXPECT_EQ(a.result.outcome, PickOutcome::kSuccess) << a.result.detail;
  EXPECT_EQ(a.result.steps, b.result.steps);
  ASSERT_TRUE(a.result.after_transport && b.result.after_transport);
  EXPECT_EQ(a.result.after_transport->p_HP, b.result.after_transport->p_HP);
}

TEST(PickExecutionTest, ThetaPlusPiIsTheSameGrasp) {
  const PickRun run = RunPick(BoxPart("part0", kBoxHalf, 0.0, 0.0, core::kPi / 2), "part0",
                              {0.0, 0.0}, -core::kPi / 2, 0.04, 0.03);
  EXPECT_EQ(run.result.outcome, PickOutcome::kSuccess) << run.result.detail;
}

TEST(PickExecutionTest, RejectsRequestsNamingNoPart) {
  testing::LoadedScene scene = LoadScene(SceneXml(BoxPart("part0", kBoxHalf, 0.0, 0.0), {}));
  const GripperIds ids = FindGripperIds(*scene.model);
  PickRequest request;
  request.aperture = 0.04;
  request.target_body = ids.hand_body;
  request.part_bodies = {1};
  EXPECT_THROW(ExecutePick(*scene.model, scene.data.get(), ids, {}, request),
               std::invalid_argument);
  request.target_body = 1;
  request.part_bodies = {1, ids.finger_body[0]};
  EXPECT_THROW(ExecutePick(*scene.model, scene.data.get(), ids, {}, request),
               std::invalid_argument);
}

TEST(PickExecutionTest, DescentHeightIsLimitedByTheLandingZones) {
  GripperDef def;
  EXPECT_DOUBLE_EQ(DescentTipHeight(def, 0.10, 0.0), 0.10 - def.insertion_depth);
  EXPECT_DOUBLE_EQ(DescentTipHeight(def, 0.10, 0.095), 0.095 + def.landing_clearance);
}

TEST(PickExecutionTest, LandingZonesCoverTheFingersAndTheirSweep) {
  GripperDef def;
  const auto zones = FingerLandingZones(def, {0.1, 0.2}, core::kPi / 2, 0.04);
  // theta = pi/2: u = +y, n = -x; finger 1 on -n (+x), finger 2 on +n (-x).
  const double inner = 0.5 * 0.04 + kLandingContactGap;
  const double outer =
      0.5 * (0.04 + 2 * def.approach_margin) + def.finger_thickness + kLandingMargin;
  EXPECT_NEAR(zones[0].center_W.x(), 0.1 + 0.5 * (inner + outer), 1e-12);
  EXPECT_NEAR(zones[1].center_W.x(), 0.1 - 0.5 * (inner + outer), 1e-12);
  EXPECT_NEAR(zones[0].center_W.y(), 0.2, 1e-12);
  // The samples span the zone and are never farther apart than the spacing.
  const std::vector<Eigen::Vector2d> points = zones[0].SamplePoints();
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const Eigen::Vector2d& p : points) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  EXPECT_NEAR(min_x, 0.1 + inner, 1e-12);
  EXPECT_NEAR(max_x, 0.1 + outer, 1e-12);
  EXPECT_NEAR(max_y - min_y, def.finger_length + 2 * kLandingMargin, 1e-12);
  const int along_u = static_cast<int>(std::ceil((max_y - min_y) / zones[0].spacing)) + 1;
  const int along_n = static_cast<int>(std::ceil((max_x - min_x) / zones[0].spacing)) + 1;
  EXPECT_EQ(points.size(), static_cast<size_t>(along_u * along_n));
  // The opening is capped at max_opening.
  const auto wide = FingerLandingZones(def, {0.0, 0.0}, 0.0, 0.115);
  const double wide_inner = 0.5 * 0.115 + kLandingContactGap;
  const double wide_outer = 0.5 * def.max_opening + def.finger_thickness + kLandingMargin;
  EXPECT_NEAR(wide[1].center_W.y(), 0.5 * (wide_inner + wide_outer), 1e-12);
}

}  // namespace
}  // namespace binpick::sim
