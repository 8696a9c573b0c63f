#include "sim/render/replay_recorder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

Scenario TinyScenario() {
  return LoadScenario(std::string(BINPICK_SOURCE_DIR) + "/tests/data/trials_tiny.json");
}

// The record without its wall-clock times (which differ from run to run).
std::string WithoutClocks(nlohmann::ordered_json j) {
  for (const char* key : {"wall_time_s", "planning_time_s"}) j.erase(key);
  return j.dump();
}

// A closed grid of a unit square's top and bottom: 2 * 2 * n * n faces.
ReplayMesh GridMesh(int n) {
  ReplayMesh m;
  for (int z = 0; z < 2; ++z) {
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        m.vertices.insert(m.vertices.end(), {static_cast<float>(i) / static_cast<float>(n),
                                             static_cast<float>(j) / static_cast<float>(n),
                                             static_cast<float>(z)});
      }
    }
  }
  const auto at = [n](int z, int i, int j) {
    return static_cast<std::uint32_t>(z * (n + 1) * (n + 1) + i * (n + 1) + j);
  };
  for (int z = 0; z < 2; ++z) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        m.faces.insert(m.faces.end(), {at(z, i, j), at(z, i + 1, j), at(z, i + 1, j + 1)});
        m.faces.insert(m.faces.end(), {at(z, i, j), at(z, i + 1, j + 1), at(z, i, j + 1)});
      }
    }
  }
  return m;
}

TEST(ReplayRecorderTest, SmallMeshesAreKeptLargeOnesSimplified) {
  const ReplayMesh small = GridMesh(4);
  const ReplayMesh same = SimplifyMesh(small, 100);
  EXPECT_EQ(same.faces, small.faces);
  EXPECT_EQ(same.vertices, small.vertices);

  const ReplayMesh large = GridMesh(60);  // 14,400 faces
  const ReplayMesh simple = SimplifyMesh(large, 2000);
  EXPECT_LE(simple.faces.size() / 3, 2000u);
  EXPECT_GT(simple.faces.size() / 3, 100u);
  for (const std::uint32_t f : simple.faces) EXPECT_LT(f, simple.vertices.size() / 3);
  // Clustered vertices stay inside the original's bounds.
  for (const float v : simple.vertices) {
    EXPECT_GE(v, -1e-6f);
    EXPECT_LE(v, 1.0f + 1e-6f);
  }
}

TEST(ReplayRecorderTest, RecordsEveryPhaseWithoutChangingTheTrial) {
  const Scenario scenario = TinyScenario();
  const std::vector<std::string> criteria = {"paper", "centroid"};
  PickTrial plain(scenario);
  const std::vector<PickTrialResult> expected = plain.Run(3, 0, criteria);

  PickTrial watched(scenario);
  ReplayRecorder recorder(watched.scene().model());
  recorder.Begin();
  watched.set_observer(&recorder);
  const std::vector<PickTrialResult> got = watched.Run(3, 0, criteria);
  ASSERT_EQ(got.size(), expected.size());
  for (size_t c = 0; c < got.size(); ++c) {
    EXPECT_EQ(WithoutClocks(PickTrialResultToJson(got[c])),
              WithoutClocks(PickTrialResultToJson(expected[c])))
        << criteria[c];
  }

  const Replay& replay = recorder.replay();
  const ReplayScene& scene = replay.scene;
  // Every part and the gripper move; the mesh geoms share their meshes.
  EXPECT_GE(scene.bodies.size(), watched.scene().parts().size() + 3);
  std::set<int> mesh_ids;
  int mesh_geoms = 0;
  for (const ReplayGeom& g : scene.geoms) {
    if (g.mesh >= 0) {
      mesh_ids.insert(g.mesh);
      ++mesh_geoms;
    }
  }
  EXPECT_EQ(mesh_ids.size(), scene.meshes.size());
  EXPECT_GT(mesh_geoms, 0);

  const size_t pose_size = 7 * scene.bodies.size();
  ASSERT_FALSE(replay.pile.phases.empty());
  EXPECT_EQ(replay.pile.phases.front().first, "settle");
  EXPECT_GT(replay.pile.frames(), 2);
  EXPECT_EQ(replay.pile.poses.size(), pose_size * static_cast<size_t>(replay.pile.frames()));
  ASSERT_FALSE(replay.parts.empty());
  EXPECT_GT(replay.parts[0].points.size(), 30u);
  EXPECT_EQ(replay.parts[0].points.size(), 3 * replay.parts[0].kinds.size());

  for (const PickTrialResult& r : got) {
    if (!r.execution) continue;
    const auto track = replay.picks.find(r.criterion);
    ASSERT_NE(track, replay.picks.end()) << r.criterion;
    const ReplayTrack& t = track->second;
    std::vector<std::string> names;
    for (const auto& p : t.phases) names.push_back(p.first);
    EXPECT_EQ(names.front(), "approach");
    EXPECT_NE(std::find(names.begin(), names.end(), "close"), names.end());
    if (r.outcome == PickOutcome::kSuccess) {
      EXPECT_EQ(names.back(), "place");
      // About 30 frames per simulated second.
      EXPECT_NEAR(t.frames(), 30.0 * r.execution->sim_time, 0.1 * 30.0 * r.execution->sim_time + 8);
    }
    EXPECT_EQ(t.poses.size(), pose_size * static_cast<size_t>(t.frames()));
    for (size_t f = 1; f < t.times.size(); ++f) EXPECT_GT(t.times[f], t.times[f - 1]);
    EXPECT_FALSE(replay.ranked.at(r.criterion).empty());
  }
}

TEST(ReplayRecorderTest, BadFrameRatesAreErrors) {
  const Scenario scenario = TinyScenario();
  PickTrial trial(scenario);
  EXPECT_THROW(ReplayRecorder(trial.scene().model(), 0.0), std::invalid_argument);
  EXPECT_THROW(ReplayRecorder(trial.scene().model(), -30.0), std::invalid_argument);
}

}  // namespace
}  // namespace binpick::sim
