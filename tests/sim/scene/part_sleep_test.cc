#include "sim/scene/part_sleep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/scene/mujoco_handles.h"
#include "tests/sim/scene/no_mujoco_warnings.h"

namespace binpick::sim {
namespace {

// Two boxes side by side on the floor and a third stacked on the first; a mocap "pusher"
// (standing in for the gripper) parked far away.
constexpr const char* kStack = R"(
<mujoco>
  <option timestep="0.002"/>
  <size nconmax="200" njmax="800" nstack="200000"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="a" pos="0 0 0.03"><freejoint/><geom type="box" size="0.05 0.05 0.03" density="1000"/></body>
    <body name="b" pos="0.2 0 0.03"><freejoint/><geom type="box" size="0.05 0.05 0.03" density="1000"/></body>
    <body name="c" pos="0 0 0.09"><freejoint/><geom type="box" size="0.04 0.04 0.03" density="1000"/></body>
    <body name="pusher" mocap="true" pos="-0.5 0 0.03"><geom type="box" size="0.02 0.1 0.02"/></body>
  </worldbody>
</mujoco>)";

struct Stack {
  ModelPtr model = CompileMjcf(kStack);
  DataPtr data = MakeData(*model);
  int a = mj_name2id(model.get(), mjOBJ_BODY, "a");
  int b = mj_name2id(model.get(), mjOBJ_BODY, "b");
  int c = mj_name2id(model.get(), mjOBJ_BODY, "c");
  void Step(PartSleep* sleep, int n) {
    for (int i = 0; i < n; ++i) {
      mj_step(model.get(), data.get());
      if (sleep != nullptr) sleep->AfterStep(data.get());
    }
  }
  std::vector<double> Pose(int body) const {
    const int adr = model->jnt_qposadr[model->body_jntadr[body]];
    return std::vector<double>(data->qpos + adr, data->qpos + adr + 7);
  }
};

// Every test fails if MuJoCo warns (the Stack is compiled in the test body, after SetUp
// installed the handlers).
class PartSleepTest : public NoMujocoWarnings {};

TEST_F(PartSleepTest, PartsAtRestSleepAndStopCollidingWithTheFloorAndEachOther) {
  Stack s;
  s.Step(nullptr, 500);  // settle.
  EXPECT_GT(s.data->ncon, 0);
  PartSleepDef def;
  def.time_to_sleep = 0.2;
  PartSleep sleep(s.model.get(), {s.a, s.b, s.c}, def);
  sleep.Begin();
  s.Step(&sleep, 99);
  EXPECT_EQ(sleep.NumAsleep(), 0) << "asleep before time_to_sleep (100 steps)";
  s.Step(&sleep, 2);
  EXPECT_EQ(sleep.NumAsleep(), 3);
  const std::vector<double> pose_c = s.Pose(s.c);
  s.Step(&sleep, 500);
  EXPECT_EQ(s.data->ncon, 0) << "sleeping parts still collide with the floor or each other";
  EXPECT_EQ(s.Pose(s.c), pose_c) << "a sleeping part moved";
  EXPECT_GT(sleep.AsleepFraction(), 0.7);
  EXPECT_LT(sleep.AsleepFraction(), 1.0);
}

TEST_F(PartSleepTest, EndRestoresTheContactBitmasksAndTheContacts) {
  Stack s;
  s.Step(nullptr, 500);
  const int ncon_awake = s.data->ncon;
  const std::vector<int> contype(s.model->geom_contype, s.model->geom_contype + s.model->ngeom);
  const std::vector<int> conaffinity(s.model->geom_conaffinity,
                                     s.model->geom_conaffinity + s.model->ngeom);
  {
    PartSleep sleep(s.model.get(), {s.a, s.b, s.c});
    sleep.Begin();
    s.Step(&sleep, 400);
    ASSERT_EQ(sleep.NumAsleep(), 3);
    sleep.End();
    EXPECT_EQ(sleep.NumAsleep(), 0);
  }
  EXPECT_EQ(std::vector<int>(s.model->geom_contype, s.model->geom_contype + s.model->ngeom),
            contype);
  EXPECT_EQ(std::vector<int>(s.model->geom_conaffinity, s.model->geom_conaffinity + s.model->ngeom),
            conaffinity);
  s.Step(nullptr, 1);
  EXPECT_EQ(s.data->ncon, ncon_awake);
}

TEST_F(PartSleepTest, AMovingBodyWakesWhatItTouchesAndTheWakeSpreadsToWhatMovesWithIt) {
  Stack s;
  s.Step(nullptr, 500);
  PartSleepDef def;
  def.time_to_sleep = 0.2;
  PartSleep sleep(s.model.get(), {s.a, s.b, s.c}, def);
  sleep.Begin();
  s.Step(&sleep, 200);
  ASSERT_EQ(sleep.NumAsleep(), 3);
  const std::vector<double> pose_b = s.Pose(s.b);
  // The mocap pusher sweeps into box a (under c) along +x, stopping short of b.
  const int mocap = s.model->body_mocapid[mj_name2id(s.model.get(), mjOBJ_BODY, "pusher")];
  double x_a_before = s.data->xpos[3 * s.a];
  bool a_woke = false, c_woke = false;
  for (int i = 0; i < 500; ++i) {
    s.data->mocap_pos[3 * mocap] = -0.5 + 0.46 * i / 500.0;  // front face reaches x = -0.02.
    s.Step(&sleep, 1);
    a_woke = a_woke || !sleep.Asleep(s.a);
    c_woke = c_woke || !sleep.Asleep(s.c);
  }
  EXPECT_TRUE(a_woke) << "the pusher did not wake the part it touched";
  EXPECT_TRUE(c_woke) << "the part on top did not wake when its support moved";
  EXPECT_GT(s.data->xpos[3 * s.a] - x_a_before, 0.005) << "the pushed part did not move";
  EXPECT_TRUE(sleep.Asleep(s.b)) << "a part nothing touched woke";
  EXPECT_EQ(s.Pose(s.b), pose_b);
}

TEST_F(PartSleepTest, APartTouchingTheGripperNeverSleeps) {
  Stack s;
  // Park the pusher on box b, pressing it onto the floor, and keep it there.
  const int mocap = s.model->body_mocapid[mj_name2id(s.model.get(), mjOBJ_BODY, "pusher")];
  s.data->mocap_pos[3 * mocap] = 0.2;
  s.data->mocap_pos[3 * mocap + 2] = 0.06 + 0.02 - 0.0005;
  s.Step(nullptr, 500);
  PartSleepDef def;
  def.time_to_sleep = 0.2;
  PartSleep sleep(s.model.get(), {s.a, s.b, s.c}, def);
  sleep.Begin();
  s.Step(&sleep, 400);
  EXPECT_TRUE(sleep.Asleep(s.a));
  EXPECT_FALSE(sleep.Asleep(s.b));
}

TEST_F(PartSleepTest, RefusesAModelThatUsesEveryContactBit) {
  Stack s;
  s.model->geom_contype[0] = 0x7fffffff;
  EXPECT_THROW(PartSleep(s.model.get(), {s.a}), std::invalid_argument);
  s.model->geom_contype[0] = 1;
  EXPECT_THROW(PartSleep(s.model.get(), {s.model->nbody}), std::invalid_argument);
}

}  // namespace
}  // namespace binpick::sim
