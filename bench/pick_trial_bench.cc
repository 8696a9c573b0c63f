// One pick trial in C++, as `binpick pick --seed S --index I` runs it: PickTrial::Run of
// one criterion from trial I's settled pile, and the record it prints
// (sim::PickTrialResultToJson). The reference of bench/python_bench.py, which times the
// same picks through the Python module (Cell.pick) and prints the overhead.
//
// BINPICK_BENCH_SCENARIO (default tests/data/trials_tiny.json), BINPICK_BENCH_SEED
// (default 11), BINPICK_BENCH_CRITERION (default the scenario's). One benchmark per trial
// index 0..9, one iteration each; the scene is compiled once and a first pick warms it up
// (as the Python benchmark does). Counters: the record's outcome (1 success) and its
// wall_time_s (the trial's own clock inside Run).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "sim/pick/pick_trial.h"
#include "sim/scene/scenario.h"

namespace binpick::sim {
namespace {

std::string Env(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

struct Bench {
  Scenario scenario;
  std::unique_ptr<PickTrial> trial;
  std::uint64_t seed = 11;
  std::string criterion;
};

Bench& TheBench() {
  static Bench* bench = [] {
    auto* b = new Bench;
    b->scenario = LoadScenario(
        Env("BINPICK_BENCH_SCENARIO", std::string(BINPICK_SOURCE_DIR) + "/tests/data/trials_tiny.json"));
    b->seed = std::stoull(Env("BINPICK_BENCH_SEED", "11"));
    b->criterion = Env("BINPICK_BENCH_CRITERION", b->scenario.planner.criterion);
    b->trial = std::make_unique<PickTrial>(b->scenario);
    b->trial->Run(b->seed, 0, {b->criterion});  // warm up (first-touch allocations)
    return b;
  }();
  return *bench;
}

void BM_PickTrial(benchmark::State& state) {
  Bench& b = TheBench();
  const std::int64_t index = state.range(0);
  nlohmann::ordered_json record;
  for (auto _ : state) {
    const std::vector<PickTrialResult> results = b.trial->Run(b.seed, index, {b.criterion});
    record = PickTrialResultToJson(results.at(0));
    benchmark::DoNotOptimize(record);
  }
  state.counters["success"] = record.at("outcome") == "success" ? 1.0 : 0.0;
  state.counters["wall_time_s"] = record.at("wall_time_s").get<double>();
}

BENCHMARK(BM_PickTrial)->DenseRange(0, 9)->Iterations(1)->UseRealTime()->Unit(
    benchmark::kMillisecond);

}  // namespace
}  // namespace binpick::sim

BENCHMARK_MAIN();
