#include "sim/scene/pile.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

const std::string kSource = BINPICK_SOURCE_DIR;

const Scene& PaperScene() {
  static const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/paper.json"));
  return scene;
}

bool SameQpos(const mjModel& m, const mjData& a, const mjData& b) {
  return std::memcmp(a.qpos, b.qpos, sizeof(mjtNum) * m.nq) == 0;
}

const PileResult& CachedPile(int trial);

TEST(PileTest, PaperPileSettlesInsideTheBinWithTruth) {
  const Scene& scene = PaperScene();
  const PileResult& pile = CachedPile(0);
  ASSERT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
  EXPECT_TRUE(pile.detail.empty());
  EXPECT_LT(pile.sim_time, scene.scenario().drop.settle.timeout);
  EXPECT_LE(pile.max_contacts, scene.model().nconmax / 2);
  EXPECT_LE(pile.max_constraints, scene.model().njmax / 2 + 1);
  ASSERT_EQ(pile.truth.parts.size(), scene.parts().size());
  const double hx = 0.5 * scene.scenario().bin.inner_size[0];
  double highest = -1.0;
  for (const PartTruth& t : pile.truth.parts) {
    EXPECT_TRUE(t.in_bin);
    EXPECT_LT(std::abs(t.p_WP.x()), hx + 0.2);
    EXPECT_GT(t.top_z, 0.0);
    EXPECT_LT(t.top_z, 0.5);  // a settled single layer-ish pile, far below the drop height
    highest = std::max(highest, t.top_z);
  }
  ASSERT_GE(pile.truth.topmost, 0);
  EXPECT_DOUBLE_EQ(pile.truth.parts[pile.truth.topmost].top_z, highest);
  EXPECT_FALSE(pile.truth.topmost_outline.contours.empty());
  // Nothing applied survives the settling.
  for (int k = 0; k < scene.model().nv; ++k) EXPECT_EQ(pile.data->qfrc_applied[k], 0.0);
}

// Piles of the paper scene, settled once and shared by the tests below.
const PileResult& CachedPile(int trial) {
  static PileResult piles[2] = {GeneratePile(PaperScene(), 1, 0), GeneratePile(PaperScene(), 1, 1)};
  return piles[trial];
}

TEST(PileTest, SameSeedGivesBitwiseIdenticalPile) {
  const Scene& scene = PaperScene();
  const PileResult again = GeneratePile(scene, 1, 0);
  EXPECT_EQ(again.steps, CachedPile(0).steps);
  EXPECT_TRUE(SameQpos(scene.model(), *again.data, *CachedPile(0).data));
  EXPECT_FALSE(SameQpos(scene.model(), *again.data, *CachedPile(1).data));
  EXPECT_NE(PileSeed(7, 3), PileSeed(7, 4));
  EXPECT_NE(PileSeed(7, 3), PileSeed(8, 3));
}

TEST(PileTest, OneSceneSharedByTwoThreadsGivesTheSamePiles) {
  const Scene& scene = PaperScene();
  CachedPile(0);  // settle the references first, on this thread
  PileResult in_thread[2];
  std::thread t0([&] { in_thread[0] = GeneratePile(scene, 1, 0); });
  std::thread t1([&] { in_thread[1] = GeneratePile(scene, 1, 1); });
  t0.join();
  t1.join();
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(SameQpos(scene.model(), *in_thread[i].data, *CachedPile(i).data)) << "trial " << i;
  }
}

TEST(PileTest, FortyPartsSettleWithoutBufferOverflow) {
  const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/crowded_40.json"));
  ASSERT_EQ(scene.parts().size(), 40u);
  const PileResult pile = GeneratePile(scene, 1, 0);
  EXPECT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
  EXPECT_LT(pile.max_contacts, scene.model().nconmax);
  EXPECT_LT(pile.max_constraints, scene.model().njmax);
}

TEST(PileTest, SmallAndWideBinPilesSettleInTheirBins) {
  for (const char* name : {"small_bin", "wide_bin"}) {
    SCOPED_TRACE(name);
    const Scene scene = Scene::Build(LoadScenario(kSource + "/scenarios/" + name + ".json"));
    const Scenario& sc = scene.scenario();
    const PileResult pile = GeneratePile(scene, 1, 0);
    ASSERT_EQ(pile.status, PileStatus::kSettled) << pile.detail;
    std::set<std::string> models;
    for (const PartTruth& t : pile.truth.parts) {
      SCOPED_TRACE(t.model + " " + std::to_string(t.part));
      EXPECT_TRUE(t.in_bin);
      EXPECT_LT(std::abs(t.p_WP.x()), 0.5 * sc.bin.inner_size[0]);
      EXPECT_LT(std::abs(t.p_WP.y()), 0.5 * sc.bin.inner_size[1]);
      EXPECT_GT(t.top_z, 0.0);
      EXPECT_LT(t.top_z, sc.bin.height);  // nothing is left leaning over the rim
      models.insert(t.model);
    }
    for (const char* model : {"cross_bracket", "washer", "bent_bracket"}) {
      EXPECT_EQ(models.count(model), 1u) << model;
    }
    EXPECT_GE(pile.truth.topmost, 0);
  }
}

TEST(PileTest, TooSmallContactBufferIsReportedNotHidden) {
  Scenario sc = LoadScenario(kSource + "/scenarios/paper.json");
  sc.physics.nconmax = 20;
  const Scene scene = Scene::Build(sc);
  const PileResult pile = GeneratePile(scene, 1, 0);
  EXPECT_EQ(pile.status, PileStatus::kExploded);
  EXPECT_NE(pile.detail.find("nconmax"), std::string::npos) << pile.detail;
}

TEST(PileTest, ADropThatBlowsUpIsReplacedByTheNextDraw) {
  // The paper's first drop holds: draw 0, nothing discarded, the trial's own seed.
  EXPECT_EQ(CachedPile(0).draw, 0);
  EXPECT_TRUE(CachedPile(0).discarded.empty());
  EXPECT_EQ(CachedPile(0).pile_seed, PileSeed(1, 0));
  EXPECT_EQ(PileDrawSeed(1, 0, 0), PileSeed(1, 0));
  EXPECT_NE(PileDrawSeed(1, 0, 1), PileDrawSeed(1, 0, 0));
  EXPECT_NE(PileDrawSeed(1, 0, 1), PileDrawSeed(1, 0, 2));
  EXPECT_NE(PileDrawSeed(1, 0, 1), PileDrawSeed(1, 1, 1));
  // A one-contact buffer overflows in every draw: the pile is exploded after
  // kMaxPileDraws drops, each discarded drop's reason kept.
  const Scene scene = Scene::Build(ParseScenario(nlohmann::json::parse(R"({
    "bin": {"inner_size": [0.3, 0.3], "height": 0.3},
    "workpieces": [{"model": "hex_nut", "count": 1}, {"model": "gear_blank", "count": 1}],
    "drop": {"height": [0.02, 0.1], "region": [0.2, 0.2]},
    "physics": {"nconmax": 1}
  })"),
                                                 "diverging.json"));
  const PileResult pile = GeneratePile(scene, 3, 0);
  ASSERT_EQ(pile.status, PileStatus::kExploded);
  EXPECT_EQ(pile.draw, kMaxPileDraws - 1);
  ASSERT_EQ(pile.discarded.size(), static_cast<size_t>(kMaxPileDraws - 1));
  EXPECT_EQ(pile.discarded[0].rfind("draw 0: ", 0), 0u) << pile.discarded[0];
  EXPECT_EQ(pile.pile_seed, PileDrawSeed(3, 0, kMaxPileDraws - 1));
}

TEST(PileTest, PartsThrownOutOfALowBinAreLost) {
  Scenario sc = ParseScenario({{"bin", {{"height", 0.02}}},
                               {"workpieces", {{{"model", "dowel_pin"}, {"count", 3}}}},
                               {"drop", {{"height", {0.3, 0.4}}, {"max_speed", 4.0}}}},
                              "lost.json");
  const Scene scene = Scene::Build(sc);
  const PileResult pile = GeneratePile(scene, 3, 0);
  EXPECT_EQ(pile.status, PileStatus::kLostParts)
      << PileStatusName(pile.status) << ": " << pile.detail;
  EXPECT_NE(pile.detail.find("dowel_pin"), std::string::npos);
}

TEST(PileTest, ATimeoutIsReportedAsNotSettled) {
  Scenario sc = LoadScenario(kSource + "/scenarios/single_part.json");
  sc.drop.settle.timeout = 0.05;  // still falling
  const PileResult pile = GeneratePile(Scene::Build(sc), 1, 0);
  EXPECT_EQ(pile.status, PileStatus::kNotSettled);
  EXPECT_NE(pile.detail.find("timeout"), std::string::npos);
}

TEST(PileTest, StatusNames) {
  EXPECT_STREQ(PileStatusName(PileStatus::kSettled), "settled");
  EXPECT_STREQ(PileStatusName(PileStatus::kNotSettled), "not_settled");
  EXPECT_STREQ(PileStatusName(PileStatus::kExploded), "exploded");
  EXPECT_STREQ(PileStatusName(PileStatus::kLostParts), "lost_parts");
}

}  // namespace
}  // namespace binpick::sim
