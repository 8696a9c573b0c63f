#include "sim/scene/mujoco_handles.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "tests/sim/scene/no_mujoco_warnings.h"

namespace binpick::sim {
namespace {

constexpr const char* kBoxesOnPlane = R"(
<mujoco>
  <option timestep="0.002"/>
  <size nconmax="200" njmax="800" nstack="200000"/>
  <worldbody>
    <geom type="plane" size="0 0 1"/>
    <body pos="0 0 0.2" euler="0.3 0.2 0.1"><freejoint/><geom type="box" size="0.05 0.04 0.03" density="7850"/></body>
    <body pos="0.01 0 0.4" euler="0.1 0.5 0.1"><freejoint/><geom type="box" size="0.05 0.04 0.03" density="7850"/></body>
    <body pos="0 0.02 0.6"><freejoint/><geom type="cylinder" size="0.03 0.05" density="7850"/></body>
  </worldbody>
</mujoco>)";

TEST_F(NoMujocoWarnings, CompilesInlineModel) {
  ModelPtr model = CompileMjcf(kBoxesOnPlane);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->nbody, 4);
  DataPtr data = MakeData(*model);
  for (int i = 0; i < 500; ++i) mj_step(model.get(), data.get());
  EXPECT_EQ(DescribeDataWarnings(*data), "");
}

TEST_F(NoMujocoWarnings, CompileErrorThrowsWithMujocoMessage) {
  try {
    CompileMjcf("<mujoco><worldbody><geom type=\"box\" size=\"-1\"/></worldbody></mujoco>");
    FAIL() << "expected MujocoError";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot compile"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      CompileMjcf("<mujoco><worldbody><body><freejoint/><geom type=\"mesh\" mesh=\"nope\"/></body>"
                  "</worldbody></mujoco>"),
      MujocoError);
}

TEST_F(NoMujocoWarnings, SameStateGivesBitwiseIdenticalTrajectories) {
  ModelPtr model = CompileMjcf(kBoxesOnPlane);
  DataPtr a = MakeData(*model), b = MakeData(*model);
  for (int i = 0; i < 1500; ++i) {
    mj_step(model.get(), a.get());
    mj_step(model.get(), b.get());
  }
  EXPECT_EQ(std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * model->nq), 0);
  mj_resetData(model.get(), b.get());
  for (int i = 0; i < 1500; ++i) mj_step(model.get(), b.get());
  EXPECT_EQ(std::memcmp(a->qpos, b->qpos, sizeof(mjtNum) * model->nq), 0);
}

// Steps a copy made by CopyDataInUse into an mjData full of NaN garbage, and one made by
// mj_copyData, from the same mid-fall state with contacts: bit-identical, so no step reads
// the rows that CopyDataInUse leaves out.
void ExpectCopyInUseStepsLikeFullCopy(const std::string& xml) {
  ModelPtr model = CompileMjcf(xml);
  DataPtr source = MakeData(*model);
  for (int i = 0; i < 300; ++i) mj_step(model.get(), source.get());
  ASSERT_GT(source->ncon, 0);
  ASSERT_GT(source->nefc, 0);
  DataPtr full = MakeData(*model), in_use = MakeData(*model);
  std::memset(in_use->buffer, 0xff, static_cast<size_t>(in_use->nbuffer));
  mj_copyData(full.get(), model.get(), source.get());
  CopyDataInUse(*model, *source, in_use.get());
  EXPECT_EQ(in_use->time, source->time);
  EXPECT_EQ(in_use->ncon, source->ncon);
  EXPECT_EQ(std::memcmp(in_use->contact, source->contact, sizeof(mjContact) * source->ncon), 0);
  EXPECT_EQ(std::memcmp(in_use->efc_force, source->efc_force, sizeof(mjtNum) * source->nefc), 0);
  for (int i = 0; i < 400; ++i) {
    mj_step(model.get(), full.get());
    mj_step(model.get(), in_use.get());
  }
  EXPECT_EQ(std::memcmp(in_use->qpos, full->qpos, sizeof(mjtNum) * model->nq), 0);
  EXPECT_EQ(std::memcmp(in_use->qvel, full->qvel, sizeof(mjtNum) * model->nv), 0);
  EXPECT_EQ(std::memcmp(in_use->qacc_warmstart, full->qacc_warmstart, sizeof(mjtNum) * model->nv),
            0);
  EXPECT_EQ(in_use->nefc, full->nefc);
  EXPECT_EQ(DescribeDataWarnings(*in_use), "");
}

TEST_F(NoMujocoWarnings, CopyDataInUseStepsLikeMjCopyDataNewton) {
  ExpectCopyInUseStepsLikeFullCopy(kBoxesOnPlane);
}

TEST_F(NoMujocoWarnings, CopyDataInUseStepsLikeMjCopyDataPgsElliptic) {
  // The dual solver builds the njmax x njmax matrix that the copy leaves out.
  std::string xml = kBoxesOnPlane;
  xml.replace(xml.find("<option timestep=\"0.002\"/>"), std::strlen("<option timestep=\"0.002\"/>"),
              "<option timestep=\"0.002\" solver=\"PGS\" cone=\"elliptic\"/>");
  ExpectCopyInUseStepsLikeFullCopy(xml);
}

TEST_F(NoMujocoWarnings, CopyDataInUseRefusesDataOfAnotherSize) {
  ModelPtr model = CompileMjcf(kBoxesOnPlane);
  std::string xml = kBoxesOnPlane;
  xml.replace(xml.find("njmax=\"800\""), std::strlen("njmax=\"800\""), "njmax=\"900\"");
  ModelPtr larger = CompileMjcf(xml);
  DataPtr a = MakeData(*model), b = MakeData(*larger);
  EXPECT_THROW(CopyDataInUse(*model, *a, b.get()), MujocoError);
}

TEST(MujocoHandlesTest, ContactOverflowIsRecordedAndDescribed) {
  InstallMujocoHandlers();
  std::string xml = kBoxesOnPlane;
  xml.replace(xml.find("nconmax=\"200\""), std::strlen("nconmax=\"200\""), "nconmax=\"2\"");
  ModelPtr model = CompileMjcf(xml);
  DataPtr data = MakeData(*model);
  for (int i = 0; i < 600; ++i) mj_step(model.get(), data.get());
  const std::string described = DescribeDataWarnings(*data);
  EXPECT_NE(described.find("nconmax"), std::string::npos) << described;
  // The callback recorded MuJoCo's own message on this thread.
  EXPECT_FALSE(TakeMujocoWarnings().empty());
  EXPECT_TRUE(TakeMujocoWarnings().empty());
}

TEST(MujocoHandlesTest, MujocoErrorBecomesException) {
  InstallMujocoHandlers();
  ModelPtr model = CompileMjcf(kBoxesOnPlane);
  DataPtr data = MakeData(*model);
  // mj_stackAlloc beyond the arena is an mju_error in MuJoCo 2.2.2.
  EXPECT_THROW(mj_stackAlloc(data.get(), 100000000), MujocoError);
}

TEST(MujocoHandlesTest, VersionIs222) { EXPECT_EQ(MujocoVersion(), "2.2.2"); }

}  // namespace
}  // namespace binpick::sim
