// sim::PickTrial's pick on the sensed parts: the parts tried in turn (PickOnParts), the
// grasps ranked, ruled out by known geometry or by the landing checks, and the one
// admitted executed.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/geometry/polyline_approximation.h"
#include "core/geometry/silhouette.h"
#include "core/planner/grasp.h"
#include "core/planner/ranking.h"
#include "sim/pick/grasp_verification.h"
#include "sim/pick/gripper_model.h"
#include "sim/pick/lift_check.h"
#include "sim/pick/pick_trial.h"
#include "sim/pick/pick_trial_common.h"
#include "sim/sensor/laser_sensor.h"

namespace binpick::sim {

using pick_trial_internal::Clock;
using pick_trial_internal::GripperBodies;
using pick_trial_internal::kExclusionMargin;
using pick_trial_internal::Mix;
using pick_trial_internal::Seconds;

namespace {

// Stream salts of the parts sensed again after a grasp released by the grip check.
constexpr std::uint64_t kResenseSensorSalt = 0x5EC0AD5E11A5ULL;
constexpr std::uint64_t kResenseSearchSalt = 0x5EC0AD5EA2C4ULL;

// A grasp whose pads would overlap the part's side by less than this (something high
// lies in a landing zone, or the part is thin and lies on something) is skipped: at least
// half the insertion depth, but never more than this for thin parts.
constexpr double kMinInsertionFraction = 0.5;
constexpr double kMinGripHeight = 0.005;
// Opened fingers must clear the planned contact lines by this much on each side: a few
// times the silhouette's error, or they come down on the part's top.
constexpr double kMinSideClearance = 0.004;
// The part's height is measured this far inside the contacts, towards the grasp centre,
// at these fractions along each contact.
constexpr double kTopInset = 0.003;
constexpr double kContactSamples[] = {0.0, 0.15, 0.5, 0.85, 1.0};
// Landing-zone readings this close to the silhouette (or inside it) would see the part
// itself; they are not taken. About the silhouette's accuracy (README, "Silhouette").
constexpr double kOutlineTolerance = 0.003;
// A grasp moved along its jaws stays this far inside its Delta delta: a few times the
// silhouette's error, so that the jaw's end does not come off the edge's end. At most
// this many positions per grasp, nearest the representative one first.
constexpr double kSlideMargin = 0.003;
constexpr int kMaxSlidesPerGrasp = 4;

// Whether the palm (the hand's widest part, far below the rim at any grasp depth) stays
// inside the bin's inner walls, with a clearance, at the grasp's pose.
bool PalmInsideBin(const Scenario& scenario, const core::Grasp& grasp) {
  constexpr double kWallClearance = 0.005;
  const Eigen::Vector2d half = PalmHalfExtents(scenario.gripper);
  const core::Vec2 u(std::cos(grasp.theta), std::sin(grasp.theta));
  const core::Vec2 n(-u.y(), u.x());
  const core::Vec2 reach = (u * half.x()).cwiseAbs() + (n * half.y()).cwiseAbs();
  const core::Vec2 limit(0.5 * scenario.bin.inner_size[0] - kWallClearance,
                         0.5 * scenario.bin.inner_size[1] - kWallClearance);
  return ((grasp.center.cwiseAbs() + reach) - limit).maxCoeff() <= 0.0;
}

// The outcome of a pick and the part it was on (what a released attempt leaves standing).
void CopyOutcomeAndTarget(const PickTrialResult& from, PickTrialResult* to) {
  to->outcome = from.outcome;
  to->detail = from.detail;
  to->target_part = from.target_part;
  to->target_model = from.target_model;
  to->origin_W = from.origin_W;
  to->grasps_found = from.grasps_found;
}

// Records the attempt on `sensed` as it stands in `r`: `result`, or r's outcome when
// null; `closed`: a grasp was executed on this part (r->execution is its pick).
void AddAttempt(const SensedPart& sensed, const char* result, bool closed, PickTrialResult* r) {
  PartAttempt a;
  a.target_part = r->target_part;
  a.target_model = r->target_model;
  a.grasps_found = static_cast<int>(sensed.grasps.size());
  a.result = result != nullptr ? result : PickOutcomeName(r->outcome);
  a.detail = r->detail;
  if (closed && r->execution && r->grasp) {
    a.grip_opening = r->execution->grip_opening;
    a.aperture = r->grasp->aperture;
  }
  r->attempts.push_back(std::move(a));
}

}  // namespace

bool PickTrial::PickOnParts(const std::function<const SensedPart&(int)>& sensed_at,
                            const core::Criterion& criterion,
                            const std::function<std::uint64_t(int)>& check_seed,
                            const std::function<void()>& prepare, mjData* data,
                            PickTrialResult* r) {
  // After a grasp released by the grip check, `data` is no longer the state the parts
  // were sensed in: the next parts are sensed again from `data` (what a cell would do),
  // excluding every part tried so far, and the state is not prepared again.
  std::vector<SensedPart> resensed;
  const int max_parts = scene_.scenario().planner.max_parts_tried;
  resensed.reserve(static_cast<size_t>(max_parts));
  std::vector<core::SearchRegion::Disc> tried;
  // The record of the released attempt: it stands if no later grasp is executed.
  bool released = false;
  PickTrialResult released_record;
  const auto finish = [&]() {
    if (released) CopyOutcomeAndTarget(released_record, r);
    return released;
  };
  for (int k = 0; k < max_parts; ++k) {
    const SensedPart* part = nullptr;
    if (!released) {
      part = &sensed_at(k);
    } else {
      const std::uint64_t seed = check_seed(k);
      resensed.push_back(
          Sense(*data, Mix(seed ^ kResenseSensorSalt), Mix(seed ^ kResenseSearchSalt), tried));
      part = &resensed.back();
    }
    const SensedPart& sensed = *part;
    tried.push_back(core::DiscAround(sensed.silhouette, kExclusionMargin));
    Record(sensed, r);
    const auto attempt = [&](const char* result, bool closed = false) {
      AddAttempt(sensed, result, closed, r);
    };
    if (sensed.silhouette.status == core::BreakpointStatus::kNoWorkpiece) {
      if (r->parts_tried == 1) {
        attempt(nullptr);
      } else {
        attempt("no_workpiece");
        r->attempts.back().detail = sensed.silhouette.reason;
      }
      if (SearchElsewhere(sensed)) continue;
      return finish();
    }
    if (sensed.grasps.empty()) {
      attempt(nullptr);
      continue;
    }
    if (!released) prepare();
    std::optional<PickResult> previous = std::move(r->execution);
    r->execution.reset();
    // Every part but the last one tried gets the grip and hold checks: a grasp released
    // by them leaves parts to try.
    RankCheckExecute(sensed, k, criterion, check_seed(k), data, r, k + 1 < max_parts);
    if (!r->execution) {
      attempt(nullptr);
      r->execution = std::move(previous);
      continue;
    }
    const PickResult& e = *r->execution;
    const bool put_back = e.hold_check_failed || e.lift_check_failed;
    attempt(e.grip_check_failed ? "released"
            : put_back          ? "put_back"
            : e.backed_off      ? "backed_off"
                                : nullptr,
            true);
    if (!e.grip_check_failed && !put_back && !e.backed_off) return true;
    released = true;
    CopyOutcomeAndTarget(*r, &released_record);
  }
  return finish();
}

std::string PickTrial::RuledOutByGeometry(const core::Grasp& grasp) const {
  const Scenario& scenario = scene_.scenario();
  const GripperDef& gripper = scenario.gripper;
  if (!PalmInsideBin(scenario, grasp)) return "wall";  // the hand would hit the bin wall.
  if (std::min(grasp.aperture + 2.0 * gripper.approach_margin, gripper.max_opening) -
          grasp.aperture <
      2.0 * kMinSideClearance) {
    return "wide";  // too close to the maximum opening to come down beside the part.
  }
  return "";
}

ReadingCache PickTrial::CheckReadings(const SensedPart& sensed, LaserSensor* checks) const {
  // Next to the outline a reading sees the part's top or what lies beside it: it is not
  // taken for another point, which may lie on the other side of the edge.
  const core::Silhouette& outline = sensed.normalized;
  ReadingCache cache(
      LaserHeights(checks),
      [&outline](const Eigen::Vector2d& xy) {
        return core::DistanceToOutline(outline, xy) > kOutlineTolerance;
      });
  // The part's trace was taken in the state the checks are made in.
  for (const core::MeasurementRecord& m : sensed.silhouette.trace) {
    cache.Remember(m.target_W, m.p_WS ? std::optional<double>(m.p_WS->z()) : std::nullopt);
  }
  return cache;
}

std::optional<PickTrial::Admission> PickTrial::CheckLanding(const SensedPart& sensed,
                                                            const core::Grasp& grasp,
                                                            ReadingCache* cache,
                                                            MeasuredCheck* rejected) const {
  const Scenario& scenario = scene_.scenario();
  const GripperDef& gripper = scenario.gripper;
  const auto height = [cache](const core::Vec2& xy, double* max_z) {
    if (const auto z = cache->At(xy)) *max_z = std::max(*max_z, *z);
  };
  cache->Charge(ReadingPurpose::kHeights);
  // The trace's contours, part on their left (the normalized ones are oriented by nesting).
  const core::Silhouette& traced = sensed.silhouette.silhouette;
  // The part's heights: at the centre and just inside each contact (along it, where
  // that is on the part). A tilted part is lower at one contact: the fingertips must
  // get below the lower one, so the descent is set from the lower contact's median
  // reading (a median, so that a stray reading of what lies below does not count).
  double top = -std::numeric_limits<double>::infinity();
  double grip = std::numeric_limits<double>::infinity();
  height(grasp.center, &top);
  for (const core::Segment2& contact : grasp.contacts) {
    std::vector<double> readings;
    for (const double t : kContactSamples) {
      const core::Vec2 at = contact.a + t * (contact.b - contact.a);
      const core::Vec2 to_center = grasp.center - at;
      const double length = to_center.norm();
      const core::Vec2 inset =
          length > kTopInset ? core::Vec2(at + to_center * (kTopInset / length)) : at;
      // A finger bridging a notch touches at its ends: its middle is over the notch.
      if (!core::OnPartSide(traced, inset)) continue;
      double z = -std::numeric_limits<double>::infinity();
      height(inset, &z);
      if (std::isfinite(z)) readings.push_back(z);
    }
    if (readings.empty()) continue;
    std::sort(readings.begin(), readings.end());
    top = std::max(top, readings.back());
    grip = std::min(grip, readings[readings.size() / 2]);
  }
  if (!std::isfinite(top)) top = sensed.silhouette.origin_W.z();
  if (!std::isfinite(grip)) grip = top;
  // The landing zones, but for readings next to the outline, which would see the part's
  // edge. Zone points inside the outline are measured: where a finger would come down on
  // the part's own higher face (a notch, a tilted part), that face is in its way.
  // The fingertips stop landing_clearance above the zones' highest reading: one reading
  // above `blocking` leaves less than min_grip of the part's side to the pads, whatever
  // the zone's other readings, so the zones are not measured further.
  const double min_grip =
      std::min(kMinInsertionFraction * gripper.insertion_depth, kMinGripHeight);
  const double blocking = grip - gripper.landing_clearance - min_grip;
  // Both zones' points farthest first: a neighbour in either zone is met early.
  const std::array<LandingZone, 2> zones =
      FingerLandingZones(gripper, grasp.center, grasp.theta, grasp.aperture);
  std::vector<core::Vec2> zone_points;
  for (const LandingZone& zone : zones) {
    for (const Eigen::Vector2d& xy : zone.SamplePoints()) {
      if (core::DistanceToOutline(sensed.normalized, xy) > kOutlineTolerance) {
        zone_points.push_back(xy);
      }
    }
  }
  double landing = -std::numeric_limits<double>::infinity();
  cache->Charge(ReadingPurpose::kLanding);
  for (const core::Vec2& xy : core::FarthestFirst(std::move(zone_points))) {
    if (const auto z = cache->Near(xy, 0.5 * zones[0].spacing)) landing = std::max(landing, *z);
    if (landing > blocking) {
      *rejected = MeasuredCheck::kLanding;
      return std::nullopt;
    }
  }
  if (!std::isfinite(landing)) landing = 0.0;  // no return at all: assume the floor.
  const double tip = DescentTipHeight(gripper, grip, landing);
  if (grip - tip < min_grip) {
    *rejected = MeasuredCheck::kLanding;
    return std::nullopt;
  }
  // The walks first: they cost a few readings and reject more grasps than the palm's
  // grid, which then takes the walks' readings where they lie on it.
  if (scenario.planner.verify == "full") {
    cache->Charge(ReadingPurpose::kContacts);
    if (!GapToContacts(sensed.normalized, sensed.silhouette.origin_W, grasp,
                       scenario.planner.silhouette.dz, kTopInset,
                       cache->Within(0.5 * kWalkStep))
             .empty()) {
      *rejected = MeasuredCheck::kContacts;
      return std::nullopt;
    }
    const double palm_spacing = scenario.planner.palm_check_spacing;
    cache->Charge(ReadingPurpose::kPalm);
    if (!PalmObstruction(gripper, grasp, tip, cache->Within(0.5 * palm_spacing), palm_spacing)
             .empty()) {
      *rejected = MeasuredCheck::kPalm;
      return std::nullopt;
    }
  }
  return Admission{top, grip, landing};
}

std::optional<std::pair<core::Grasp, PickTrial::Admission>> PickTrial::SlideAlongJaws(
    const SensedPart& sensed, const std::vector<const core::Grasp*>& rejected,
    ReadingCache* cache, GraspVerification* checks) const {
  const PlannerDef& planner = scene_.scenario().planner;
  if (!(planner.slide_step > 0.0) || rejected.empty()) return std::nullopt;
  const core::Grasper grasper = PlannerGrasper(scene_.scenario());
  const std::vector<core::Primitive> primitives =
      core::SegmentPrimitives(sensed.normalized, grasper);
  for (const core::Grasp* grasp : rejected) {
    for (const double delta :
         core::SlideOffsets(*grasp, planner.slide_step, kSlideMargin, kMaxSlidesPerGrasp)) {
      const core::Grasp moved = core::GraspAtDelta(*grasp, delta, primitives, grasper);
      if (!RuledOutByGeometry(moved).empty()) continue;
      ++checks->slid;
      MeasuredCheck why = MeasuredCheck::kLanding;
      if (const std::optional<Admission> admission = CheckLanding(sensed, moved, cache, &why)) {
        ++checks->slid_admitted;
        ++checks->checked;
        return std::make_pair(moved, *admission);
      }
    }
  }
  return std::nullopt;
}

void PickTrial::Execute(const SensedPart& sensed, const core::Grasp& grasp,
                        const Admission& admission, mjData* data, PickTrialResult* r,
                        bool grip_check, LaserSensor* lift_sensor) {
  const Scenario& scenario = scene_.scenario();
  const GripperDef& gripper = scenario.gripper;
  r->grasp = grasp;
  r->part_top_z = admission.part_top_z;
  r->grip_z = admission.grip_z;
  r->landing_max_z = admission.landing_max_z;
  PickRequest request;
  request.center_W = grasp.center;
  request.theta = grasp.theta;
  request.aperture = grasp.aperture;
  request.part_top_z = admission.part_top_z;
  request.tip_z = DescentTipHeight(gripper, admission.grip_z, admission.landing_max_z);
  // The label only: which part the pick was meant for, none if the origin lay on none.
  request.target_body =
      sensed.target >= 0 ? scene_.parts()[static_cast<size_t>(sensed.target)].body_id : -1;
  request.grip_check_tolerance = grip_check ? GripCheckTolerance(grasp.aperture) : -1.0;
  request.hold_check = grip_check && gripper.hold_check;
  request.back_off_on_abort = grip_check;
  if (grip_check && gripper.lift_check && lift_sensor != nullptr) {
    request.lift_check = LiftCheck(sensed, grasp, lift_sensor);
  }
  FillCellRequest(r->criterion, &request);
  r->execution = ExecutePick(*pick_model_, data, ids_, gripper, request);
  r->outcome = r->execution->outcome;
  r->detail = r->execution->detail;
  r->simulated_time_s += r->execution->sim_time;
}

void PickTrial::RankCheckExecute(const SensedPart& sensed, int k, const core::Criterion& criterion,
                                 std::uint64_t check_seed, mjData* data, PickTrialResult* r,
                                 bool grip_check) {
  const Scenario& scenario = scene_.scenario();
  if (!OriginAboveFloor(sensed.origin)) {
    // The origin is the floor seen through a gap, as far as the laser can tell.
    r->outcome = PickOutcome::kNoWorkpiece;
    r->detail = OriginOnFloorReason(sensed.origin);
    return;
  }
  const auto rank_start = Clock::now();
  std::vector<core::Grasp> order = sensed.grasps;
  core::RankingContext context(sensed.normalized, PlannerGrasper(scenario));
  context.seed = ranking_seed_;
  core::RankGrasps(criterion, context, &order);
  r->planning_time_s += Seconds(rank_start);
  if (observer_ != nullptr) observer_->OnRanked(r->criterion, k, order);

  LaserSensor checks(scene_.model(), *data, scenario.sensor, check_seed, GripperBodies(ids_));
  ReadingCache readings = CheckReadings(sensed, &checks);
  const core::Grasp* chosen = nullptr;
  std::optional<Admission> admission;
  // Known geometry rules grasps out for free; only the measured checks count as tries.
  GraspVerification part_checks;
  GraspVerification& c = part_checks;
  std::vector<const core::Grasp*> rejected_here;  // by the wall or a measured check
  const int max_tried = scenario.planner.max_grasps_tried;
  for (size_t g = 0; g < order.size() && c.checked < max_tried && chosen == nullptr; ++g) {
    const std::string ruled_out = RuledOutByGeometry(order[g]);
    if (!ruled_out.empty()) {
      ++(ruled_out == "wall" ? c.wall : c.wide);
      if (ruled_out == "wall") rejected_here.push_back(&order[g]);
      continue;
    }
    MeasuredCheck rejected = MeasuredCheck::kLanding;
    admission = CheckLanding(sensed, order[g], &readings, &rejected);
    if (admission) {
      chosen = &order[g];
      ++c.checked;
    } else {
      c.CountRejection(rejected);
      rejected_here.push_back(&order[g]);
    }
  }
  std::optional<std::pair<core::Grasp, Admission>> slid;
  if (chosen == nullptr) slid = SlideAlongJaws(sensed, rejected_here, &readings, &c);
  if (slid) {
    chosen = &slid->first;
    admission = slid->second;
  }
  r->grasps_skipped += c.wall + c.wide + c.landing + c.palm + c.contacts;
  *r->verification += c;
  // The checks' points, the lift check's among them, once the pick is over.
  const auto count_points = [&]() {
    r->verification->points += ReadingsByCheck(readings, checks.stats().points);
    r->points += checks.stats().points;
    r->points_by_phase->verification += checks.stats().points;
    r->sensing_time_s += checks.stats().sensor_time;
    r->simulated_time_s += checks.stats().sensor_time;
  };
  if (chosen == nullptr) {
    count_points();
    r->outcome = PickOutcome::kNoGrasp;
    r->detail = "no admissible grasp among the " + std::to_string(order.size()) + ": " +
                std::to_string(c.landing) + " with occupied landing zones, " +
                std::to_string(c.palm) + " with the palm's footprint occupied, " +
                std::to_string(c.contacts) + " with a contact off the traced part, " +
                std::to_string(c.wall) + " too near the bin wall, " +
                std::to_string(c.wide) + " too wide to open around" +
                (c.slid > 0 ? "; " + std::to_string(c.slid) + " positions slid along the jaws"
                            : std::string());
    return;
  }
  Execute(sensed, *chosen, *admission, data, r, grip_check, &checks);
  count_points();
}

std::function<LiftAnswer(const mjData&, double, bool)> PickTrial::LiftCheck(
    const SensedPart& sensed, const core::Grasp& grasp, LaserSensor* sensor) const {
  const Scenario& scenario = scene_.scenario();
  const HandFootprint hand{grasp.center, grasp.theta, PalmHalfExtents(scenario.gripper)};
  LiftProbeOptions options;
  options.dz = scenario.planner.silhouette.dz;
  options.outline_tolerance = kOutlineTolerance;
  return MakeLiftCheck(SelectLiftProbes(sensed.silhouette, sensed.normalized, hand, options),
                       sensor);
}

void PickTrial::FillCellRequest(const std::string& criterion, PickRequest* request) const {
  for (const ScenePart& p : scene_.parts()) request->part_bodies.push_back(p.body_id);
  request->rim_z = scene_.scenario().bin.height;
  request->floor_z = 0.0;
  request->sleep = sleep_.get();
  if (observer_ != nullptr) {
    request->on_checkpoint = [this, criterion](PickCheckpoint checkpoint, const mjData& d) {
      observer_->OnCheckpoint(criterion, checkpoint, d);
    };
    request->step_observer = observer_->StepsOf(criterion);
  }
}

}  // namespace binpick::sim
