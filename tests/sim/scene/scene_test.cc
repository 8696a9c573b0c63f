#include "sim/scene/scene.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "sim/scene/pile.h"
#include "tests/sim/scene/no_mujoco_warnings.h"

namespace binpick::sim {
namespace {

using core::Vec3;
namespace fs = std::filesystem;

const std::string kSource = BINPICK_SOURCE_DIR;

// Fails the test on any MuJoCo warning printed while it ran.
class SceneTest : public NoMujocoWarnings {};

TEST_F(SceneTest, BuildsBinAndPartsWithNamesAndGroups) {
  const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/paper.json"));
  const mjModel& m = scene.model();
  EXPECT_EQ(static_cast<int>(scene.parts().size()), scene.scenario().PartCount());
  for (const char* name :
       {"ground", "bin_wall_xneg", "bin_wall_xpos", "bin_wall_yneg", "bin_wall_ypos"}) {
    const int id = mj_name2id(&m, mjOBJ_GEOM, name);
    ASSERT_GE(id, 0) << name;
    EXPECT_EQ(m.geom_group[id], kBinGeomGroup);
  }
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    const ScenePart& p = scene.parts()[i];
    EXPECT_EQ(mj_name2id(&m, mjOBJ_BODY, ("part" + std::to_string(i)).c_str()), p.body_id);
    EXPECT_EQ(p.geom_count, static_cast<int>(scene.workpieces()[p.workpiece].pieces.size()));
    for (int g = p.first_geom; g < p.first_geom + p.geom_count; ++g) {
      EXPECT_EQ(m.geom_bodyid[g], p.body_id);
      EXPECT_EQ(m.geom_group[g], kPartGeomGroup);
    }
    // Mass from density: MuJoCo's body mass equals density x our volume.
    EXPECT_NEAR(m.body_mass[p.body_id], 7850.0 * scene.workpieces()[p.workpiece].volume,
                2e-3 * m.body_mass[p.body_id]);
  }
  EXPECT_TRUE(scene.warnings().empty());
}

TEST_F(SceneTest, EveryModelRestsStablyOnThePlane) {
  for (const std::string& name : BuiltinModelNames()) {
    SCOPED_TRACE(name);
    Scenario sc =
        ParseScenario({{"workpieces", {{{"model", name}}}}, {"drop", {{"height", {0.01, 0.05}}}}},
                      name + ".json");
    sc.drop.settle.creep_damping = 0.0;  // it must rest by contact alone
    const Scene scene = Scene::Build(sc);
    PileResult pile = GeneratePile(scene, 5, 0);
    ASSERT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
    // One more second untouched: it stays put (< 1 mm, < 1 degree) and nothing warns.
    const Vec3 p0 = scene.PartPosition(*pile.data, 0);
    const Eigen::Quaterniond q0 = scene.PartOrientation(*pile.data, 0);
    const int steps = static_cast<int>(1.0 / scene.model().opt.timestep);
    for (int i = 0; i < steps; ++i) mj_step(&scene.model(), pile.data.get());
    EXPECT_EQ(DescribeDataWarnings(*pile.data), "");
    EXPECT_LT((scene.PartPosition(*pile.data, 0) - p0).norm(), 1e-3);
    EXPECT_LT(scene.PartOrientation(*pile.data, 0).angularDistance(q0), M_PI / 180);
    EXPECT_LT(pile.truth.parts[0].top_z, 0.2);
    EXPECT_GT(pile.truth.parts[0].top_z, 0.005);
  }
}

TEST_F(SceneTest, ResetDataGivesTheStateOfAFreshData) {
  const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/single_part.json"));
  const mjModel& m = scene.model();
  DataPtr fresh = scene.MakeData();
  // A pile's data, used: parts moved, contacts made, warnings counted, then reset.
  PileResult used = GeneratePile(scene, 3, 0);
  ASSERT_GT(used.data->time, 0.0);
  used.data->warning[mjWARN_BADQACC].number = 1;
  scene.ResetData(used.data.get());
  mjData* reset = used.data.get();
  EXPECT_EQ(reset->time, 0.0);
  EXPECT_EQ(reset->warning[mjWARN_BADQACC].number, 0);
  EXPECT_EQ(reset->ncon, fresh->ncon);
  EXPECT_EQ(std::memcmp(reset->qpos, fresh->qpos, sizeof(mjtNum) * m.nq), 0);
  EXPECT_EQ(std::memcmp(reset->qvel, fresh->qvel, sizeof(mjtNum) * m.nv), 0);
  EXPECT_EQ(std::memcmp(reset->xpos, fresh->xpos, sizeof(mjtNum) * 3 * m.nbody), 0);
  // And both fall alike, bit for bit.
  for (int i = 0; i < 200; ++i) {
    mj_step(&m, fresh.get());
    mj_step(&m, reset);
  }
  EXPECT_EQ(std::memcmp(reset->qpos, fresh->qpos, sizeof(mjtNum) * m.nq), 0);
}

TEST_F(SceneTest, ExportedMjcfLoadsFromDiskWithThePileInPlace) {
  const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/paper.json"));
  const PileResult pile = GeneratePile(scene, 2, 0);
  ASSERT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
  const MjcfExport out = ExportMjcf(scene, *pile.data, "pile_meshes");
  const fs::path dir = fs::path(testing::TempDir()) / "scene_export";
  fs::create_directories(dir / "pile_meshes");
  for (const VirtualFile& f : out.files) std::ofstream(dir / f.name, std::ios::binary) << f.content;
  std::ofstream(dir / "pile.xml") << out.xml;

  char error[1000] = "";
  ModelPtr loaded(mj_loadXML((dir / "pile.xml").c_str(), nullptr, error, sizeof(error)));
  ASSERT_TRUE(loaded) << error;
  EXPECT_EQ(loaded->nbody, scene.model().nbody);
  EXPECT_EQ(loaded->ngeom, scene.model().ngeom);
  DataPtr data = MakeData(*loaded);
  mj_forward(loaded.get(), data.get());
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    const int b = scene.parts()[i].body_id;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(data->xpos[3 * b + k], pile.data->xpos[3 * b + k], 1e-9);
  }
  // It rests: a short run from the exported state moves no part by more than 5 mm.
  for (int s = 0; s < 100; ++s) mj_step(loaded.get(), data.get());
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    const int b = scene.parts()[i].body_id;
    const Vec3 a(data->xpos + 3 * b), c(pile.data->xpos + 3 * b);
    EXPECT_LT((a - c).norm(), 5e-3) << "part " << i;
  }
}

TEST_F(SceneTest, ExtrasAreSplicedIn) {
  SceneExtras extras;
  extras.worldbody =
      "<body name=\"table\" pos=\"1.2 0 0\"><geom type=\"box\" size=\"0.2 0.2 0.1\"/></body>\n";
  const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/single_part.json"), extras);
  EXPECT_GE(mj_name2id(&scene.model(), mjOBJ_BODY, "table"), 0);
}

}  // namespace
}  // namespace binpick::sim
