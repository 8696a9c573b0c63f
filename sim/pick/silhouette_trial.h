// Step 2 of a pick trial on its own: the silhouette of the topmost part of a settled pile,
// by break-point following (core) on the simulated laser sensor, with the random streams
// a pick trial uses, so that `binpick silhouette --scenario F --seed S --index I` sees
// exactly the silhouette that trial I of `binpick pick` / `binpick trials` sees.
//
// Streams of trial `index` of a run with master `seed`: TrialStreamSeed(seed, index, k) for
// k = kSilhouetteSensorStream (the laser's noise while following), kBreakpointStream (the
// random points and directions of the search), kCheckSensorStream + c (criterion c's
// landing-zone measurements). The pile itself uses PileSeed (sim/pile.h).
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <vector>

#include "core/silhouette/breakpoint_follower.h"
#include "sim/sensor/laser_sensor.h"
#include "sim/scene/scenario.h"
#include "sim/scene/scene.h"

namespace binpick::sim {

inline constexpr std::uint64_t kSilhouetteSensorStream = 1;
inline constexpr std::uint64_t kBreakpointStream = 2;
inline constexpr std::uint64_t kCheckSensorStream = 100;  ///< + criterion index.

/// Seed of stream `stream` of trial `index` of a run with master `seed` (splitmix64 of
/// the three).
std::uint64_t TrialStreamSeed(std::uint64_t seed, std::int64_t index, std::uint64_t stream);

/// Where the random points of the search fall: the bin's inner rectangle, floor z = 0
/// (an origin on the floor is no workpiece), the same rectangle as the interior.
core::SearchRegion BinSearchRegion(const BinDef& bin);

/// Index of the scene part whose surface holds the measured point `p_W` (the search's
/// origin, say): the part the laser's beam from `pivot_W` towards it meets first, when
/// that hit lies within 5 mm of `p_W`; else, of vertical rays through p_W's xy and on
/// rings up to 2 cm around it, the part hit nearest p_W (in 3-D), within 2 cm (a reading
/// displaced by noise, or a mixed reading at a depth edge); -1 if none. Ground truth, for
/// naming the intended part of a pick.
int PartAtPoint(const Scene& scene, const mjData& data, const core::Vec3& p_W,
                const core::Vec3& pivot_W);

/// The silhouette of one trial, and what it cost.
struct TrialSilhouette {
  core::BreakpointResult result;
  LaserStats stats;                   ///< points requested and sensor time of the search.
  std::vector<RecordedPoint> points;  ///< every returned point, if recording was asked.
};

/// Break-point following on a LaserSensor over the settled pile `data` (of `model`, after
/// mj_kinematics), with the breakpoint parameters `params` (normally
/// scenario.planner.silhouette). `hidden_bodies`: bodies the sensor does not see (the
/// gripper). Deterministic in (seed, index); `record_points` keeps every returned point.
TrialSilhouette ExtractTrialSilhouette(const mjModel& model, const mjData& data,
                                       const Scenario& scenario,
                                       const core::BreakpointParams& params,
                                       const std::vector<int>& hidden_bodies, std::uint64_t seed,
                                       std::int64_t index, bool record_points = false);

}  // namespace binpick::sim
