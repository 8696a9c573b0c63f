// Trial throughput of `binpick trials` on scenarios/paper.json at 1 and 2 threads, and
// where the wall time goes: MuJoCo stepping, laser ray casting, and binpick's own work
// (pile set-up, break-point following, planning, pick control, files).
//
// How the split is measured. The machine this runs on is usually shared, so the split is
// measured in CPU time (a trial is single-threaded and CPU-bound: on an idle core its
// wall time equals its CPU time), and throughput is given both per wall-clock hour (what
// this machine delivered under its load) and per CPU hour (what an idle core delivers).
// - MuJoCo: this executable is linked with -Wl,--wrap=mj_step,--wrap=mj_forward (see
//   bench/CMakeLists.txt), so every call binpick makes to them is timed with the calling
//   thread's CPU clock. Calls MuJoCo makes internally happen inside those and are not
//   counted twice.
// - Ray casting: LaserSensor::Measure is reached through a virtual call, which a linker
//   wrap cannot intercept, so it is calibrated: the CPU time per measurement and per
//   sensor construction on settled piles of the same scenario, times the measurements
//   the trials recorded (`points`) and the sensors they built (1 + one per criterion).
// - binpick's overhead = the run's process CPU time - MuJoCo - ray casting.
//
// Rows run in BINPICK_BENCH_ROUNDS (default 2) rounds of one 1-thread and one 2-thread row,
// the order alternating from round to round (1, 2 / 2, 1 / ...), so that a drift of the
// machine's speed over the minutes of a run (shared VMs drift by up to 1.5x) shifts both
// thread counts alike; each round's scaling compares its own two rows, and a summary
// prints every round and the scaling of the rows pooled. BINPICK_BENCH_TRIALS (default 48)
// trials per row: a row's last trials run with fewer threads busy than the row has (the
// utilisation printed), so rows of a few trials understate the scaling of a long run.
// BINPICK_BENCH_SCENARIO overrides the scenario. Run on an otherwise idle machine for
// throughput figures.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/io/output_file.h"
#include "eval/run/pick_trial_worker.h"
#include "eval/run/trial_runner.h"
#include "sim/sensor/laser_sensor.h"
#include "sim/scene/pile.h"
#include "sim/scene/scenario.h"
#include "sim/scene/scene.h"

namespace {

namespace fs = std::filesystem;

std::atomic<long long> g_step_ns{0};
std::atomic<long long> g_steps{0};
std::atomic<long long> g_forward_ns{0};

long long ThreadCpuNanos() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

extern "C" {
void __real_mj_step(const mjModel* m, mjData* d);
void __real_mj_forward(const mjModel* m, mjData* d);
void __wrap_mj_step(const mjModel* m, mjData* d) {
  const long long t = ThreadCpuNanos();
  __real_mj_step(m, d);
  g_step_ns += ThreadCpuNanos() - t;
  ++g_steps;
}
void __wrap_mj_forward(const mjModel* m, mjData* d) {
  const long long t = ThreadCpuNanos();
  __real_mj_forward(m, d);
  g_forward_ns += ThreadCpuNanos() - t;
}
}

namespace {

std::string ScenarioPath() {
  const char* env = std::getenv("BINPICK_BENCH_SCENARIO");
  return env != nullptr ? env : std::string(BINPICK_SOURCE_DIR) + "/scenarios/paper.json";
}

std::int64_t TrialsPerRun() {
  const char* env = std::getenv("BINPICK_BENCH_TRIALS");
  return env != nullptr ? std::atoll(env) : 48;
}

int Rounds() {
  const char* env = std::getenv("BINPICK_BENCH_ROUNDS");
  return env != nullptr ? std::max(1, std::atoi(env)) : 2;
}

struct RayCost {
  double per_point_s = 0.0;
  double per_sensor_s = 0.0;
};

// Wall time per laser measurement and per sensor construction, over settled piles of the
// scenario (random targets over the bin: the silhouette search's first step, the most
// common kind of measurement).
RayCost CalibrateRays(const binpick::sim::Scenario& scenario) {
  const binpick::sim::Scene scene = binpick::sim::Scene::Build(scenario);
  RayCost cost;
  long long points = 0, sensors = 0;
  double point_time = 0.0, sensor_time = 0.0;
  for (int pile_index = 0; pile_index < 2; ++pile_index) {
    const binpick::sim::PileResult pile = binpick::sim::GeneratePile(scene, 1000, pile_index);
    for (int k = 0; k < 5; ++k) {
      const long long t0 = ThreadCpuNanos();
      binpick::sim::LaserSensor sensor(scene.model(), *pile.data, scenario.sensor,
                                       static_cast<std::uint64_t>(k + 1));
      sensor_time += static_cast<double>(ThreadCpuNanos() - t0) * 1e-9;
      ++sensors;
      const double hx = 0.5 * scenario.bin.inner_size[0];
      const double hy = 0.5 * scenario.bin.inner_size[1];
      const long long t1 = ThreadCpuNanos();
      for (int i = 0; i < 400; ++i) {
        const double u = (i % 20 + 0.5) / 20.0, v = (i / 20 + 0.5) / 20.0;
        sensor.Measure(binpick::core::Vec2(-hx + 2 * hx * u, -hy + 2 * hy * v));
        ++points;
      }
      point_time += static_cast<double>(ThreadCpuNanos() - t1) * 1e-9;
    }
  }
  cost.per_point_s = point_time / static_cast<double>(points);
  cost.per_sensor_s = sensor_time / static_cast<double>(sensors);
  return cost;
}

// One row's figures, kept for the summary after the rows.
struct Row {
  int round = 0;
  int threads = 0;
  double trials = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
};
std::vector<Row> g_rows;

const Row* FindRow(int round, int threads) {
  for (const Row& r : g_rows) {
    if (r.round == round && r.threads == threads) return &r;
  }
  return nullptr;
}

void BM_Trials(benchmark::State& state, int threads, int round) {
  const std::string file = ScenarioPath();
  const nlohmann::json scenario_json = nlohmann::json::parse(binpick::eval::ReadFileOrThrow(file));
  const binpick::sim::Scenario scenario = binpick::eval::ScenarioFromJson(scenario_json, file);
  static const RayCost ray = CalibrateRays(scenario);
  const std::vector<std::string> criteria = {scenario.planner.criterion};

  for (auto _ : state) {
    const fs::path dir =
        fs::temp_directory_path() /
        ("binpick-trials-bench-" + std::to_string(::getpid()) + "-" + std::to_string(threads));
    fs::remove_all(dir);
    binpick::eval::RunOptions options;
    options.out_dir = dir.string();
    options.scenario_file = file;
    options.scenario = scenario_json;
    options.trials = TrialsPerRun();
    options.seed = 1;
    options.threads = threads;
    options.criteria = criteria;
    options.mujoco_version = binpick::eval::MujocoVersion();
    // Workers (model compilation) are made before the clock of the run starts inside
    // RunTrials; the run's own timing block is what we report.
    g_step_ns = 0;
    g_steps = 0;
    g_forward_ns = 0;
    // The workers (one model compilation each) are made inside RunTrials before its clock
    // starts; their CPU time is measured here and taken out.
    const binpick::eval::TrialWorkerFactory factory = binpick::eval::PickTrialWorkers(file);
    double setup_cpu = 0.0;
    const binpick::eval::TrialWorkerFactory timed = [&](const nlohmann::json& s, int t) {
      const double c0 = ProcessCpuSeconds();
      auto worker = factory(s, t);
      setup_cpu += ProcessCpuSeconds() - c0;
      return worker;
    };
    const double cpu0 = ProcessCpuSeconds();
    const binpick::eval::RunResult result = RunTrials(options, timed);
    const double cpu = ProcessCpuSeconds() - cpu0 - setup_cpu;
    const double wall = result.summary.at("timing").at("wall_time_s").get<double>();
    const auto& c = result.summary.at("criteria").at(criteria[0]);
    const double trials = static_cast<double>(result.trials_run);
    // Measurements summed from the records.
    double point_sum = 0.0;
    {
      const std::string text = binpick::eval::ReadFileOrThrow((dir / "trials.jsonl").string());
      size_t start = 0;
      std::int64_t line = 0;
      while (start < text.size()) {
        const size_t end = text.find('\n', start);
        const binpick::eval::TrialRecord r = binpick::eval::ParseTrialRecordLine(
            text.substr(start, end - start), "trials.jsonl", ++line);
        point_sum += static_cast<double>(r.points);
        start = end + 1;
      }
    }
    const double busy = cpu;
    const double mujoco = static_cast<double>(g_step_ns.load() + g_forward_ns.load()) * 1e-9;
    const double rays = point_sum * ray.per_point_s +
                        trials * static_cast<double>(1 + criteria.size()) * ray.per_sensor_s;
    const double rate = 3600.0 * trials / wall;
    state.counters["trials"] = trials;
    state.counters["trials_per_hour"] = rate;
    state.counters["trials_per_cpu_hour"] = 3600.0 * trials / cpu;
    state.counters["cpu_s_per_trial"] = cpu / trials;
    state.counters["cpu_utilisation"] = cpu / (wall * threads);
    state.counters["mujoco_fraction"] = mujoco / busy;
    state.counters["raycast_fraction"] = rays / busy;
    state.counters["overhead_fraction"] = 1.0 - (mujoco + rays) / busy;
    state.counters["steps_per_trial"] = static_cast<double>(g_steps.load()) / trials;
    state.counters["us_per_step"] = 1e-3 * static_cast<double>(g_step_ns.load()) /
                                    static_cast<double>(std::max<long long>(1, g_steps.load()));
    state.counters["us_per_point"] = 1e6 * ray.per_point_s;
    state.counters["success_rate"] =
        c.at("success_rate").is_number() ? c.at("success_rate").get<double>() : -1.0;
    g_rows.push_back(Row{round, threads, trials, wall, cpu});
    const Row* one = FindRow(round, 1);
    if (threads > 1 && one != nullptr) {
      // Against this round's 1-thread row: the wall-clock scaling (depends on the
      // machine's load) and the scaling an idle machine would give if CPU time per trial
      // is what limits it.
      state.counters["scaling_wall"] = rate / (3600.0 * one->trials / one->wall_s);
      state.counters["scaling_cpu"] = threads * (one->cpu_s / one->trials) / (cpu / trials);
    }
    std::string outcomes;
    for (const auto& o : c.at("outcomes").items()) {
      if (o.value().get<int>() > 0) outcomes += " " + o.key() + "=" + o.value().dump();
    }
    std::fprintf(stderr,
                 "threads %d: %lld trials in %.1f s wall, %.1f s CPU (+%.1f s model set-up); "
                 "MuJoCo %.1f s, rays %.1f s; outcomes:%s\n",
                 threads, static_cast<long long>(result.trials_run), wall, cpu, setup_cpu, mujoco,
                 rays, outcomes.c_str());
    fs::remove_all(dir);
  }
}
// Per round, and pooled over the rounds: trials per wall-clock hour at 1 and 2 threads,
// the scaling in wall time and in CPU time per trial, and the 2-thread rows' utilisation.
void PrintScalingSummary() {
  std::printf("\nthread scaling (%lld trials per row)\n", static_cast<long long>(TrialsPerRun()));
  std::printf("%-8s %14s %14s %13s %12s %16s\n", "round", "1 thread /h", "2 threads /h",
              "scaling wall", "scaling cpu", "2-thread util.");
  Row pooled[2];
  const auto print = [](const char* name, const Row& one, const Row& two) {
    std::printf(
        "%-8s %14.0f %14.0f %13.3f %12.3f %16.3f\n", name, 3600.0 * one.trials / one.wall_s,
        3600.0 * two.trials / two.wall_s, (two.trials / two.wall_s) / (one.trials / one.wall_s),
        2.0 * (one.cpu_s / one.trials) / (two.cpu_s / two.trials), two.cpu_s / (2.0 * two.wall_s));
  };
  for (int round = 0; round < Rounds(); ++round) {
    const Row* one = FindRow(round, 1);
    const Row* two = FindRow(round, 2);
    if (one == nullptr || two == nullptr) continue;
    print(std::to_string(round).c_str(), *one, *two);
    for (int k = 0; k < 2; ++k) {
      const Row& r = k == 0 ? *one : *two;
      pooled[k].trials += r.trials;
      pooled[k].wall_s += r.wall_s;
      pooled[k].cpu_s += r.cpu_s;
    }
  }
  if (pooled[0].trials > 0 && pooled[1].trials > 0) print("pooled", pooled[0], pooled[1]);
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) {
    std::printf("load average %.2f %.2f %.2f\n", load[0], load[1], load[2]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (int round = 0; round < Rounds(); ++round) {
    const int first = round % 2 == 0 ? 1 : 2;
    for (const int threads : {first, 3 - first}) {
      const std::string name =
          "BM_Trials/round:" + std::to_string(round) + "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), BM_Trials, threads, round)
          ->Iterations(1)
          ->Unit(benchmark::kSecond)
          ->UseRealTime();
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  PrintScalingSummary();
  return 0;
}
