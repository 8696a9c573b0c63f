#include "sim/pick/pick_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "core/silhouette/breakpoint_follower.h"
#include "core/errors.h"
#include "core/geometry/polyline_approximation.h"
#include "core/planner/ranking.h"
#include "core/geometry/silhouette.h"
#include "sim/sensor/depth_camera.h"
#include "sim/sensor/laser_sensor.h"
#include "sim/scene/pile.h"
#include "sim/pick/silhouette_trial.h"

namespace binpick::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// SplitMix64 finaliser (PickFrom's streams from its one seed).
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
// Trial streams: TrialStreamSeed and the stream numbers of sim/silhouette_trial.h.
// Streams of the k-th part tried in a pick: the ones above + k * kPartStride.
constexpr std::uint64_t kPartStride = 1000;
// --evaluate-all: candidate g's landing checks read this stream + g (one per grasp, so a
// candidate's outcome does not depend on which criteria chose it).
constexpr std::uint64_t kCandidateCheckStream = std::uint64_t{1} << 32;
// A part already tried is excluded from the next search within its break points' disc
// grown by this much (so the next origin is not a point on its rim).
constexpr double kExclusionMargin = 0.01;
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
// Simulated time the settled pile runs under the pick physics before it is sensed.
constexpr double kResettleTime = 0.2;
// The part's height is measured this far inside the contacts, towards the grasp centre,
// at these fractions along each contact.
constexpr double kTopInset = 0.003;
constexpr double kContactSamples[] = {0.0, 0.15, 0.5, 0.85, 1.0};
// Landing-zone readings this close to the silhouette (or inside it) would see the part
// itself; they are not taken. About the silhouette's accuracy (README, "Silhouette").
constexpr double kOutlineTolerance = 0.003;

std::vector<int> GripperBodies(const GripperIds& ids) {
  return {ids.hand_body, ids.finger_body[0], ids.finger_body[1]};
}

// Inside the silhouette: even-odd over its closed contours.
bool InsideOutline(const core::Silhouette& silhouette, const core::Vec2& p) {
  bool inside = false;
  for (const core::Contour& contour : silhouette.contours) {
    if (contour.closed && core::ContourContains(contour, p)) inside = !inside;
  }
  return inside;
}

// Inside the silhouette or within `tolerance` of any of its edges.
bool OnOutline(const core::Silhouette& silhouette, const core::Vec2& p, double tolerance) {
  for (const core::Contour& contour : silhouette.contours) {
    const size_t n = contour.points.size();
    const size_t edges = contour.closed ? n : n - 1;
    for (size_t i = 0; i < edges; ++i) {
      if (core::DistanceToSegment(p, contour.points[i], contour.points[(i + 1) % n]) <= tolerance) {
        return true;
      }
    }
  }
  return InsideOutline(silhouette, p);
}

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

// The scenario's scene with the gripper and the table added.
Scene BuildPickScene(const Scenario& scenario) {
  const GripperMjcf gripper = BuildGripperMjcf(scenario.gripper);
  SceneExtras extras;
  extras.worldbody = gripper.worldbody;
  extras.actuator = gripper.actuator;
  extras.equality = gripper.equality;
  extras.contact = gripper.contact;
  extras.extra_bodies = 3;
  return Scene::Build(scenario, extras);
}

// Hands a trial's pile mjData to the next trial when it goes out of scope.
class SparePile {
 public:
  SparePile(PileResult* pile, DataPtr* spare) : pile_(pile), spare_(spare) {}
  ~SparePile() {
    if (pile_->data) *spare_ = std::move(pile_->data);
  }
  SparePile(const SparePile&) = delete;
  SparePile& operator=(const SparePile&) = delete;

 private:
  PileResult* pile_;
  DataPtr* spare_;
};

// A copy of the scene's model with the pick-phase solver settings.
ModelPtr MakePickModel(const mjModel& scene_model, const PickPhysicsDef& pick) {
  ModelPtr m(mj_copyModel(nullptr, &scene_model));
  if (!m) throw std::runtime_error("mj_copyModel failed");
  m->opt.timestep = pick.timestep;
  m->opt.solver = pick.solver == "PGS" ? mjSOL_PGS : pick.solver == "CG" ? mjSOL_CG : mjSOL_NEWTON;
  m->opt.iterations = pick.iterations;
  m->opt.tolerance = pick.tolerance;
  m->opt.cone = pick.cone == "elliptic" ? mjCONE_ELLIPTIC : mjCONE_PYRAMIDAL;
  m->opt.impratio = pick.impratio;
  m->opt.noslip_iterations = pick.noslip_iterations;
  return m;
}

}  // namespace

PickTrial::PickTrial(const Scenario& scenario)
    : scene_(BuildPickScene(scenario)),
      pick_model_(MakePickModel(scene_.model(), scenario.physics.pick)),
      ids_(FindGripperIds(scene_.model())),
      work_(scene_.MakeData()) {
  if (scenario.physics.pick.sleep_time > 0.0) {
    std::vector<int> bodies;
    for (const ScenePart& p : scene_.parts()) bodies.push_back(p.body_id);
    PartSleepDef def;
    def.time_to_sleep = scenario.physics.pick.sleep_time;
    sleep_ = std::make_unique<PartSleep>(pick_model_.get(), std::move(bodies), def);
  }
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

namespace {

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
  resensed.reserve(kMaxPartsTried);
  std::vector<core::SearchRegion::Disc> tried;
  // The record of the released attempt: it stands if no later grasp is executed.
  bool released = false;
  PickTrialResult released_record;
  const auto finish = [&]() {
    if (released) CopyOutcomeAndTarget(released_record, r);
    return released;
  };
  for (int k = 0; k < kMaxPartsTried; ++k) {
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
      return finish();
    }
    if (sensed.grasps.empty()) {
      attempt(nullptr);
      continue;
    }
    if (!released) prepare();
    std::optional<PickResult> previous = std::move(r->execution);
    r->execution.reset();
    // Every part but the last one tried gets the grip check: a grasp released by it
    // leaves parts to try.
    RankCheckExecute(sensed, k, criterion, check_seed(k), data, r, k + 1 < kMaxPartsTried);
    if (!r->execution) {
      attempt(nullptr);
      r->execution = std::move(previous);
      continue;
    }
    attempt(r->execution->grip_check_failed ? "released" : nullptr, true);
    if (!r->execution->grip_check_failed) return true;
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

std::optional<PickTrial::Admission> PickTrial::CheckLanding(const SensedPart& sensed,
                                                            const core::Grasp& grasp,
                                                            LaserSensor* checks) const {
  const GripperDef& gripper = scene_.scenario().gripper;
  const auto height = [checks](const core::Vec2& xy, double* max_z) {
    if (const auto p = checks->Measure(xy)) *max_z = std::max(*max_z, p->z());
  };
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
      if (!InsideOutline(sensed.normalized, inset)) continue;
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
  // The landing zones, where they are off the part itself (its own top is not in the
  // fingers' way: the planner put them outside its outline).
  double landing = -std::numeric_limits<double>::infinity();
  for (const LandingZone& zone :
       FingerLandingZones(gripper, grasp.center, grasp.theta, grasp.aperture)) {
    for (const Eigen::Vector2d& xy : zone.SamplePoints()) {
      if (!OnOutline(sensed.normalized, xy, kOutlineTolerance)) height(xy, &landing);
    }
  }
  if (!std::isfinite(landing)) landing = 0.0;  // no return at all: assume the floor.
  const double tip = DescentTipHeight(gripper, grip, landing);
  if (grip - tip < std::min(kMinInsertionFraction * gripper.insertion_depth, kMinGripHeight)) {
    return std::nullopt;
  }
  return Admission{top, grip, landing};
}

void PickTrial::Execute(const SensedPart& sensed, const core::Grasp& grasp,
                        const Admission& admission, mjData* data, PickTrialResult* r,
                        bool grip_check) {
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
  request.target_body = scene_.parts()[static_cast<size_t>(sensed.target)].body_id;
  for (const ScenePart& p : scene_.parts()) request.part_bodies.push_back(p.body_id);
  request.rim_z = scenario.bin.height;
  request.floor_z = 0.0;
  request.grip_check_tolerance = grip_check ? GripCheckTolerance(grasp.aperture) : -1.0;
  request.sleep = sleep_.get();
  if (observer_ != nullptr) {
    const std::string criterion = r->criterion;
    request.on_checkpoint = [this, criterion](PickCheckpoint checkpoint, const mjData& d) {
      observer_->OnCheckpoint(criterion, checkpoint, d);
    };
    request.step_observer = observer_->StepsOf(criterion);
  }
  r->execution = ExecutePick(*pick_model_, data, ids_, gripper, request);
  r->outcome = r->execution->outcome;
  r->detail = r->execution->detail;
  r->simulated_time_s += r->execution->sim_time;
}

void PickTrial::RankCheckExecute(const SensedPart& sensed, int k, const core::Criterion& criterion,
                                 std::uint64_t check_seed, mjData* data, PickTrialResult* r,
                                 bool grip_check) {
  const Scenario& scenario = scene_.scenario();
  if (sensed.target < 0) {
    // The origin is on no part (the floor seen through a gap, say): nothing to aim at.
    r->outcome = PickOutcome::kNoWorkpiece;
    r->detail = "the silhouette's origin lies on no part";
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
  const core::Grasp* chosen = nullptr;
  std::optional<Admission> admission;
  int skipped_wall = 0, skipped_wide = 0, skipped_landing = 0;
  // Known geometry rules grasps out for free; only the measured checks count as tries.
  int tries = 0;
  for (size_t g = 0; g < order.size() && tries < kMaxGraspsTried && chosen == nullptr; ++g) {
    const std::string ruled_out = RuledOutByGeometry(order[g]);
    if (!ruled_out.empty()) {
      ++(ruled_out == "wall" ? skipped_wall : skipped_wide);
      continue;
    }
    ++tries;
    admission = CheckLanding(sensed, order[g], &checks);
    if (admission) {
      chosen = &order[g];
    } else {
      ++skipped_landing;
    }
  }
  r->points += checks.stats().points;
  r->sensing_time_s += checks.stats().sensor_time;
  r->simulated_time_s += checks.stats().sensor_time;
  r->grasps_skipped += skipped_wall + skipped_wide + skipped_landing;
  if (chosen == nullptr) {
    r->outcome = PickOutcome::kNoGrasp;
    r->detail = "no admissible grasp among the " + std::to_string(order.size()) + ": " +
                std::to_string(skipped_landing) + " with occupied landing zones, " +
                std::to_string(skipped_wall) + " too near the bin wall, " +
                std::to_string(skipped_wide) + " too wide to open around";
    return;
  }
  Execute(sensed, *chosen, *admission, data, r, grip_check);
}

std::string PickTrial::Resettle(mjData* pile) {
  mjData* d = work_.get();
  CopyDataInUse(*pick_model_, *pile, d);
  const int steps = static_cast<int>(std::ceil(kResettleTime / pick_model_->opt.timestep));
  StepObserver* const watch = observer_ != nullptr ? observer_->StepsOf("") : nullptr;
  for (int i = 0; i < steps; ++i) {
    mj_step(pick_model_.get(), d);
    if (watch != nullptr) watch->OnStep(*pick_model_, *d);
    for (int k = 0; k < pick_model_->nv; ++k) {
      if (!std::isfinite(d->qvel[k]) || std::abs(d->qvel[k]) > kMaxPhysicalSpeed) {
        return "velocity " + std::to_string(d->qvel[k]) + " at dof " + std::to_string(k) +
               " at t = " + std::to_string(d->time) + " s";
      }
    }
  }
  CopyDataInUse(*pick_model_, *d, pile);
  return "";
}

PileResult PickTrial::SettledPile(std::uint64_t seed, std::int64_t index) {
  std::vector<std::string> discarded;
  DataPtr recycled = std::move(spare_pile_);
  for (int draw = 0;;) {
    PileResult pile =
        GeneratePile(scene_, seed, static_cast<int>(index), draw, std::move(recycled),
                     observer_ != nullptr ? observer_->StepsOf("") : nullptr);
    discarded.insert(discarded.end(), pile.discarded.begin(), pile.discarded.end());
    pile.discarded = discarded;
    if (pile.status == PileStatus::kExploded) return pile;
    // The pile settled under the settling physics; it takes the pick physics' contact
    // forces (another friction cone and impratio jolt it a little) before it is sensed.
    // A blow-up there is the simulator's too: the next draw replaces it.
    if (const std::string why = Resettle(pile.data.get()); !why.empty()) {
      pile.status = PileStatus::kExploded;
      pile.detail = "under the pick physics: " + why;
      if (pile.draw + 1 >= kMaxPileDraws) return pile;
      discarded.push_back("draw " + std::to_string(pile.draw) + ": " + pile.detail);
      draw = pile.draw + 1;
      recycled = std::move(pile.data);
      continue;
    }
    mj_forward(pick_model_.get(), pile.data.get());
    pile.truth = ComputeGroundTruth(scene_, *pile.data);
    return pile;
  }
}

std::vector<PickTrialResult> PickTrial::Run(std::uint64_t seed, std::int64_t index,
                                            const std::vector<std::string>& criteria) {
  const auto trial_start = Clock::now();
  ranking_seed_ = core::RankingSeed(seed, index);
  // Each criterion: a grasp source, or a ranking criterion of the paper's pipeline.
  std::vector<GraspSource*> sources;
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) {
    sources.push_back(Source(name));
    ranked.push_back(sources.back() != nullptr ? nullptr : &core::FindCriterion(name));
  }

  std::vector<PickTrialResult> results(criteria.size());
  for (size_t c = 0; c < criteria.size(); ++c) results[c].criterion = criteria[c];
  const auto set_wall_times = [&]() {
    const double shared = Seconds(trial_start);
    double own = 0.0;
    for (const PickTrialResult& r : results) own += r.execution ? r.execution->wall_time : 0.0;
    for (PickTrialResult& r : results) {
      r.wall_time_s = (shared - own) / static_cast<double>(results.size()) +
                      (r.execution ? r.execution->wall_time : 0.0);
    }
    return results;
  };

  // 1. The pile (its mjData goes back to spare_pile_ however the trial ends).
  PileResult pile = SettledPile(seed, index);
  const SparePile keep_pile(&pile, &spare_pile_);
  for (PickTrialResult& r : results) {
    r.pile_status = PileStatusName(pile.status);
    r.pile_draws = pile.draw + 1;
    r.pile_discarded = pile.discarded;
  }
  if (pile.status == PileStatus::kExploded) {
    for (PickTrialResult& r : results) {
      r.outcome = PickOutcome::kPhysicsFailure;
      r.detail = "pile: " + pile.detail;
    }
    return set_wall_times();
  }

  if (observer_ != nullptr) observer_->OnPile(*pile.data);

  // 2.-3. The silhouette of the topmost part and its stable grasps, shared by every
  // criterion; the next part's (excluding those before) only when a criterion needs it.
  std::vector<SensedPart> parts;
  const auto stream = [&](std::uint64_t s) { return TrialStreamSeed(seed, index, s); };
  const auto sensed_at = [&](int k) -> const SensedPart& {
    return SensePart(*pile.data, stream, k, &parts);
  };

  // 4. Per criterion: rank, check landing zones, execute on a copy of the settled pile.
  for (size_t c = 0; c < criteria.size(); ++c) {
    const auto check_seed = [&](int k) {
      return TrialStreamSeed(seed, index,
                             kCheckSensorStream + c + kPartStride * static_cast<std::uint64_t>(k));
    };
    const auto prepare = [&]() { CopyDataInUse(*pick_model_, *pile.data, work_.get()); };
    if (sources[c] != nullptr) {
      // The same frame for every source: paired on the sensing as on the pile.
      PickWithSource(*sources[c], *pile.data, stream(kDepthCameraStream), prepare, work_.get(),
                     &results[c]);
      continue;
    }
    PickOnParts(sensed_at, *ranked[c], check_seed, prepare, work_.get(), &results[c]);
  }
  return set_wall_times();
}

CandidateEvaluation PickTrial::EvaluateAll(std::uint64_t seed, std::int64_t index,
                                           const std::vector<std::string>& criteria, int k) {
  if (k < 1)
    throw core::InputError("--evaluate-all: K must be at least 1, got " + std::to_string(k));
  const auto trial_start = Clock::now();
  ranking_seed_ = core::RankingSeed(seed, index);
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) {
    core::ThrowUnless(!IsGraspSourceName(name),
                      "--evaluate-all: '" + name +
                          "' is a grasp source, not a ranking criterion of the paper's grasps");
    ranked.push_back(&core::FindCriterion(name));
  }
  CandidateEvaluation out;
  PickTrialResult& common = out.common;
  const auto finish = [&]() {
    common.wall_time_s = Seconds(trial_start);
    return out;
  };

  PileResult pile = SettledPile(seed, index);
  const SparePile keep_pile(&pile, &spare_pile_);
  common.pile_status = PileStatusName(pile.status);
  common.pile_draws = pile.draw + 1;
  common.pile_discarded = pile.discarded;
  if (pile.status == PileStatus::kExploded) {
    common.outcome = PickOutcome::kPhysicsFailure;
    common.detail = "pile: " + pile.detail;
    return finish();
  }
  if (observer_ != nullptr) observer_->OnPile(*pile.data);

  // The parts as Run tries them: the first with a stable grasp and a target carries the
  // candidates.
  std::vector<SensedPart> parts;
  const auto stream = [&](std::uint64_t s) { return TrialStreamSeed(seed, index, s); };
  const SensedPart* chosen = nullptr;
  for (int p = 0; p < kMaxPartsTried && chosen == nullptr; ++p) {
    const SensedPart& sensed = SensePart(*pile.data, stream, p, &parts);
    Record(sensed, &common);
    if (sensed.silhouette.status == core::BreakpointStatus::kNoWorkpiece) return finish();
    if (sensed.grasps.empty()) continue;
    if (sensed.target < 0) {
      common.outcome = PickOutcome::kNoWorkpiece;
      common.detail = "the silhouette's origin lies on no part";
      continue;
    }
    chosen = &sensed;
    out.part = p;
  }
  if (chosen == nullptr) return finish();
  out.silhouette = chosen->normalized;
  out.grasps = chosen->grasps;

  const auto rank_start = Clock::now();
  const std::vector<bool> wanted = ScoreCandidates(ranked, k, &out);
  common.planning_time_s += Seconds(rank_start);
  ExecuteCandidates(*chosen, *pile.data, wanted, seed, index, &out);
  return finish();
}

std::vector<bool> PickTrial::ScoreCandidates(const std::vector<const core::Criterion*>& ranked,
                                             int k, CandidateEvaluation* out) {
  // Every criterion's scores, and its k best grasps not ruled out by known geometry.
  core::RankingContext context(out->silhouette, PlannerGrasper(scene_.scenario()));
  context.seed = ranking_seed_;
  std::vector<bool> wanted(out->grasps.size(), false);
  for (const core::Grasp& g : out->grasps) out->feasible.push_back(RuledOutByGeometry(g).empty());
  for (size_t c = 0; c < ranked.size(); ++c) {
    std::vector<double> scores;
    for (const core::Grasp& g : out->grasps) scores.push_back(ranked[c]->score(g, context));
    std::vector<size_t> order(out->grasps.size());
    for (size_t g = 0; g < order.size(); ++g) order[g] = g;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return scores[a] > scores[b]; });
    int taken = 0;
    for (size_t g : order) {
      if (taken == k) break;
      if (!out->feasible[g]) continue;
      wanted[g] = true;
      ++taken;
    }
    out->scores.push_back(std::move(scores));
  }
  return wanted;
}

void PickTrial::ExecuteCandidates(const SensedPart& chosen, const mjData& pile,
                                  const std::vector<bool>& wanted, std::uint64_t seed,
                                  std::int64_t index, CandidateEvaluation* out) {
  for (size_t g = 0; g < out->grasps.size(); ++g) {
    if (!wanted[g]) continue;
    CandidateOutcome candidate;
    candidate.grasp = static_cast<int>(g);
    PickTrialResult& r = candidate.result;
    r = out->common;
    r.grasp = out->grasps[g];
    CopyDataInUse(*pick_model_, pile, work_.get());
    LaserSensor checks(scene_.model(), *work_, scene_.scenario().sensor,
                       TrialStreamSeed(seed, index, kCandidateCheckStream + g),
                       GripperBodies(ids_));
    const std::optional<Admission> admission = CheckLanding(chosen, out->grasps[g], &checks);
    r.points += checks.stats().points;
    r.sensing_time_s += checks.stats().sensor_time;
    r.simulated_time_s += checks.stats().sensor_time;
    const auto start = Clock::now();
    if (admission) {
      candidate.admissible = true;
      Execute(chosen, out->grasps[g], *admission, work_.get(), &r);
    } else {
      r.outcome = PickOutcome::kNoGrasp;
      r.detail = "the landing zones are occupied";
    }
    r.wall_time_s = Seconds(start);
    out->candidates.push_back(std::move(candidate));
  }
}

PickTrialResult PickTrial::PickFrom(mjData* data, std::uint64_t stream_seed,
                                    const std::string& criterion) {
  const auto start = Clock::now();
  GraspSource* source = Source(criterion);
  const core::Criterion* ranked = source != nullptr ? nullptr : &core::FindCriterion(criterion);
  PickTrialResult r;
  r.criterion = criterion;
  r.pile_status = "settled";
  ranking_seed_ = Mix(stream_seed);  // a pick of a clearing run has no trial index
  if (const std::string why = Resettle(data); !why.empty()) {
    r.outcome = PickOutcome::kPhysicsFailure;
    r.detail = "pile under the pick physics: " + why;
    r.wall_time_s = Seconds(start);
    return r;
  }
  if (observer_ != nullptr) observer_->OnPile(*data);
  const auto stream = [&](std::uint64_t s) { return Mix(stream_seed + s); };
  if (source != nullptr) {
    PickWithSource(
        *source, *data, stream(kDepthCameraStream), [] {}, data, &r);
    r.wall_time_s = Seconds(start);
    return r;
  }
  std::vector<SensedPart> parts;
  const auto sensed_at = [&](int k) -> const SensedPart& {
    return SensePart(*data, stream, k, &parts);
  };
  const auto check_seed = [&](int k) {
    return Mix(stream_seed + kCheckSensorStream + kPartStride * static_cast<std::uint64_t>(k));
  };
  PickOnParts(
      sensed_at, *ranked, check_seed, [] {}, data, &r);
  r.wall_time_s = Seconds(start);
  return r;
}

nlohmann::ordered_json PartAttemptsToJson(const std::vector<PartAttempt>& attempts) {
  using nlohmann::ordered_json;
  ordered_json list = ordered_json::array();
  const auto or_null = [](const std::optional<double>& v) {
    return v ? ordered_json(*v) : ordered_json(nullptr);
  };
  for (const PartAttempt& a : attempts) {
    list.push_back({{"target_part", a.target_part},
                    {"target_model", a.target_model},
                    {"grasps_found", a.grasps_found},
                    {"result", a.result},
                    {"detail", a.detail},
                    {"grip_opening", or_null(a.grip_opening)},
                    {"aperture", or_null(a.aperture)}});
  }
  return list;
}

nlohmann::ordered_json PickTrialResultToJson(const PickTrialResult& r) {
  using nlohmann::ordered_json;
  const auto slip = [](const std::optional<PartInHand>& pose) {
    if (!pose) return ordered_json(nullptr);
    return ordered_json{{"mm", pose->slip_mm},
                        {"deg", pose->slip_deg},
                        {"p_HP", {pose->p_HP.x(), pose->p_HP.y(), pose->p_HP.z()}}};
  };
  ordered_json j;
  j["criterion"] = r.criterion;
  j["outcome"] = PickOutcomeName(r.outcome);
  j["detail"] = r.detail;
  const PickResult* e = r.execution ? &*r.execution : nullptr;
  j["slip_mm"] =
      e && e->after_transport ? ordered_json(e->after_transport->slip_mm) : ordered_json(nullptr);
  j["slip_deg"] =
      e && e->after_transport ? ordered_json(e->after_transport->slip_deg) : ordered_json(nullptr);
  j["slip"] = {{"after_close", e ? slip(e->after_close) : nullptr},
               {"after_lift", e ? slip(e->after_lift) : nullptr},
               {"after_transport", e ? slip(e->after_transport) : nullptr}};
  j["points"] = r.points;
  j["sensor_time_s"] = r.sensing_time_s;
  j["planning_time_s"] = r.planning_time_s;
  j["simulated_time_s"] = r.simulated_time_s;
  j["wall_time_s"] = r.wall_time_s;
  if (r.grasp) {
    const core::Grasp& g = *r.grasp;
    j["grasp"] = {{"type", core::GraspTypeName(g.type)},
                  {"center", {g.center.x(), g.center.y()}},
                  {"theta", g.theta},
                  {"aperture", g.aperture},
                  {"score", g.score}};
  } else if (r.planned_grasp) {
    const PlannedGrasp& g = *r.planned_grasp;
    const auto vec = [](const Eigen::Vector3d& v) { return ordered_json{v.x(), v.y(), v.z()}; };
    j["grasp"] = {{"type", "planned"},
                  {"position", vec(g.position_W)},
                  {"approach", vec(g.approach_W)},
                  {"closing", vec(g.closing_W)},
                  {"opening", g.opening},
                  {"score", g.score}};
  } else {
    j["grasp"] = nullptr;
  }
  j["pile_status"] = r.pile_status;
  j["pile_draws"] = r.pile_draws;
  j["pile_discarded"] = r.pile_discarded;
  j["grasps_found"] = r.grasps_found;
  j["grasps_skipped"] = r.grasps_skipped;
  j["parts_tried"] = r.parts_tried;
  j["target_part"] = r.target_part;
  j["target_model"] = r.target_model;
  j["origin"] = r.origin_W.allFinite()
                    ? ordered_json{r.origin_W.x(), r.origin_W.y(), r.origin_W.z()}
                    : ordered_json(nullptr);
  j["part_top_z"] = r.part_top_z;
  j["grip_z"] = r.grip_z;
  j["landing_max_z"] = r.landing_max_z;
  j["attempts"] = PartAttemptsToJson(r.attempts);
  if (e) {
    j["execution"] = {{"descent_stopped", e->descent_stopped},
                      {"tip_z_reached", e->tip_z_reached},
                      {"target_gripped", e->target_gripped},
                      {"grip_opening", e->grip_opening},
                      {"closing_push_mm", e->closing_push_mm},
                      {"closing_push_deg", e->closing_push_deg},
                      {"lifted_bodies", e->lifted_bodies},
                      {"table_bodies", e->table_bodies},
                      {"sim_time_s", e->sim_time},
                      {"steps", e->steps},
                      {"asleep_fraction", e->asleep_fraction}};
  }
  return j;
}

}  // namespace binpick::sim
