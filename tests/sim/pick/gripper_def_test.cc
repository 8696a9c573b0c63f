#include "sim/pick/gripper_def.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace binpick::sim {
namespace {

using nlohmann::json;

std::string ErrorOf(const json& j) {
  try {
    ParseGripperDef(j, "cell.json", "gripper");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GripperDefTest, DefaultsAreTheIssueValues) {
  const GripperDef def = ParseGripperDef(json::object(), "cell.json", "gripper");
  EXPECT_DOUBLE_EQ(def.finger_length, 0.03);
  EXPECT_DOUBLE_EQ(def.finger_thickness, 0.01);
  EXPECT_DOUBLE_EQ(def.finger_depth, 0.06);
  EXPECT_DOUBLE_EQ(def.max_opening, 0.12);
  EXPECT_DOUBLE_EQ(def.grip_force, 60.0);
  EXPECT_DOUBLE_EQ(def.pad_friction, 0.8);
  EXPECT_EQ(def.pad.condim, 4);
  EXPECT_DOUBLE_EQ(def.shake.amplitude, 0.0);
}

TEST(GripperDefTest, ReadsEveryKindOfField) {
  const GripperDef def =
      ParseGripperDef(json::parse(R"({"finger_length": 0.04, "grip_force": 20, "pad": {"condim": 6,
          "solref_timeconst": 0.01}, "shake": {"amplitude": 0.02, "cycles": 3},
          "table_center": [1.0, -0.5], "park_position": [0, 0, 2.0]})"),
                      "cell.json", "gripper");
  EXPECT_DOUBLE_EQ(def.finger_length, 0.04);
  EXPECT_DOUBLE_EQ(def.grip_force, 20.0);
  EXPECT_EQ(def.pad.condim, 6);
  EXPECT_DOUBLE_EQ(def.pad.solref_timeconst, 0.01);
  EXPECT_DOUBLE_EQ(def.shake.amplitude, 0.02);
  EXPECT_EQ(def.shake.cycles, 3);
  EXPECT_EQ(def.table_center, Eigen::Vector2d(1.0, -0.5));
  EXPECT_DOUBLE_EQ(def.park_position.z(), 2.0);
}

TEST(GripperDefTest, RoundTripsThroughJson) {
  GripperDef def;
  def.max_opening = 0.09;
  def.pad.torsional_friction = 0.02;
  def.shake.frequency = 3.5;
  def.table_size = Eigen::Vector2d(0.5, 0.25);
  def.hold_check = false;
  def.lift_check_looks = 1;
  const json j = GripperDefToJson(def);
  const GripperDef back = ParseGripperDef(j, "cell.json", "gripper");
  EXPECT_EQ(GripperDefToJson(back), j);
  EXPECT_FALSE(back.hold_check);
  EXPECT_EQ(back.lift_check_looks, 1);
  EXPECT_DOUBLE_EQ(back.max_opening, 0.09);
  EXPECT_DOUBLE_EQ(back.table_size.y(), 0.25);
}

TEST(GripperDefTest, ErrorsNameFilePathAndValue) {
  EXPECT_EQ(ErrorOf(json::parse(R"({"grip_force": -5})")),
            "cell.json: gripper.grip_force: expected a number in (0, 10000], got -5");
  EXPECT_EQ(ErrorOf(json::parse(R"({"finger_lenght": 0.03})"))
                .rfind("cell.json: gripper.finger_lenght: unknown key", 0),
            0u);
  EXPECT_EQ(ErrorOf(json::parse(R"({"max_opening": "wide"})")),
            "cell.json: gripper.max_opening: expected a finite number, got \"wide\"");
  EXPECT_EQ(ErrorOf(json::parse(R"({"pad": {"condim": 5}})")),
            "cell.json: gripper.pad.condim: expected 1, 3, 4 or 6, got 5");
  EXPECT_EQ(ErrorOf(json::parse(R"({"pad": {"condim": 4.5}})")),
            "cell.json: gripper.pad.condim: expected an integer in [1, 6], got 4.5");
  EXPECT_EQ(ErrorOf(json::parse(R"({"shake": {"speed": 1}})"))
                .rfind("cell.json: gripper.shake.speed: unknown key", 0),
            0u);
  EXPECT_EQ(ErrorOf(json::parse(R"({"table_size": [0.4, 0]})")),
            "cell.json: gripper.table_size[1]: expected a number in (0, 100], got 0");
  EXPECT_EQ(ErrorOf(json::parse(R"({"table_center": [0.4]})")),
            "cell.json: gripper.table_center: expected an array of 2 numbers, got [0.4]");
  EXPECT_EQ(ErrorOf(json::parse(R"({"pad": {"solimp_dmin": 0.99, "solimp_dmax": 0.9}})"))
                .rfind("cell.json: gripper.pad.solimp_dmin: must not exceed solimp_dmax", 0),
            0u);
  EXPECT_NE(ErrorOf(json::parse(R"({"park_position": [0, 0, 0.1]})")).find("park_position"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(json::parse(R"({"hold_check": 1})")),
            "cell.json: gripper.hold_check: expected true or false, got 1");
  EXPECT_EQ(ErrorOf(json::parse(R"({"lift_check_looks": 3})")),
            "cell.json: gripper.lift_check_looks: expected an integer in [1, 2], got 3");
  EXPECT_EQ(ErrorOf(json::parse(R"([1, 2])")), "cell.json: gripper: expected an object, got [1,2]");
}

TEST(GripperDefTest, RejectsNonFiniteNumbers) {
  json j = json::object();
  j["pad_friction"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ErrorOf(j).find("gripper.pad_friction: expected a finite number"), std::string::npos);
  j = json::object();
  j["park_position"] = {0.0, std::numeric_limits<double>::infinity(), 1.0};
  EXPECT_NE(ErrorOf(j).find("gripper.park_position[1]: expected a finite number"),
            std::string::npos);
}

TEST(GripperDefTest, ToGrasperCopiesThePlannerParameters) {
  GripperDef def;
  def.finger_length = 0.05;
  def.max_opening = 0.08;
  const core::Grasper g = ToGrasper(def);
  EXPECT_DOUBLE_EQ(g.finger_length, 0.05);
  EXPECT_DOUBLE_EQ(g.finger_thickness, 0.01);
  EXPECT_DOUBLE_EQ(g.max_opening, 0.08);
  EXPECT_DOUBLE_EQ(g.friction, 0.8);
}

}  // namespace
}  // namespace binpick::sim
