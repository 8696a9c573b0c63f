// Fuzzes break-point following (core::FollowBreakpoints) on random height maps read by
// core::HeightMapSensor: whatever the scene, parameters and sensor options, the search
// either rejects the parameters with core::InputError or ends with a status; it never
// crashes, hangs or exceeds its measurement budget, and an extracted silhouette is one
// NormalizeSilhouette accepts (the promise of core/breakpoint_follower.h).
//
// Input bytes: cols, rows (2..17 each), cell, option flags, dz, follow step, march step,
// max distance, seed, then one byte per node height (255 = no return), the rest 0.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>

#include "core/silhouette/breakpoint_follower.h"
#include "core/errors.h"
#include "core/silhouette/heightmap.h"
#include "core/geometry/silhouette.h"

namespace {

constexpr int kMaxMeasurements = 200;

struct Bytes {
  const uint8_t* data;
  size_t size;
  size_t at = 0;
  uint8_t Next() { return at < size ? data[at++] : 0; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace binpick::core;
  Bytes in{data, size};
  HeightMap map;
  map.cols = 2 + in.Next() % 16;
  map.rows = 2 + in.Next() % 16;
  map.cell = 0.002 + 0.0005 * (in.Next() % 64);
  const uint8_t flags = in.Next();
  BreakpointParams params;
  params.dz = 0.001 + 0.0005 * in.Next();
  params.follow_step = 0.002 + 0.0005 * in.Next();
  params.march_step = 0.001 + 0.0005 * in.Next();
  params.max_distance = 0.01 + 0.002 * in.Next();
  params.max_measurements = kMaxMeasurements;
  const std::uint64_t seed = in.Next();
  map.origin_W = Vec2(-0.5 * map.cell * map.cols, -0.5 * map.cell * map.rows);
  map.z.resize(static_cast<size_t>(map.cols) * static_cast<size_t>(map.rows));
  for (double& z : map.z) {
    const uint8_t b = in.Next();
    z = b == 255 ? std::numeric_limits<double>::quiet_NaN() : 0.002 * b;
  }

  HeightMapSensorOptions sensor_options;
  if (flags & 1) sensor_options.noise_sigma = 0.0005;
  if (flags & 2) sensor_options.dropout_probability = 0.2;
  if (flags & 4) sensor_options.spot_radius = 0.5 * map.cell;
  sensor_options.seed = seed;
  SearchRegion region;
  region.min_W = map.origin_W;
  region.max_W = map.Node(map.cols - 1, map.rows - 1);
  if (flags & 8) region.floor_z = 0.0;
  if (flags & 16) {
    region.interior_min_W = 0.8 * region.min_W;
    region.interior_max_W = 0.8 * region.max_W;
  }
  if (flags & 32) region.excluded.push_back({Vec2::Zero(), 2.0 * map.cell});

  BreakpointResult result;
  try {
    HeightMapSensor sensor(std::move(map), sensor_options);
    result = FollowBreakpoints(sensor, region, params, seed);
  } catch (const InputError&) {
    return 0;  // parameters out of range (e.g. bisection accuracy >= follow step)
  }
  if (result.measurements > kMaxMeasurements) std::abort();
  if (static_cast<std::int64_t>(result.trace.size()) != result.measurements) std::abort();
  if (result.status == BreakpointStatus::kOk) {
    if (!result.origin_W.allFinite()) std::abort();
    NormalizeSilhouette(result.silhouette);  // throws (uncaught: a finding) if not valid
  }
  return 0;
}
