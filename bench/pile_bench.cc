// Wall time to a settled pile of scenarios/paper.json on one core, and the solver
// comparison behind the default physics settings. Each benchmark iteration settles the
// piles of trials 0..kPiles-1 (seed 1); counters report per pile: wall and thread CPU
// seconds, simulated seconds, steps, and the fraction that settled.
//
//   build/bench/pile_bench                           # all settings
//   build/bench/pile_bench --benchmark_filter=Default
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <string>

#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

constexpr int kPiles = 6;

struct Setting {
  const char* solver;
  const char* cone;
  double timestep;
  int iterations;
};

void RunPiles(benchmark::State& state, const Setting* setting) {
  Scenario sc = LoadScenario(std::string(BINPICK_SOURCE_DIR) + "/scenarios/paper.json");
  if (setting != nullptr) {
    sc.physics.solver = setting->solver;
    sc.physics.cone = setting->cone;
    sc.physics.timestep = setting->timestep;
    sc.physics.iterations = setting->iterations;
  }
  const Scene scene = Scene::Build(sc);
  double settled = 0, piles = 0, sim_time = 0, steps = 0, wall = 0, step_wall = 0, cpu = 0;
  for (auto _ : state) {
    for (int i = 0; i < kPiles; ++i) {
      timespec cpu0{}, cpu1{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
      const auto start = std::chrono::steady_clock::now();
      const PileResult pile = GeneratePile(scene, 1, i);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
      cpu += static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) +
             1e-9 * static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec);
      benchmark::DoNotOptimize(pile.data->qpos[0]);
      piles += 1;
      settled += pile.status == PileStatus::kSettled ? 1 : 0;
      sim_time += pile.sim_time;
      steps += pile.steps;
      wall += seconds;
      step_wall += seconds / std::max(1, pile.steps);
    }
  }
  state.counters["wall_s_per_pile"] = wall / piles;
  // Thread CPU time: what one dedicated core needs, even when the machine is shared.
  state.counters["cpu_s_per_pile"] = cpu / piles;
  state.counters["settled_fraction"] = settled / piles;
  state.counters["sim_s_per_pile"] = sim_time / piles;
  state.counters["steps_per_pile"] = steps / piles;
  state.counters["ms_per_step"] = 1e3 * step_wall / piles;
  state.counters["njmax"] = scene.model().njmax;
}

void Default(benchmark::State& state) { RunPiles(state, nullptr); }
BENCHMARK(Default)->Unit(benchmark::kMillisecond)->Iterations(1);

// The comparison (README "Solver settings"): same piles, one setting changed at a time.
const Setting kSettings[] = {
    {"Newton", "pyramidal", 0.004, 20}, {"Newton", "pyramidal", 0.002, 20},
    {"Newton", "pyramidal", 0.006, 20}, {"Newton", "elliptic", 0.004, 20},
    {"CG", "pyramidal", 0.004, 30},     {"CG", "pyramidal", 0.002, 30},
    {"PGS", "pyramidal", 0.004, 20},    {"PGS", "pyramidal", 0.002, 20},
};

void Compare(benchmark::State& state) { RunPiles(state, &kSettings[state.range(0)]); }

void CompareArgs(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < static_cast<int>(sizeof(kSettings) / sizeof(kSettings[0])); ++i) b->Arg(i);
}
BENCHMARK(Compare)->Apply(CompareArgs)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace binpick::sim

int main(int argc, char** argv) {
  std::printf("Compare/<i> settings: ");
  for (size_t i = 0; i < sizeof(binpick::sim::kSettings) / sizeof(binpick::sim::kSettings[0]);
       ++i) {
    const auto& s = binpick::sim::kSettings[i];
    std::printf("%zu=%s/%s/dt%.3f/it%d ", i, s.solver, s.cone, s.timestep, s.iterations);
  }
  std::printf("\n");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
