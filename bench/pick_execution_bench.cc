// Slip and cost of one pick under different solver settings (README "Gripper" figures).
//
// Scenes: the 6 x 4 x 3 cm steel box grasped across its width at its centre, and a
// 20 x 2 x 2 cm steel bar grasped 8 cm off its centre, both at the default 60 N grip.
// Counters: slip after the lift and after the transport (mm, degrees), success (1/0),
// microseconds per simulation step, simulated seconds of the pick.
#include <benchmark/benchmark.h>

#include <string>

#include "sim/pick/execution.h"
#include "tests/sim/pick/pick_test_scenes.h"

namespace binpick::sim {
namespace {

using testing::TestPhysics;

void BM_Pick(benchmark::State& state) {
  const bool bar = state.range(0) == 1;
  TestPhysics physics;
  physics.noslip_iterations = static_cast<int>(state.range(1));
  static const char* const kSolvers[] = {"Newton", "CG", "PGS"};
  physics.solver = kSolvers[state.range(2)];
  physics.timestep = static_cast<double>(state.range(3)) * 1e-3;
  physics.cone = state.range(4) == 0 ? "elliptic" : "pyramidal";
  physics.impratio = state.range(4) == 0 ? 10.0 : 1.0;
  const Eigen::Vector3d half =
      bar ? Eigen::Vector3d(0.1, 0.01, 0.01) : Eigen::Vector3d(0.03, 0.02, 0.015);
  const double grasp_x = bar ? 0.08 : 0.0;
  const double aperture = 2.0 * half.y();
  const GripperDef def;
  const std::string xml =
      testing::SceneXml(testing::BoxPart("part0", half, 0.0, 0.0), def, physics);
  PickResult result;
  for (auto _ : state) {
    state.PauseTiming();
    testing::LoadedScene scene = testing::LoadScene(xml);
    testing::Settle(*scene.model, scene.data.get(), 0.2);
    const GripperIds ids = FindGripperIds(*scene.model);
    PickRequest request;
    request.center_W = Eigen::Vector2d(grasp_x, 0.0);
    request.aperture = aperture;
    request.part_top_z = 2.0 * half.z();
    request.tip_z = DescentTipHeight(def, request.part_top_z, 0.0);
    request.target_body = 1;
    request.part_bodies = {1};
    request.rim_z = 0.1;
    state.ResumeTiming();
    result = ExecutePick(*scene.model, scene.data.get(), ids, def, request);
  }
  state.counters["success"] = result.outcome == PickOutcome::kSuccess ? 1.0 : 0.0;
  state.counters["lift_mm"] = result.after_lift ? result.after_lift->slip_mm : -1.0;
  state.counters["lift_deg"] = result.after_lift ? result.after_lift->slip_deg : -1.0;
  state.counters["transport_mm"] = result.after_transport ? result.after_transport->slip_mm : -1.0;
  state.counters["transport_deg"] =
      result.after_transport ? result.after_transport->slip_deg : -1.0;
  state.counters["step_us"] =
      result.steps > 0 ? 1e6 * result.wall_time / static_cast<double>(result.steps) : 0.0;
  state.counters["sim_s"] = result.sim_time;
  state.SetLabel(std::string(bar ? "bar_off_centre" : "box") + " " + physics.cone + " " +
                 physics.solver + " noslip" + std::to_string(physics.noslip_iterations) + " dt" +
                 std::to_string(state.range(3)) + "ms");
}

// Args: part (0 box, 1 bar), noslip iterations, solver (0 Newton, 1 CG, 2 PGS),
// timestep (ms), cone (0 elliptic + impratio 10, 1 pyramidal + impratio 1).
BENCHMARK(BM_Pick)
    ->ArgsProduct({{0, 1}, {0, 5}, {0, 1, 2}, {2, 4}, {0}})
    ->Args({0, 0, 2, 4, 1})
    ->Args({1, 0, 2, 4, 1})
    ->Args({0, 0, 0, 2, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace binpick::sim

BENCHMARK_MAIN();
