#include "sim/silhouette_trial.h"

namespace binpick::sim {
namespace {

// SplitMix64 finaliser.
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t TrialStreamSeed(std::uint64_t seed, std::int64_t index, std::uint64_t stream) {
  return Mix(Mix(seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(index + 1)) +
             0x9E3779B97F4A7C15ULL * (stream + 1));
}

core::SearchRegion BinSearchRegion(const BinDef& bin) {
  core::SearchRegion region;
  const double hx = 0.5 * bin.inner_size[0];
  const double hy = 0.5 * bin.inner_size[1];
  region.min_W = core::Vec2(-hx, -hy);
  region.max_W = core::Vec2(hx, hy);
  region.floor_z = 0.0;
  region.interior_min_W = region.min_W;
  region.interior_max_W = region.max_W;
  return region;
}

TrialSilhouette ExtractTrialSilhouette(const mjModel& model, const mjData& data,
                                       const Scenario& scenario,
                                       const core::BreakpointParams& params,
                                       const std::vector<int>& hidden_bodies, std::uint64_t seed,
                                       std::int64_t index, bool record_points) {
  LaserSensor sensor(model, data, scenario.sensor,
                     TrialStreamSeed(seed, index, kSilhouetteSensorStream), hidden_bodies);
  sensor.set_recording(record_points);
  TrialSilhouette out;
  out.result = core::FollowBreakpoints(sensor, BinSearchRegion(scenario.bin), params,
                                       TrialStreamSeed(seed, index, kBreakpointStream));
  out.stats = sensor.stats();
  out.points = sensor.recorded();
  return out;
}

}  // namespace binpick::sim
