#include "sim/pick/hold_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>

namespace binpick::sim {
namespace {

// The default gripper's pads: 60 N, mu 0.8, 15 mm.
constexpr HoldGrip kPads{60.0, 0.8, 0.015};

TEST(HoldCheckTest, TheInputsAreNumbersOnly) {
  static_assert(std::is_aggregate_v<HoldGrip> && sizeof(HoldGrip) == 3 * sizeof(double));
  static_assert(std::is_aggregate_v<HoldReading> && sizeof(HoldReading) == 2 * sizeof(double));
  static_assert(std::is_same_v<decltype(&JudgeHold), HoldVerdict (*)(const HoldReading&)>);
}

TEST(HoldCheckTest, TheLimitIsThePressureCouplePlusTheSpareFriction) {
  // F h = 0.9 N m; (2 mu F - W) a / 2 = (96 - 29.4) * 0.005.
  EXPECT_NEAR(HoldTorqueLimit(kPads, 0.010, 29.4), 0.9 + 66.6 * 0.005, 1e-12);
  // A load the friction barely carries leaves the pressure couple alone.
  EXPECT_NEAR(HoldTorqueLimit(kPads, 0.010, 96.0), 0.9, 1e-12);
  EXPECT_NEAR(HoldTorqueLimit(kPads, 0.010, 200.0), 0.9, 1e-12);
  // Wider grips hold more; more grip force holds more.
  EXPECT_GT(HoldTorqueLimit(kPads, 0.08, 29.4), HoldTorqueLimit(kPads, 0.01, 29.4));
  EXPECT_GT(HoldTorqueLimit({120.0, 0.8, 0.015}, 0.01, 29.4), HoldTorqueLimit(kPads, 0.01, 29.4));
}

TEST(HoldCheckTest, TheGrippersPadsAreItsParameters) {
  GripperDef def;
  def.grip_force = 40.0;
  def.pad_friction = 0.5;
  def.insertion_depth = 0.02;
  const HoldGrip grip = HoldGripOf(def);
  EXPECT_DOUBLE_EQ(grip.grip_force, 40.0);
  EXPECT_DOUBLE_EQ(grip.pad_friction, 0.5);
  EXPECT_DOUBLE_EQ(grip.contact_height, 0.02);
  def.insertion_depth = 0.2;  // deeper than the fingers reach: the fingers' depth.
  EXPECT_DOUBLE_EQ(HoldGripOf(def).contact_height, def.finger_depth);
}

TEST(HoldCheckTest, OnlyTheTorqueAboutTheFingersEdgesCounts) {
  HandSensing hand;
  hand.wrist_torque = {0.3, -2.0, 5.0};
  EXPECT_DOUBLE_EQ(TiltTorque(hand, 0.0), 0.3);           // u = x
  EXPECT_NEAR(TiltTorque(hand, 0.5 * M_PI), 2.0, 1e-12);  // u = y
  EXPECT_NEAR(TiltTorque(hand, M_PI), 0.3, 1e-12);        // the same grasp turned over
  hand.wrist_torque = {0.0, 0.0, 7.0};                    // about the vertical: no tilt.
  EXPECT_NEAR(TiltTorque(hand, 1.0), 0.0, 1e-12);
}

TEST(HoldCheckTest, AGripAcrossAGussetFarFromTheCentreOfMassIsPutBack) {
  // 3 kg, centre of mass 69 mm along n from a 10 mm grip: m g r = 2.03 N m about u.
  HandSensing hand;
  hand.opening = 0.010;
  hand.wrist_force = 29.4;
  hand.wrist_torque = {0.0, 29.4 * 0.069, 0.0};
  const HoldReading far = ReadHold(hand, 0.5 * M_PI, kPads);
  EXPECT_NEAR(far.torque, 2.0286, 1e-4);
  EXPECT_NEAR(far.limit, 1.233, 1e-3);
  EXPECT_EQ(JudgeHold(far), HoldVerdict::kPutBack);
  EXPECT_NE(HoldCheckReason(far).find("hold check: the wrist felt 2.029 N m"), std::string::npos);
  // The same part gripped 25 mm from its centre of mass holds.
  hand.wrist_torque = {0.0, 29.4 * 0.025, 0.0};
  EXPECT_EQ(JudgeHold(ReadHold(hand, 0.5 * M_PI, kPads)), HoldVerdict::kHold);
}

TEST(HoldCheckTest, AtTheLimitHoldsAndNanIsPutBack) {
  EXPECT_EQ(JudgeHold({1.0, 1.0}), HoldVerdict::kHold);
  EXPECT_EQ(JudgeHold({1.0 + 1e-9, 1.0}), HoldVerdict::kPutBack);
  EXPECT_EQ(JudgeHold({std::numeric_limits<double>::quiet_NaN(), 1.0}), HoldVerdict::kPutBack);
}

}  // namespace
}  // namespace binpick::sim
