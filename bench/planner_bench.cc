// Planner benchmark: FindGrasps (sorted pairing, O(n log n)) against FindGraspsAllPairs
// (O(n^2)) on random star polygons and gear outlines of 1e2 .. 1e5 vertices.
//
// The shapes keep their local feature size as n grows (rings 4 cm wide, vertex spacing
// ~1 cm, radial noise 5 mm, gear teeth 4 cm), so the number of grasps grows like n and the
// O(n log n) claim is tested on comparable outlines: the radius grows with n. n counts the
// vertices of all contours (outer + hole). After the Google
// Benchmark runs, a summary prints time / (n log2 n), its spread over n, and the
// speed-up over all pairs (all pairs up to 1e3 vertices only: 1e4 takes minutes).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "core/grasp.h"
#include "core/silhouette.h"

namespace {

using binpick::core::Contour;
using binpick::core::FindGrasps;
using binpick::core::FindGraspsAllPairs;
using binpick::core::Grasper;
using binpick::core::NormalizeSilhouette;
using binpick::core::Silhouette;
using binpick::core::Vec2;

uint64_t SplitMix(uint64_t* s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double Unit(uint64_t* s) { return static_cast<double>(SplitMix(s) >> 11) * 0x1.0p-53; }

/// A ring whose outer contour is star-shaped: vertex i at angle 2 pi (i + 0.5 u) / n,
/// radius R + 0.005 v (vertex spacing ~1 cm), and a hole 4 cm inside (n / 4 vertices), so
/// that grasps across the wall exist at every size.
Silhouette Star(int n, uint64_t seed) {
  const double spacing = 0.01;
  const double radius = std::max(0.08, n * spacing / (2.0 * M_PI));
  Contour outer, hole;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5 * Unit(&seed)) / n;
    const double r = radius + 0.005 * Unit(&seed);
    outer.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const int m = std::max(8, n / 4);
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * M_PI * i / m;
    hole.points.push_back({(radius - 0.04) * std::cos(a), (radius - 0.04) * std::sin(a)});
  }
  Silhouette s;
  s.contours.push_back(outer);
  s.contours.push_back(hole);
  return NormalizeSilhouette(s);
}

/// A gear rim: n / 4 trapezoidal teeth of pitch ~4 cm, 1 cm deep, on a rim 4 cm wide.
Silhouette Gear(int n) {
  const int teeth = std::max(3, n / 4);
  const double root = std::max(0.06, teeth * 0.04 / (2.0 * M_PI));
  Contour c, hole;
  for (int k = 0; k < teeth; ++k) {
    const double w = 2.0 * M_PI / teeth, a = k * w;
    for (const auto& [frac, r] : {std::pair{0.0, root}, std::pair{0.15, root + 0.01},
                                  std::pair{0.45, root + 0.01}, std::pair{0.6, root}}) {
      c.points.push_back({r * std::cos(a + frac * w), r * std::sin(a + frac * w)});
    }
  }
  const int m = std::max(8, teeth);
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * M_PI * i / m;
    hole.points.push_back({(root - 0.04) * std::cos(a), (root - 0.04) * std::sin(a)});
  }
  Silhouette s;
  s.contours.push_back(c);
  s.contours.push_back(hole);
  return NormalizeSilhouette(s);
}

size_t Vertices(const Silhouette& s) {
  size_t n = 0;
  for (const auto& c : s.contours) n += c.points.size();
  return n;
}

Silhouette Shape(bool gear, int n) { return gear ? Gear(n) : Star(n, 0x5eed0000ULL + n); }

void BM_FindGrasps(benchmark::State& state) {
  const bool gear = state.range(1) != 0;
  const Silhouette s = Shape(gear, static_cast<int>(state.range(0)));
  const Grasper g;
  size_t count = 0;
  for (auto _ : state) {
    auto grasps = FindGrasps(s, g);
    count = grasps.size();
    benchmark::DoNotOptimize(grasps.data());
  }
  const double n = static_cast<double>(Vertices(s));
  state.counters["vertices"] = n;
  state.counters["grasps"] = static_cast<double>(count);
  state.counters["per_nlogn"] =
      benchmark::Counter(n * std::log2(n), benchmark::Counter::kIsIterationInvariantRate |
                                               benchmark::Counter::kInvert);
}
BENCHMARK(BM_FindGrasps)
    ->ArgsProduct({{100, 1000, 10000, 100000}, {0, 1}})
    ->ArgNames({"n", "gear"})
    ->Unit(benchmark::kMicrosecond);

void BM_FindGraspsAllPairs(benchmark::State& state) {
  const bool gear = state.range(1) != 0;
  const Silhouette s = Shape(gear, static_cast<int>(state.range(0)));
  const Grasper g;
  for (auto _ : state) {
    auto grasps = FindGraspsAllPairs(s, g);
    benchmark::DoNotOptimize(grasps.data());
  }
}
BENCHMARK(BM_FindGraspsAllPairs)
    ->ArgsProduct({{100, 1000}, {0, 1}})
    ->ArgNames({"n", "gear"})
    ->Unit(benchmark::kMillisecond);

/// Median wall time of `runs` calls, in seconds.
template <typename F>
double Median(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// Median process CPU time of `runs` calls, in seconds (the machine may be shared).
template <typename F>
double CpuMedian(int runs, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < runs; ++i) {
    const std::clock_t a = std::clock();
    f();
    t.push_back(static_cast<double>(std::clock() - a) / CLOCKS_PER_SEC);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void Summary() {
  std::printf("\nplanner summary (median process CPU time, one thread)\n");
  std::printf("%-5s %8s %8s %12s %16s %12s %9s\n", "shape", "n", "grasps", "FindGrasps",
              "per n log2 n", "all pairs", "speed-up");
  for (const bool gear : {false, true}) {
    std::vector<double> ratios;
    for (const int n : {100, 1000, 10000, 100000}) {
      const Silhouette s = Shape(gear, n);
      const Grasper g;
      const double vertices = static_cast<double>(Vertices(s));
      size_t count = 0;
      const int runs = n <= 1000 ? 51 : (n <= 10000 ? 11 : 5);
      const double fast = CpuMedian(runs, [&] { count = FindGrasps(s, g).size(); });
      const double ratio = fast / (vertices * std::log2(vertices));
      ratios.push_back(ratio);
      double slow = 0.0;
      if (n <= 1000) slow = CpuMedian(3, [&] { FindGraspsAllPairs(s, g); });
      char slow_text[32] = "(skipped)", speed_text[32] = "-";
      if (slow > 0.0) {
        std::snprintf(slow_text, sizeof slow_text, "%.3f ms", slow * 1e3);
        std::snprintf(speed_text, sizeof speed_text, "%.1fx", slow / fast);
      }
      std::printf("%-5s %8.0f %8zu %9.3f ms %13.2f ns %12s %9s\n", gear ? "gear" : "star", vertices,
                  count, fast * 1e3, ratio * 1e9, slow_text, speed_text);
    }
    const double lo = *std::min_element(ratios.begin(), ratios.end());
    const double hi = *std::max_element(ratios.begin(), ratios.end());
    const double mid = 0.5 * (lo + hi);
    std::printf("%-5s time/(n log2 n) spread: %.2f .. %.2f ns, +-%.0f%% about the middle\n",
                gear ? "gear" : "star", lo * 1e9, hi * 1e9, 100.0 * (hi - mid) / mid);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  Summary();
  return 0;
}
