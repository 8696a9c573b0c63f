// Cost of one simulated laser-sensor measurement, against the real sensor's 1 ms.
//
// Scene: a 75 cm bin (walls, floor) holding 20 convex mesh parts (ellipsoids of about
// 20 x 10 x 5 cm, at seeded random poses in the bottom 30 cm) whose triangle count per
// part is the benchmark argument; the paper's parts have 24-236 triangles each. Aims are
// uniform over the bin. Counters:
//   us_per_point     simulated cost of one measurement, microseconds
//   speedup_vs_1ms   real sensor time / simulated time (>= 100 is the target)
//   rays_per_point   rays cast per measurement (beam sub-rays + occlusion rays)
// BM_NaiveMjRay casts the same number of rays with mj_ray (every geom, every triangle):
// the cost the broad phase removes.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "core/checks.h"
#include "sim/sensor/laser_sensor.h"
#include "sim/sensor/study_scenes.h"

namespace binpick::sim {
namespace {

// UV ellipsoid with about `triangles` triangles, as inline MJCF mesh attributes.
std::string EllipsoidMesh(const std::string& name, int triangles) {
  // 2 * nu * (nv - 1) triangles with nv = nu / 2.
  int nu = 4;
  while (2 * (nu + 2) * ((nu + 2) / 2 - 1) <= triangles) nu += 2;
  const int nv = nu / 2;
  std::ostringstream v, f;
  v << "0 0 0.025 ";
  for (int j = 1; j < nv; ++j) {
    const double th = core::kPi * j / nv;
    for (int i = 0; i < nu; ++i) {
      const double ph = 2 * core::kPi * i / nu;
      v << 0.1 * std::sin(th) * std::cos(ph) << ' ' << 0.05 * std::sin(th) * std::sin(ph) << ' '
        << 0.025 * std::cos(th) << ' ';
    }
  }
  v << "0 0 -0.025";
  const int bottom = 1 + (nv - 1) * nu;
  auto idx = [nu](int ring, int i) { return 1 + (ring - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i) f << "0 " << idx(1, i) << ' ' << idx(1, i + 1) << ' ';
  for (int j = 1; j + 1 < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      f << idx(j, i) << ' ' << idx(j + 1, i) << ' ' << idx(j + 1, i + 1) << ' ';
      f << idx(j, i) << ' ' << idx(j + 1, i + 1) << ' ' << idx(j, i + 1) << ' ';
    }
  }
  for (int i = 0; i < nu; ++i)
    f << bottom << ' ' << idx(nv - 1, i + 1) << ' ' << idx(nv - 1, i) << ' ';
  return "<mesh name='" + name + "' vertex='" + v.str() + "' face='" + f.str() + "'/>";
}

using PileScene = SensorScene;

PileScene MakePile(int triangles, int parts) {
  std::ostringstream xml;
  xml << "<mujoco><asset>" << EllipsoidMesh("part", triangles) << "</asset><worldbody>"
      << "<geom name='ground' type='plane' size='2 2 0.1' pos='0 0 -0.02' group='1'/>"
      << "<geom type='box' group='1' size='0.395 0.01 0.375' pos='0 0.385 0.375'/>"
      << "<geom type='box' group='1' size='0.395 0.01 0.375' pos='0 -0.385 0.375'/>"
      << "<geom type='box' group='1' size='0.01 0.375 0.375' pos='0.385 0 0.375'/>"
      << "<geom type='box' group='1' size='0.01 0.375 0.375' pos='-0.385 0 0.375'/>";
  std::mt19937_64 rng(7);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < parts; ++i) {
    xml << "<body pos='" << u(-0.25, 0.25) << ' ' << u(-0.25, 0.25) << ' ' << u(0.03, 0.3)
        << "' euler='" << u(-3, 3) << ' ' << u(-3, 3) << ' ' << u(-3, 3)
        << "'><geom type='mesh' mesh='part'/></body>";
  }
  xml << "</worldbody></mujoco>";
  return CompileSensorScene(xml.str());
}

void SetCounters(benchmark::State& state, double rays_per_point) {
  const double n = static_cast<double>(state.iterations());
  state.counters["us_per_point"] =
      benchmark::Counter(n * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["speedup_vs_1ms"] = benchmark::Counter(n * 1e-3, benchmark::Counter::kIsRate);
  state.counters["rays_per_point"] = rays_per_point;
}

void BM_LaserMeasure(benchmark::State& state) {
  const PileScene pile = MakePile(static_cast<int>(state.range(0)), 20);
  LaserSensor sensor(*pile.model, *pile.data, SensorDef(), 1);
  state.counters["triangles_per_part"] = static_cast<double>(pile.model->mesh_facenum[0]);
  std::mt19937_64 rng(3);
  std::int64_t returns = 0;
  for (auto _ : state) {
    const core::Vec2 target(0.7 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5),
                            0.7 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5));
    const auto p = sensor.Measure(target);
    returns += p.has_value();
    benchmark::DoNotOptimize(p);
  }
  const int rays = 1 + 4 * sensor.def().spot_rays;
  SetCounters(state, rays);
  state.counters["return_fraction"] =
      static_cast<double>(returns) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LaserMeasure)->Arg(24)->Arg(224)->Arg(960)->Arg(2200)->Arg(9000);

void BM_NaiveMjRay(benchmark::State& state) {
  const PileScene pile = MakePile(static_cast<int>(state.range(0)), 20);
  state.counters["triangles_per_part"] = static_cast<double>(pile.model->mesh_facenum[0]);
  const int rays = 1 + 4 * SensorDef().spot_rays;
  std::mt19937_64 rng(3);
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
  for (auto _ : state) {
    const double x = 0.7 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5);
    const double y = 0.7 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5);
    const mjtNum pnt[3] = {0, 0, 4};
    const mjtNum vec[3] = {x / 4.0, y / 4.0, -1.0};
    for (int r = 0; r < rays; ++r) {
      int geomid = -1;
      benchmark::DoNotOptimize(
          mj_ray(pile.model.get(), pile.data.get(), pnt, vec, groups, 1, -1, &geomid));
    }
  }
  SetCounters(state, rays);
}
BENCHMARK(BM_NaiveMjRay)->Arg(24)->Arg(224)->Arg(2200)->Arg(9000);

// Primitive parts (boxes) instead of meshes.
void BM_LaserMeasureBoxes(benchmark::State& state) {
  std::ostringstream xml;
  xml << "<mujoco><worldbody><geom type='plane' size='2 2 0.1' group='1'/>";
  std::mt19937_64 rng(7);
  auto u = [&](double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 20; ++i) {
    xml << "<body pos='" << u(-0.25, 0.25) << ' ' << u(-0.25, 0.25) << ' ' << u(0.03, 0.3)
        << "' euler='" << u(-3, 3) << ' ' << u(-3, 3) << ' ' << u(-3, 3)
        << "'><geom type='box' size='0.1 0.05 0.025'/></body>";
  }
  xml << "</worldbody></mujoco>";
  const SensorScene scene = CompileSensorScene(xml.str());
  LaserSensor sensor(*scene.model, *scene.data, SensorDef(), 1);
  for (auto _ : state) {
    const core::Vec2 target(0.7 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5),
                            0.7 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5));
    benchmark::DoNotOptimize(sensor.Measure(target));
  }
  SetCounters(state, 1 + 4 * sensor.def().spot_rays);
}
BENCHMARK(BM_LaserMeasureBoxes);

}  // namespace
}  // namespace binpick::sim

BENCHMARK_MAIN();
