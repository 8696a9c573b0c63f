// Break-point following on a 20 cm part: measurements per extraction and IoU against the
// follow step and dz (issue 3: target a median of at most 400 measurements for
// IoU >= 0.9). Prints the table, then times one extraction with Google Benchmark.
//
// Each trial: one 20 cm part (a 20 x 10 cm box, a 20 cm disc or a 20 x 14 cm L-bracket,
// 4 cm thick, random position and angle) on the floor of a 50 cm height map with 1 mm
// cells, read by the height-map sensor with sigma = 3 mm noise, 1% drop-outs and a
// 0.35 mm spot radius (the paper's 0.7 mm spot). The trial's seed drives the scene, the
// sensor and the algorithm.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/geometry/silhouette.h"
#include "core/silhouette/breakpoint_follower.h"
#include "core/silhouette/heightmap.h"
#include "eval/stats/silhouette_score.h"

namespace binpick {
namespace {

using core::Vec2;

constexpr int kTrials = 30;

struct Scene {
  core::HeightMap map;
  core::Silhouette truth;
};

double Uniform(std::uint64_t seed, std::uint64_t k) {
  return core::UnitDouble(core::SplitMix64(seed ^ core::SplitMix64(k)));
}

std::vector<Vec2> Place(const std::vector<Vec2>& shape, const Vec2& at, double angle) {
  std::vector<Vec2> out;
  const Vec2 u = core::Direction(angle), v = core::LeftNormal(angle);
  for (const Vec2& p : shape) out.push_back(at + p.x() * u + p.y() * v);
  return out;
}

Scene MakeScene(std::uint64_t seed) {
  Scene s;
  s.map = core::MakeFlatHeightMap(0.001, Vec2(-0.25, -0.25), 501, 501, 0.0);
  std::vector<Vec2> shape;
  switch (seed % 3) {
    case 0:
      shape = {{-0.1, -0.05}, {0.1, -0.05}, {0.1, 0.05}, {-0.1, 0.05}};
      break;
    case 1:
      for (int i = 0; i < 180; ++i) shape.push_back(0.1 * core::Direction(2.0 * M_PI * i / 180));
      break;
    default:
      shape = {{-0.1, -0.07},  {0.1, -0.07},  {0.1, -0.03},
               {-0.06, -0.03}, {-0.06, 0.07}, {-0.1, 0.07}};
      break;
  }
  const Vec2 at(0.06 * (Uniform(seed, 1) - 0.5), 0.06 * (Uniform(seed, 2) - 0.5));
  const std::vector<Vec2> ring = Place(shape, at, 2.0 * M_PI * Uniform(seed, 3));
  core::PaintRegion(s.map, {ring}, 0.04);
  s.truth.contours.push_back({ring, true});
  return s;
}

struct TrialResult {
  double measurements;
  double iou;
};

// The scenes of the trials, built once.
const Scene& SceneOf(std::uint64_t seed) {
  static std::vector<Scene> scenes;
  static std::uint64_t first = seed;
  while (scenes.size() <= seed - first) scenes.push_back(MakeScene(first + scenes.size()));
  return scenes[seed - first];
}

TrialResult RunTrial(std::uint64_t seed, const core::BreakpointParams& params, double noise) {
  const Scene& scene = SceneOf(seed);
  core::HeightMapSensorOptions options;
  options.noise_sigma = noise;
  options.dropout_probability = noise > 0.0 ? 0.01 : 0.0;
  options.spot_radius = 0.00035;
  options.seed = core::SplitMix64(seed + 77);
  core::HeightMapSensor sensor(scene.map, options);
  core::SearchRegion region;
  region.min_W = Vec2(-0.2, -0.2);
  region.max_W = Vec2(0.2, 0.2);
  region.floor_z = 0.0;
  // Several origins may land on the floor (no workpiece): as in a bin, try again with
  // the next seed and count every measurement spent.
  double spent = 0.0;
  for (std::uint64_t attempt = 0; attempt < 10; ++attempt) {
    const core::BreakpointResult r =
        core::FollowBreakpoints(sensor, region, params, core::SplitMix64(seed * 16 + attempt));
    spent += static_cast<double>(r.measurements);
    if (r.status == core::BreakpointStatus::kOk) {
      return {spent, eval::ScoreSilhouette(r.silhouette, scene.truth).iou};
    }
  }
  return {spent, 0.0};
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

// The paper's fixed follow step against the adaptive one and the predicted bracket, on
// the same parts and noise (dz 2 cm): readings and IoU, and the readings' ratio.
void PrintStepRules() {
  struct Rule {
    const char* name;
    double ratio;
    double bracket;
  };
  const Rule rules[] = {{"fixed step", 1.0, 0.0},
                        {"predicted bracket", 1.0, 0.004},
                        {"adaptive (defaults)", 4.0, 0.004}};
  std::printf("\nFollow-step rules, dz 0.02, %d trials per row\n", kTrials);
  std::printf("%11s %-20s | %8s %8s | %8s %8s | %s\n", "follow_step", "rule", "meas_med",
              "meas_p90", "iou_med", "iou_p10", "meas_med / fixed");
  for (double step : {0.01, 0.02}) {
    double fixed_median = 0.0;
    for (const Rule& rule : rules) {
      core::BreakpointParams params;
      params.follow_step = step;
      params.max_follow_step_ratio = rule.ratio;
      params.bracket_probe = rule.bracket;
      std::vector<double> meas, iou;
      for (std::uint64_t t = 0; t < kTrials; ++t) {
        const TrialResult r = RunTrial(1000 + t, params, 0.003);
        meas.push_back(r.measurements);
        iou.push_back(r.iou);
      }
      const double median = Quantile(meas, 0.5);
      if (rule.ratio == 1.0 && rule.bracket == 0.0) fixed_median = median;
      std::printf("%11.3f %-20s | %8.0f %8.0f | %8.3f %8.3f | %.2f\n", step, rule.name, median,
                  Quantile(meas, 0.9), Quantile(iou, 0.5), Quantile(iou, 0.1),
                  median / fixed_median);
    }
  }
}

void PrintTable() {
  std::printf("Break-point following, 20 cm parts, %d trials per row, sigma 3 mm, 1%% drop-outs\n",
              kTrials);
  std::printf("%11s %6s | %8s %8s %8s | %8s %8s %9s\n", "follow_step", "dz", "meas_med", "meas_p90",
              "meas_max", "iou_med", "iou_p10", "iou>=0.9");
  for (double step : {0.01, 0.015, 0.02, 0.03, 0.04}) {
    for (double dz : {0.01, 0.015, 0.02, 0.03}) {
      core::BreakpointParams params;
      params.follow_step = step;
      params.dz = dz;
      std::vector<double> meas, iou;
      int good = 0;
      for (std::uint64_t t = 0; t < kTrials; ++t) {
        const TrialResult r = RunTrial(1000 + t, params, 0.003);
        meas.push_back(r.measurements);
        iou.push_back(r.iou);
        good += r.iou >= 0.9 ? 1 : 0;
      }
      std::printf("%11.3f %6.3f | %8.0f %8.0f %8.0f | %8.3f %8.3f %8.0f%%\n", step, dz,
                  Quantile(meas, 0.5), Quantile(meas, 0.9), Quantile(meas, 1.0), Quantile(iou, 0.5),
                  Quantile(iou, 0.1), 100.0 * good / kTrials);
    }
  }
  PrintStepRules();
  // The defaults without noise, for reference.
  std::vector<double> meas, iou;
  for (std::uint64_t t = 0; t < kTrials; ++t) {
    const TrialResult r = RunTrial(1000 + t, {}, 0.0);
    meas.push_back(r.measurements);
    iou.push_back(r.iou);
  }
  std::printf("defaults, no noise: meas_med %.0f, iou_med %.3f, iou_p10 %.3f\n",
              Quantile(meas, 0.5), Quantile(iou, 0.5), Quantile(iou, 0.1));
  std::fflush(stdout);
}

void BM_ExtractDefaults(benchmark::State& state) {
  const Scene scene = MakeScene(1000);
  std::uint64_t seed = 0;
  double meas = 0.0;
  for (auto _ : state) {
    core::HeightMapSensorOptions options;
    options.noise_sigma = 0.003;
    options.seed = seed;
    core::HeightMapSensor sensor(scene.map, options);
    core::SearchRegion region;
    region.min_W = Vec2(-0.1, -0.1);
    region.max_W = Vec2(0.1, 0.1);
    const core::BreakpointResult r = core::FollowBreakpoints(sensor, region, {}, ++seed);
    meas += static_cast<double>(r.measurements);
    benchmark::DoNotOptimize(r.silhouette.contours.size());
  }
  state.counters["measurements"] = benchmark::Counter(meas, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ExtractDefaults)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace binpick

int main(int argc, char** argv) {
  binpick::PrintTable();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
