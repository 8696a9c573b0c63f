// Planner benchmark: FindGrasps (sorted pairing, O(n log n)) against FindGraspsAllPairs
// (O(n^2)) on random star polygons and gear outlines of n = 1e2, 1e3, 1e4 and 1e5 vertices
// (issue #2), and, without targets of their own, on a finely sampled circle and on spiky
// random star polygons (radius uniform per vertex), whose local feature size shrinks as
// they grow.
//
// The shapes keep their local feature size as n grows (rings 4 cm wide, vertex spacing
// ~1 cm with 5 mm of radial noise on the star, gear teeth of pitch ~4 cm), so the number of
// grasps grows like n and the O(n log n) claim is tested on comparable outlines: the
// radius grows with n. n counts the vertices of all contours (outer + hole), exactly.
// After the Google Benchmark runs, a summary prints, per shape and n, the median (and the
// fastest) process CPU time of FindGrasps (sizes timed in interleaved rounds, each size warmed
// up in every round; its cold first call printed apart), time / (n log2 n)
// and that ratio normalised by the mean over the sizes, the spread against the +-30% target, the
// time at 1,000 vertices against the 1 ms target, the spreads of time / n and grasps / n (is the
// work, or the output, linear?) and the speed-up over all pairs (all pairs up to 1e3 vertices only:
// 1e4 takes minutes). The machine's load average is printed with it. The outlines are
// tests/support/ jagged_outlines.h's, shared with tests/core/grasp_test.cc.
//
// The 100-vertex gear rim is the one outline of the families that is not like the others:
// a ring of 13 cm root radius (about one grasp reach) whose bore is a 20-gon with edges of
// 2.7 cm (shorter than the default finger, 3 cm) turning by 18 degrees, while the bores of
// 1e3..1e5 vertices have edges of 3.9-4.0 cm turning by 1.8 degrees or less. Its 20 grasps
// are all butterflies (root finding over the orientation, a sampled tolerance), where the
// larger rims have triangles only; the butterflies are about a quarter of its time, and its
// time / (n log2 n) is the outlier of the spread (over 1e3..1e5 the gear is flat within about
// +-5%). Its time per vertex is not the highest of the family (the 1e5 rim's is, by its cache
// misses): time / (n log2 n) of a planner doing the same work per vertex falls by log2(1e5) /
// log2(1e2) = 2.5 over the range. It is kept as it is: a 100-vertex gear of this pitch is
// necessarily that small and that curved (a bore with edges >= 3 cm, 21 teeth and 16 bore
// vertices, still gives 18 triangles, 2 butterflies and 11 tunnels), and the sizes and the
// metric are the issue's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "core/planner/grasp.h"
#include "core/geometry/silhouette.h"
#include "tests/support/jagged_outlines.h"

namespace {

using binpick::core::Contour;
using binpick::core::FindGrasps;
using binpick::core::FindGraspsAllPairs;
using binpick::core::Grasper;
using binpick::core::NormalizeSilhouette;
using binpick::core::Silhouette;

/// A ring whose outer contour is a random star polygon (vertex spacing ~1 cm, 5 mm of radial
/// noise, radius at least 8 cm) and a regular hole 4 cm inside, so that grasps across the
/// wall exist at every size: n - n / 5 outer and n / 5 (at least 8) hole vertices.
Silhouette Star(int n, uint64_t seed) {
  const int holes = std::max(8, n / 5);
  return binpick::test_support::StarRing(n - holes, holes, seed, 0.08);
}

/// A gear rim: n / 5 trapezoidal teeth of pitch ~4 cm, 1 cm deep (4 vertices each, root
/// radius at least 6 cm), on a rim 4 cm wide with a regular bore of n / 5 vertices.
Silhouette Gear(int n) {
  const int teeth = std::max(3, n / 5);
  return binpick::test_support::GearRim(teeth, std::max(8, n - 4 * teeth), 0.06);
}

size_t Vertices(const Silhouette& s) {
  size_t n = 0;
  for (const auto& c : s.contours) n += c.points.size();
  return n;
}

Silhouette Shape(bool gear, int n) { return gear ? Gear(n) : Star(n, 0x5eed0000ULL + n); }

/// A regular n-gon of 5 cm radius: a finely sampled outline (edges of 0.3 mm at n = 1e3,
/// 0.03 mm at 1e4) whose local feature size shrinks as n grows, unlike the families above.
/// Every finger query meets about L / edge segments, so the time grows faster than n.
Silhouette FineCircle(int n) {
  Contour c;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    c.points.push_back({0.05 * std::cos(a), 0.05 * std::sin(a)});
  }
  Silhouette s;
  s.contours.push_back(c);
  return NormalizeSilhouette(s);
}

/// Runs the benchmark loop of FindGrasps on `s` (default grasper); the number of grasps.
size_t RunFindGrasps(benchmark::State& state, const Silhouette& s) {
  const Grasper g;
  size_t count = 0;
  for (auto _ : state) {
    auto grasps = FindGrasps(s, g);
    count = grasps.size();
    benchmark::DoNotOptimize(grasps.data());
  }
  return count;
}

void BM_FindGrasps(benchmark::State& state) {
  const bool gear = state.range(1) != 0;
  const Silhouette s = Shape(gear, static_cast<int>(state.range(0)));
  const size_t count = RunFindGrasps(state, s);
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

void BM_FindGraspsFineCircle(benchmark::State& state) {
  const Silhouette s = FineCircle(static_cast<int>(state.range(0)));
  state.counters["grasps"] = static_cast<double>(RunFindGrasps(state, s));
}
BENCHMARK(BM_FindGraspsFineCircle)
    ->Arg(1000)
    ->Arg(10000)
    ->ArgName("n")
    ->Unit(benchmark::kMillisecond);

/// A spiky random star polygon of 10-20 cm radius (radius uniform per vertex): every
/// primitive within reach of most others, long edges packed ever more densely as n grows,
/// most S-V pairs ruled out by a finger body (no target of its own).
Silhouette Spiky(int n) { return binpick::test_support::SpikyStar(n, 0.1, 0.2, 0x5a1e0000ULL + n); }

void BM_FindGraspsSpikyStar(benchmark::State& state) {
  const Silhouette s = Spiky(static_cast<int>(state.range(0)));
  state.counters["grasps"] = static_cast<double>(RunFindGrasps(state, s));
}
BENCHMARK(BM_FindGraspsSpikyStar)
    ->Arg(1000)
    ->Arg(3000)
    ->ArgName("n")
    ->Unit(benchmark::kMillisecond);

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

/// Process CPU time of one call of f, in seconds (the machine may be shared).
template <typename F>
double CpuTime(F&& f) {
  const std::clock_t a = std::clock();
  f();
  return static_cast<double>(std::clock() - a) / CLOCKS_PER_SEC;
}

/// Warms FindGrasps up on `s`: calls for at least 5 ms and 3 calls (see Summary). Returns the
/// CPU time of the first, cold, call.
double WarmUp(const Silhouette& s, const Grasper& g) {
  constexpr double kWarmUp = 5e-3;  // s of untimed calls
  const double cold = CpuTime([&] { FindGrasps(s, g); });
  double warm = cold;
  for (int i = 1; i < 3 || warm < kWarmUp; ++i) warm += CpuTime([&] { FindGrasps(s, g); });
  return cold;
}

double Median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void Summary() {
  constexpr int kSizes[] = {100, 1000, 10000, 100000};
  double load[3] = {0.0, 0.0, 0.0};
  if (getloadavg(load, 3) < 0) load[0] = load[1] = load[2] = -1.0;
  std::printf(
      "\nplanner summary (process CPU time of FindGrasps, one thread: median and fastest call; "
      "load average %.2f %.2f %.2f)\n",
      load[0], load[1], load[2]);
  std::printf("%-5s %8s %8s %12s %12s %12s %14s %11s %11s %12s %9s\n", "shape", "n", "grasps",
              "median", "fastest", "cold", "per n log2 n", "normalised", "per vertex", "all pairs",
              "speed-up");
  for (const bool gear : {false, true}) {
    // The sizes are timed in interleaved rounds (9 calls per round at n <= 1e3, 2 at 1e4, 1
    // at 1e5; 7 rounds; all pairs once in each of the first 3 rounds, n <= 1e3), so that a
    // change of the machine's load during the summary shifts every size alike. In each round
    // a size is first warmed up: the calls right after another size's (or the all-pairs
    // version's) run slower, for up to about 5 ms of calls (the other size's data in the
    // caches and branch predictors; a 1,000-vertex star 1.3-2x slower on its first call after
    // a 1e5 call). Warm-up calls run for at least 5 ms and 3 calls; the first of them is
    // timed and reported apart ("cold": the median over the rounds) and the others are not
    // counted, as in a steady run of Google Benchmark.
    struct Case {
      Silhouette s;
      double vertices = 0.0;
      size_t count = 0;
      std::vector<double> fast, slow, cold;
    };
    std::vector<Case> cases;
    for (const int n : kSizes) {
      Case c;
      c.s = Shape(gear, n);
      c.vertices = static_cast<double>(Vertices(c.s));
      cases.push_back(std::move(c));
    }
    const Grasper g;
    constexpr int kRounds = 7;
    for (int round = 0; round < kRounds; ++round) {
      for (Case& c : cases) {
        c.cold.push_back(WarmUp(c.s, g));
        const int calls = c.vertices <= 1e3 ? 9 : (c.vertices <= 1e4 ? 2 : 1);
        for (int i = 0; i < calls; ++i) {
          c.fast.push_back(CpuTime([&] { c.count = FindGrasps(c.s, g).size(); }));
        }
        if (c.vertices <= 1e3 && round < 3) {
          c.slow.push_back(CpuTime([&] { FindGraspsAllPairs(c.s, g); }));
        }
      }
    }
    std::vector<double> ratios, times, fastest, counts, sizes, slows, colds;
    for (const Case& c : cases) {
      const double t = Median(c.fast);
      ratios.push_back(t / (c.vertices * std::log2(c.vertices)));
      times.push_back(t);
      fastest.push_back(*std::min_element(c.fast.begin(), c.fast.end()));
      counts.push_back(static_cast<double>(c.count));
      sizes.push_back(c.vertices);
      slows.push_back(c.slow.empty() ? 0.0 : Median(c.slow));
      colds.push_back(Median(c.cold));
    }
    double mean = 0.0;
    for (const double r : ratios) mean += r / static_cast<double>(ratios.size());
    for (size_t i = 0; i < ratios.size(); ++i) {
      char slow_text[32] = "(skipped)", speed_text[32] = "-";
      if (slows[i] > 0.0) {
        std::snprintf(slow_text, sizeof slow_text, "%.3f ms", slows[i] * 1e3);
        std::snprintf(speed_text, sizeof speed_text, "%.1fx", slows[i] / times[i]);
      }
      std::printf(
          "%-5s %8.0f %8.0f %9.3f ms %9.3f ms %9.3f ms %11.2f ns %11.3f %8.0f ns %12s %9s\n",
          gear ? "gear" : "star", sizes[i], counts[i], times[i] * 1e3, fastest[i] * 1e3,
          colds[i] * 1e3, ratios[i] * 1e9, ratios[i] / mean, times[i] / sizes[i] * 1e9, slow_text,
          speed_text);
    }
    const double lo = *std::min_element(ratios.begin(), ratios.end());
    const double hi = *std::max_element(ratios.begin(), ratios.end());
    const double half_spread = 100.0 * (hi - lo) / (hi + lo);
    std::printf(
        "%-5s time/(n log2 n) from %.2f to %.2f ns: +-%.0f%% about the middle "
        "(target +-30%%: %s)\n",
        gear ? "gear" : "star", lo * 1e9, hi * 1e9, half_spread,
        half_spread <= 30.0 ? "met" : "MISSED");
    // The same spread for time / n and grasps / n: a planner whose work per vertex is flat
    // is linear on these outlines, and time / (n log2 n) then falls by log2(1e5) / log2(1e2)
    // = 2.5 over the range (+-43%) however fast it is.
    std::vector<double> per_vertex, grasps_per_vertex;
    for (size_t i = 0; i < times.size(); ++i) {
      per_vertex.push_back(times[i] / sizes[i]);
      grasps_per_vertex.push_back(counts[i] / sizes[i]);
    }
    const auto spread = [](const std::vector<double>& v) {
      const double a = *std::min_element(v.begin(), v.end());
      const double b = *std::max_element(v.begin(), v.end());
      return 100.0 * (b - a) / (b + a);
    };
    std::printf("%-5s time/n: +-%.0f%% about the middle; grasps/n from %.3f to %.3f (+-%.0f%%)\n",
                gear ? "gear" : "star", spread(per_vertex),
                *std::min_element(grasps_per_vertex.begin(), grasps_per_vertex.end()),
                *std::max_element(grasps_per_vertex.begin(), grasps_per_vertex.end()),
                spread(grasps_per_vertex));
    std::vector<double> fastest_ratios;
    for (size_t i = 0; i < fastest.size(); ++i) {
      fastest_ratios.push_back(fastest[i] / (sizes[i] * std::log2(sizes[i])));
    }
    std::printf("%-5s time/(n log2 n) of the fastest calls: +-%.0f%% about the middle\n",
                gear ? "gear" : "star", spread(fastest_ratios));
    std::printf(
        "%-5s 1,000 vertices: median %.3f ms, fastest %.3f ms (target < 1 ms: %s by the median, "
        "%s by the fastest call); cold first call %.3f ms\n",
        gear ? "gear" : "star", times[1] * 1e3, fastest[1] * 1e3,
        times[1] < 1e-3 ? "met" : "MISSED", fastest[1] < 1e-3 ? "met" : "missed", colds[1] * 1e3);
  }
  // The finely sampled circle and the spiky star (no targets of their own: their time per
  // vertex grows with the density of the outline), warmed up as above.
  for (const bool spiky : {false, true}) {
    for (const int n : spiky ? std::vector<int>{1000, 3000} : std::vector<int>{1000, 10000}) {
      const Silhouette s = spiky ? Spiky(n) : FineCircle(n);
      const Grasper g;
      size_t count = 0;
      WarmUp(s, g);
      std::vector<double> t;
      for (int i = 0; i < (n <= 1000 ? 21 : 5); ++i) {
        t.push_back(CpuTime([&] { count = FindGrasps(s, g).size(); }));
      }
      std::printf("%s %d vertices: %zu grasps, median %.3f ms, fastest %.3f ms\n",
                  spiky ? "spiky star (10-20 cm radius)" : "fine circle (5 cm radius)", n, count,
                  Median(t) * 1e3, *std::min_element(t.begin(), t.end()) * 1e3);
    }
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
