#include "sim/pick/gripper_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "tests/sim/pick/pick_test_scenes.h"

namespace binpick::sim {
namespace {

using testing::LoadScene;
using testing::SceneXml;

// Sum of the normal forces between any geom of body `body` and geom `b`.
double ContactForce(const mjModel& m, mjData* d, int body, int b) {
  double total = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((m.geom_bodyid[c.geom1] == body && c.geom2 == b) ||
        (c.geom1 == b && m.geom_bodyid[c.geom2] == body)) {
      mjtNum f[6];
      mj_contactForce(&m, d, i, f);
      total += f[0];
    }
  }
  return total;
}

void Close(const mjModel& m, mjData* d, const GripperIds& ids, double seconds) {
  const double c_max = m.actuator_ctrlrange[2 * ids.actuator[0] + 1];
  const long n = std::lround(seconds / m.opt.timestep);
  for (long i = 0; i < n; ++i) {
    // Ramp the set point at 5 cm/s, like the pick's closing.
    const double c = std::min(c_max, 0.05 * d->time);
    d->ctrl[ids.actuator[0]] = d->ctrl[ids.actuator[1]] = c;
    mj_step(&m, d);
  }
}

// The default gripper alone in the scene.
class GripperAloneTest : public ::testing::Test {
 protected:
  GripperDef def;
  testing::LoadedScene scene = LoadScene(SceneXml("", def));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  const GripperIds ids = FindGripperIds(m);
};

TEST(GripperModelTest, CompilesWithEveryElementFromTheDefinition) {
  GripperDef def;
  def.finger_length = 0.05;
  def.pad.condim = 6;
  def.grip_force = 45.0;
  testing::LoadedScene scene = LoadScene(SceneXml("", def));
  const mjModel& m = *scene.model;
  const GripperIds ids = FindGripperIds(m);
  EXPECT_GE(ids.mocap, 0);
  EXPECT_EQ(m.nu, 2);
  for (int i = 0; i < 2; ++i) {
    const int g = ids.finger_geom[i];
    EXPECT_EQ(m.geom_condim[g], 6);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * g], def.pad_friction);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * g + 1], def.pad.torsional_friction);
    EXPECT_DOUBLE_EQ(m.geom_size[3 * g], 0.025);  // half of finger_length.
    EXPECT_DOUBLE_EQ(m.geom_size[3 * g + 1], 0.5 * def.finger_thickness);
    EXPECT_DOUBLE_EQ(m.geom_size[3 * g + 2], 0.5 * def.finger_depth);
    EXPECT_EQ(m.geom_group[g], kGripperGeomGroup);
    EXPECT_DOUBLE_EQ(m.actuator_forcerange[2 * ids.actuator[i]], -45.0);
    EXPECT_DOUBLE_EQ(m.actuator_forcerange[2 * ids.actuator[i] + 1], 45.0);
    EXPECT_NEAR(m.body_mass[ids.finger_body[i]], def.finger_mass, 1e-12);
    // Fingers start fully open: q = half of max_opening.
    EXPECT_DOUBLE_EQ(m.qpos0[ids.finger_qpos[i]], 0.5 * def.max_opening);
  }
  EXPECT_NEAR(m.body_mass[ids.hand_body], def.hand_mass, 1e-12);
  EXPECT_EQ(m.geom_group[ids.table_geom], kTableGeomGroup);
  EXPECT_DOUBLE_EQ(m.geom_size[3 * ids.table_geom], 0.5 * def.table_size.x());
}

TEST(GripperModelTest, PadContactsTakeThePadsParameters) {
  // A pad against a geom with MuJoCo's default solref (0.02 s): the contact must use the
  // pad's 0.004 s (priority), not the average of the two.
  GripperDef def;
  def.park_position = Eigen::Vector3d(0.0, 0.0, 0.5);
  const std::string block =
      "<geom name=\"block\" type=\"box\" size=\"0.03 0.02 0.05\" pos=\"0 0 0.53\" "
      "friction=\"0.3 0.001 0.0001\"/>\n";
  testing::LoadedScene scene = LoadScene(SceneXml(block, def));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  const GripperIds ids = FindGripperIds(m);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(m.geom_priority[ids.finger_geom[i]], 1);
  Close(m, d, ids, 1.0);
  int pad_contacts = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool pad = c.geom1 == ids.finger_geom[0] || c.geom1 == ids.finger_geom[1] ||
                     c.geom2 == ids.finger_geom[0] || c.geom2 == ids.finger_geom[1];
    if (!pad) continue;
    ++pad_contacts;
    EXPECT_DOUBLE_EQ(c.solref[0], def.pad.solref_timeconst);
    EXPECT_DOUBLE_EQ(c.friction[0], def.pad_friction);
    EXPECT_DOUBLE_EQ(c.solimp[0], def.pad.solimp_dmin);
  }
  EXPECT_GT(pad_contacts, 0);
}

TEST_F(GripperAloneTest, FingerFacesAreAtTheSlideValues) {
  d->qpos[ids.finger_qpos[0]] = 0.02;
  d->qpos[ids.finger_qpos[1]] = 0.035;
  mj_forward(&m, d);
  // Face of finger 1 at y = -q1, of finger 2 at y = +q2 in the hand frame (aligned here).
  const double hand_y = d->xpos[3 * ids.hand_body + 1];
  const double face1 = d->geom_xpos[3 * ids.finger_geom[0] + 1] + 0.5 * def.finger_thickness;
  const double face2 = d->geom_xpos[3 * ids.finger_geom[1] + 1] - 0.5 * def.finger_thickness;
  EXPECT_NEAR(face1 - hand_y, -0.02, 1e-12);
  EXPECT_NEAR(face2 - hand_y, 0.035, 1e-12);
  // Fingertips at the hand origin's height.
  EXPECT_NEAR(d->geom_xpos[3 * ids.finger_geom[0] + 2] - 0.5 * def.finger_depth,
              d->xpos[3 * ids.hand_body + 2], 1e-12);
}

TEST(GripperModelTest, ClosedFingersPressAtTheGripForce) {
  // A fixed 4 cm wide block between the fingers of the parked hand.
  GripperDef def;
  def.park_position = Eigen::Vector3d(0.0, 0.0, 0.5);
  const std::string block =
      "<geom name=\"block\" type=\"box\" size=\"0.03 0.02 0.05\" pos=\"0 0 0.53\"/>\n";
  testing::LoadedScene scene = LoadScene(SceneXml(block, def));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  const GripperIds ids = FindGripperIds(m);
  const int block_geom = mj_name2id(&m, mjOBJ_GEOM, "block");
  Close(m, d, ids, 2.0);
  EXPECT_EQ(testing::WarningCount(*d), 0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(d->actuator_force[ids.actuator[i]], -def.grip_force, 1e-9);
    EXPECT_NEAR(ContactForce(m, d, ids.finger_body[i], block_geom), def.grip_force,
                0.05 * def.grip_force);
  }
  const double opening = d->qpos[ids.finger_qpos[0]] + d->qpos[ids.finger_qpos[1]];
  EXPECT_LT(opening, 0.04);
  EXPECT_GT(opening, 0.04 - 0.004);  // less than 2 mm penetration per pad at 60 N.
}

TEST(GripperModelTest, EmptyFingersCloseToTheStop) {
  testing::LoadedScene scene = LoadScene(SceneXml("", {}));
  const mjModel& m = *scene.model;
  mjData* d = scene.data.get();
  const GripperIds ids = FindGripperIds(m);
  Close(m, d, ids, 2.0);
  EXPECT_EQ(testing::WarningCount(*d), 0);
  const double opening = d->qpos[ids.finger_qpos[0]] + d->qpos[ids.finger_qpos[1]];
  // The stop is a soft limit constraint: the 60 N grip sinks each finger about 1 mm in.
  EXPECT_NEAR(opening, 0.0, 3e-3);
}

TEST_F(GripperAloneTest, HandFollowsTheMocapBody) {
  const Eigen::Vector3d target = def.park_position + Eigen::Vector3d(0.05, -0.03, -0.1);
  const double yaw = 0.7;
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * ids.mocap + k] = target[k];
  d->mocap_quat[4 * ids.mocap] = std::cos(0.5 * yaw);
  d->mocap_quat[4 * ids.mocap + 3] = std::sin(0.5 * yaw);
  testing::Settle(m, d, 1.0);
  EXPECT_EQ(testing::WarningCount(*d), 0);
  const Eigen::Vector3d hand(d->xpos + 3 * ids.hand_body);
  EXPECT_LT((hand - target).norm(), 1e-3);  // the weld holds the hand's weight.
  const double hand_yaw =
      2.0 * std::atan2(d->xquat[4 * ids.hand_body + 3], d->xquat[4 * ids.hand_body]);
  EXPECT_NEAR(hand_yaw, yaw, 1e-3);
}

TEST(GripperModelTest, InsertAddsMissingSectionsAndRejectsOtherDocuments) {
  const GripperMjcf g = BuildGripperMjcf({});
  const std::string xml = InsertGripperMjcf("<mujoco><worldbody></worldbody></mujoco>", g);
  EXPECT_NE(xml.find("<actuator>"), std::string::npos);
  EXPECT_NE(xml.find("<equality>"), std::string::npos);
  EXPECT_NE(xml.find("gripper_weld"), std::string::npos);
  EXPECT_LT(xml.find("gripper_hand"), xml.find("</worldbody>"));
  EXPECT_NO_THROW(LoadScene(xml));
  EXPECT_THROW(InsertGripperMjcf("<mujoco></mujoco>", g), core::InputError);
  EXPECT_THROW(InsertGripperMjcf("<worldbody></worldbody>", g), core::InputError);
}

TEST(GripperModelTest, FindGripperIdsNamesTheMissingElement) {
  testing::LoadedScene scene =
      LoadScene("<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody></mujoco>");
  try {
    FindGripperIds(*scene.model);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gripper_mocap"), std::string::npos);
  }
}

}  // namespace
}  // namespace binpick::sim
