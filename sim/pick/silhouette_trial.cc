#include "sim/pick/silhouette_trial.h"

#include <cmath>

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

int PartAtPoint(const Scene& scene, const mjData& data, const core::Vec3& p_W,
                const core::Vec3& pivot_W) {
  constexpr double kNear = 0.005;     // m: a beam hit this close to p_W is the surface measured.
  constexpr double kFarthest = 0.02;  // m: no part surface this close: on no part.
  constexpr double kRings[] = {0.0, 0.002, 0.005, 0.01, 0.015, 0.02};  // m, about p_W
  constexpr int kDirections = 8;
  const mjModel& m = scene.model();
  mjtByte groups[mjNGROUP] = {};
  groups[kPartGeomGroup] = 1;
  const auto part_of = [&](int geom) {
    for (size_t i = 0; i < scene.parts().size(); ++i) {
      if (scene.parts()[i].body_id == m.geom_bodyid[geom]) return static_cast<int>(i);
    }
    return -1;
  };
  // Casts from `from` along unit `dir`: the part hit and where, if a part was hit.
  const auto cast = [&](const core::Vec3& from, const core::Vec3& dir, core::Vec3* hit) {
    int geom = -1;
    const mjtNum distance = mj_ray(&m, &data, from.data(), dir.data(), groups, 0, -1, &geom);
    if (distance < 0.0 || geom < 0) return -1;
    *hit = from + distance * dir;
    return part_of(geom);
  };
  core::Vec3 hit = core::Vec3::Zero();
  const core::Vec3 beam = (p_W - pivot_W).normalized();
  if (beam.allFinite()) {
    const int part = cast(pivot_W, beam, &hit);
    if (part >= 0 && (hit - p_W).norm() < kNear) return part;
  }
  // Missed: p_W is off every surface by the noise, or a mixed reading at a depth edge
  // (the spot half on a part's edge, half below it, triangulated between the two). The
  // part whose top comes nearest p_W on vertical rays around it.
  int best = -1;
  double best_distance = kFarthest;
  const core::Vec3 down(0.0, 0.0, -1.0);
  for (const double r : kRings) {
    for (int k = 0; k < (r > 0.0 ? kDirections : 1); ++k) {
      const double a = k * (2.0 * 3.14159265358979323846 / kDirections);
      const core::Vec3 from(p_W.x() + r * std::cos(a), p_W.y() + r * std::sin(a), p_W.z() + 1.0);
      const int part = cast(from, down, &hit);
      if (part >= 0 && (hit - p_W).norm() < best_distance) {
        best_distance = (hit - p_W).norm();
        best = part;
      }
    }
  }
  return best;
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
