// sim::PickTrial's sensing: a part's silhouette by break-point following, its grasps, and
// what the trial record takes from it.
#include <functional>

#include "core/errors.h"
#include "core/geometry/silhouette.h"
#include "core/silhouette/breakpoint_follower.h"
#include "sim/pick/pick_trial.h"
#include "sim/pick/pick_trial_common.h"
#include "sim/pick/silhouette_trial.h"
#include "sim/sensor/laser_sensor.h"
#include "sim/sensor/precision.h"

namespace binpick::sim {

using pick_trial_internal::Clock;
using pick_trial_internal::GripperBodies;
using pick_trial_internal::kExclusionMargin;
using pick_trial_internal::kPartStride;
using pick_trial_internal::Seconds;

namespace {

// The origin's reading against the floor (z = 0, the bin's inner floor) and the laser's
// sigma_z there: at the origin's xy, or under the sensor's pivot if fewer than three
// cameras see that spot.
OriginReading MeasuredOrigin(const LaserSensor& sensor, const core::Vec3& origin_W) {
  OriginReading origin;
  origin.origin_z = origin_W.z();
  origin.floor_z = 0.0;
  ExpectedPrecision precision =
      ExpectedPrecisionAt(sensor, core::Vec3(origin_W.x(), origin_W.y(), origin.floor_z));
  if (!precision.valid)
    precision = ExpectedPrecisionAt(sensor, core::Vec3(0.0, 0.0, origin.floor_z));
  origin.sigma_z = precision.valid ? precision.sigma_z : 0.0;
  return origin;
}

}  // namespace

bool SearchElsewhere(const SensedPart& sensed) {
  return sensed.silhouette.status == core::BreakpointStatus::kNoWorkpiece &&
         sensed.points > 0 && OriginAboveFloor(sensed.origin);
}

std::vector<core::SearchRegion::Disc> PickTrial::Exclusions(const std::vector<SensedPart>& parts) {
  std::vector<core::SearchRegion::Disc> discs;
  for (const SensedPart& p : parts)
    discs.push_back(core::DiscAround(p.silhouette, kExclusionMargin));
  return discs;
}

SensedPart PickTrial::Sense(const mjData& state, std::uint64_t sensor_seed,
                            std::uint64_t search_seed,
                            const std::vector<core::SearchRegion::Disc>& excluded) const {
  const Scenario& scenario = scene_.scenario();
  SensedPart out;
  LaserSensor sensor(scene_.model(), state, scenario.sensor, sensor_seed, GripperBodies(ids_));
  core::SearchRegion region = BinSearchRegion(scenario.bin);
  region.excluded = excluded;
  out.silhouette =
      core::FollowBreakpoints(sensor, region, scenario.planner.silhouette, search_seed);
  out.points = sensor.stats().points;
  out.sensor_time = sensor.stats().sensor_time;
  out.origin = MeasuredOrigin(sensor, out.silhouette.origin_W);
  if (out.silhouette.status == core::BreakpointStatus::kNoWorkpiece) return out;

  const auto plan_start = Clock::now();
  try {
    out.normalized = core::NormalizeSilhouette(out.silhouette.silhouette);
    out.grasps = core::FindGrasps(out.normalized, PlannerGrasper(scenario));
  } catch (const core::InputError& e) {
    // A measured outline can cross itself (noise at a tight corner): nothing to plan on.
    out.plan_error = e.what();
  }
  out.plan_time = Seconds(plan_start);
  out.target = PartAtPoint(scene_, state, out.silhouette.origin_W, scenario.sensor.laser_pivot);
  return out;
}

const SensedPart& PickTrial::SensePart(const mjData& state,
                                       const std::function<std::uint64_t(std::uint64_t)>& stream,
                                       int k, std::vector<SensedPart>* parts) const {
  while (static_cast<int>(parts->size()) <= k) {
    const auto j = static_cast<std::uint64_t>(parts->size());
    parts->push_back(Sense(state, stream(kSilhouetteSensorStream + kPartStride * j),
                           stream(kBreakpointStream + kPartStride * j), Exclusions(*parts)));
    if (observer_ != nullptr) observer_->OnPart(static_cast<int>(j), parts->back());
  }
  return (*parts)[static_cast<size_t>(k)];
}

void PickTrial::Record(const SensedPart& sensed, PickTrialResult* r) const {
  r->points += sensed.points;
  const std::vector<core::MeasurementRecord>& trace = sensed.silhouette.trace;
  PointsByPhase& phases = r->points_by_phase ? *r->points_by_phase : r->points_by_phase.emplace();
  if (!r->verification) r->verification.emplace();
  phases.origin += core::CountMeasurements(trace, core::MeasurementKind::kRandom);
  phases.march += core::CountMeasurements(trace, core::MeasurementKind::kMarch);
  phases.following +=
      core::CountMeasurements(trace, core::MeasurementKind::kFollow) +
      core::CountMeasurements(trace, core::MeasurementKind::kBisect);
  r->sensing_time_s += sensed.sensor_time;
  r->simulated_time_s += sensed.sensor_time;
  r->planning_time_s += sensed.plan_time;
  ++r->parts_tried;
  if (!r->origin_W.allFinite() && !sensed.silhouette.origin_W.isZero(0.0)) {
    r->origin_W = sensed.silhouette.origin_W;
  }
  if (sensed.silhouette.status == core::BreakpointStatus::kNoWorkpiece) {
    if (r->parts_tried == 1) {  // later: the earlier part's outcome stands.
      r->outcome = PickOutcome::kNoWorkpiece;
      r->detail = sensed.silhouette.reason;
    }
    return;
  }
  r->origin_W = sensed.silhouette.origin_W;
  r->grasps_found = static_cast<int>(sensed.grasps.size());
  r->target_part = sensed.target;
  r->target_model.clear();
  if (sensed.target >= 0) {
    const ScenePart& part = scene_.parts()[static_cast<size_t>(sensed.target)];
    r->target_model = scene_.workpieces()[static_cast<size_t>(part.workpiece)].name;
  }
  if (sensed.grasps.empty()) {
    r->outcome = PickOutcome::kNoGrasp;
    r->detail = sensed.plan_error.empty() ? "no stable grasp on the silhouette"
                                          : "silhouette: " + sensed.plan_error;
  }
}

}  // namespace binpick::sim
