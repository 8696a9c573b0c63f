// Note on the pick pipeline. sim::PickTrial::Run settles a pile and picks once from it;
// what a clearing run needs is "pick once from this state", i.e.
//
//   PickTrialResult PickTrial::PickFrom(mjData* data, std::uint64_t stream_seed,
//                                       const std::string& criterion);
//
// (silhouette, grasps, ranking, landing checks and ExecutePick on `data`, in place).
// Until PickTrial offers it, PickOnce below assembles the same steps from the public
// pieces (LaserSensor, FollowBreakpoints, FindGrasps, RankGrasps, FingerLandingZones,
// DescentTipHeight, ExecutePick). Two constants of pick_trial.cc are repeated here
// (kMinInsertionFraction, kTopInset) and must stay equal to PickTrial's.
#include "sim/clearing_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/breakpoint_follower.h"
#include "core/errors.h"
#include "core/ranking.h"
#include "core/silhouette.h"
#include "sim/laser_sensor.h"
#include "sim/pick_execution.h"
#include "sim/pile.h"

namespace binpick::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// As in pick_trial.cc (see the note above).
constexpr double kMinInsertionFraction = 0.5;
constexpr double kTopInset = 0.003;

// Where parts leave the cell: a row on the ground, 20 m from the bin.
constexpr double kParkX = 20.0;
constexpr double kParkPitch = 1.0;

std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
// Independent streams from (seed, index, criterion, attempt, stream).
std::uint64_t StreamSeed(std::uint64_t seed, std::int64_t index, std::uint64_t criterion,
                         std::uint64_t attempt, std::uint64_t stream) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = Mix(seed + kGolden * static_cast<std::uint64_t>(index + 1));
  z = Mix(z + kGolden * (criterion + 1));
  z = Mix(z + kGolden * (attempt + 1));
  return Mix(z + kGolden * (stream + 1));
}
constexpr std::uint64_t kSilhouetteStream = 1;
constexpr std::uint64_t kBreakpointStream = 2;
constexpr std::uint64_t kCheckStream = 3;

Scene BuildCellScene(const Scenario& scenario) {
  const GripperMjcf gripper = BuildGripperMjcf(scenario.gripper);
  SceneExtras extras;
  extras.worldbody = gripper.worldbody;
  extras.actuator = gripper.actuator;
  extras.equality = gripper.equality;
  extras.contact = gripper.contact;
  extras.extra_bodies = 3;
  return Scene::Build(scenario, extras);
}

// The scene part whose geom a vertical ray down through xy meets first, or -1.
int PartUnder(const Scene& scene, const mjData& data, const core::Vec2& xy) {
  const mjModel& m = scene.model();
  const mjtNum origin[3] = {xy.x(), xy.y(), 10.0};
  const mjtNum down[3] = {0.0, 0.0, -1.0};
  mjtByte groups[mjNGROUP] = {};
  groups[kPartGeomGroup] = 1;
  int geom = -1;
  if (mj_ray(&m, &data, origin, down, groups, 0, -1, &geom) < 0.0 || geom < 0) return -1;
  const int body = m.geom_bodyid[geom];
  for (size_t i = 0; i < scene.parts().size(); ++i) {
    if (scene.parts()[i].body_id == body) return static_cast<int>(i);
  }
  return -1;
}

// Lowest world z of a part's geoms (mesh vertices; bounding spheres for other shapes).
double LowestPoint(const mjModel& m, const mjData& d, const ScenePart& part) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = part.first_geom; g < part.first_geom + part.geom_count; ++g) {
    const mjtNum* p = d.geom_xpos + 3 * g;
    const mjtNum* r = d.geom_xmat + 9 * g;
    const int mesh = m.geom_dataid[g];
    if (m.geom_type[g] == mjGEOM_MESH && mesh >= 0) {
      for (int v = 0; v < m.mesh_vertnum[mesh]; ++v) {
        const float* x = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + v);
        const double vx = x[0], vy = x[1], vz = x[2];
        lowest = std::min(lowest, p[2] + r[6] * vx + r[7] * vy + r[8] * vz);
      }
    } else {
      lowest = std::min(lowest, p[2] - m.geom_rbound[g]);
    }
  }
  return lowest;
}

// Moves part `part` to parking slot `slot` on the ground, at rest, same orientation.
void Park(const Scene& scene, mjData* d, int part, int slot) {
  const mjModel& m = scene.model();
  const ScenePart& p = scene.parts()[static_cast<size_t>(part)];
  const double lowest = LowestPoint(m, *d, p);
  mjtNum* q = d->qpos + p.qpos_adr;
  q[0] = kParkX + kParkPitch * slot;
  q[1] = 0.0;
  q[2] += 0.0005 - lowest;  // 0.5 mm above the ground
  for (int k = 0; k < 6; ++k) d->qvel[p.dof_adr + k] = 0.0;
  mj_forward(&m, d);
}

bool InBin(const Scenario& s, const core::Vec3& p) {
  return std::abs(p.x()) < 0.5 * s.bin.inner_size[0] &&
         std::abs(p.y()) < 0.5 * s.bin.inner_size[1] && p.z() > -0.01 && p.z() < s.bin.height;
}

// One pick from the current state of `data` (after mj_forward), executed in place.
PickTrialResult PickOnce(const Scene& scene, const GripperIds& ids, mjData* data,
                         const core::Criterion& criterion, const std::vector<int>& part_bodies,
                         std::uint64_t seed, std::int64_t index, std::uint64_t c,
                         std::uint64_t attempt) {
  const Scenario& scenario = scene.scenario();
  const GripperDef& gripper = scenario.gripper;
  const mjModel& model = scene.model();
  const std::vector<int> hidden = {ids.hand_body, ids.finger_body[0], ids.finger_body[1]};
  PickTrialResult r;
  r.criterion = criterion.name;
  r.pile_status = "settled";

  // The silhouette of the topmost part.
  LaserSensor sensor(model, *data, scenario.sensor,
                     StreamSeed(seed, index, c, attempt, kSilhouetteStream), hidden);
  core::SearchRegion region;
  const double hx = 0.5 * scenario.bin.inner_size[0];
  const double hy = 0.5 * scenario.bin.inner_size[1];
  region.min_W = core::Vec2(-hx, -hy);
  region.max_W = core::Vec2(hx, hy);
  region.floor_z = 0.0;
  region.interior_min_W = region.min_W;
  region.interior_max_W = region.max_W;
  const core::BreakpointResult silhouette =
      core::FollowBreakpoints(sensor, region, scenario.planner.silhouette,
                              StreamSeed(seed, index, c, attempt, kBreakpointStream));
  r.points = sensor.stats().points;
  r.sensing_time_s = r.simulated_time_s = sensor.stats().sensor_time;
  if (silhouette.status == core::BreakpointStatus::kNoWorkpiece) {
    r.outcome = PickOutcome::kNoWorkpiece;
    r.detail = silhouette.reason;
    return r;
  }

  // Grasps, ranked.
  const auto plan_start = Clock::now();
  const core::Grasper grasper = ToGrasper(gripper);
  std::vector<core::Grasp> grasps;
  core::Silhouette normalized;
  std::string plan_error;
  try {
    normalized = core::NormalizeSilhouette(silhouette.silhouette);
    grasps = core::FindGrasps(normalized, grasper);
    core::RankGrasps(criterion, core::RankingContext(normalized, grasper), &grasps);
  } catch (const core::InputError& e) {
    plan_error = e.what();  // a measured outline that crosses itself: nothing to plan on
  }
  r.planning_time_s = Seconds(plan_start);
  r.grasps_found = static_cast<int>(grasps.size());
  if (grasps.empty()) {
    r.outcome = PickOutcome::kNoGrasp;
    r.detail =
        plan_error.empty() ? "no stable grasp on the silhouette" : "silhouette: " + plan_error;
    return r;
  }
  const int target = PartUnder(scene, *data, silhouette.origin_W.head<2>());
  r.target_part = target;

  // Landing-zone checks on the best grasps.
  LaserSensor checks(model, *data, scenario.sensor,
                     StreamSeed(seed, index, c, attempt, kCheckStream), hidden);
  const auto height = [&checks](const core::Vec2& xy, double* max_z) {
    if (const auto p = checks.Measure(xy)) *max_z = std::max(*max_z, p->z());
  };
  const core::Grasp* chosen = nullptr;
  const int tries = std::min<int>(kMaxGraspsTried, static_cast<int>(grasps.size()));
  for (int g = 0; g < tries && chosen == nullptr; ++g) {
    const core::Grasp& grasp = grasps[static_cast<size_t>(g)];
    double top = -std::numeric_limits<double>::infinity();
    height(grasp.center, &top);
    for (const core::Segment2& contact : grasp.contacts) {
      const core::Vec2 mid = 0.5 * (contact.a + contact.b);
      const core::Vec2 inward = grasp.center - mid;
      const double length = inward.norm();
      height(length > kTopInset ? core::Vec2(mid + inward * (kTopInset / length)) : mid, &top);
    }
    if (!std::isfinite(top)) top = silhouette.origin_W.z();
    double landing = -std::numeric_limits<double>::infinity();
    for (const LandingZone& zone :
         FingerLandingZones(gripper, grasp.center, grasp.theta, grasp.aperture)) {
      for (const Eigen::Vector2d& xy : zone.SamplePoints()) height(xy, &landing);
    }
    if (!std::isfinite(landing)) landing = 0.0;
    if (DescentTipHeight(gripper, top, landing) >
        top - kMinInsertionFraction * gripper.insertion_depth) {
      ++r.grasps_skipped;
      continue;
    }
    chosen = &grasp;
    r.part_top_z = top;
    r.landing_max_z = landing;
  }
  r.points += checks.stats().points;
  r.sensing_time_s += checks.stats().sensor_time;
  r.simulated_time_s += checks.stats().sensor_time;
  if (chosen == nullptr) {
    r.outcome = PickOutcome::kNoGrasp;
    r.detail = "every tried grasp's landing zones were occupied";
    return r;
  }
  r.grasp = *chosen;
  if (target < 0) {
    r.outcome = PickOutcome::kNoWorkpiece;
    r.detail = "the silhouette's origin lies on no part";
    return r;
  }

  // Execute on the cell's state.
  PickRequest request;
  request.center_W = chosen->center;
  request.theta = chosen->theta;
  request.aperture = chosen->aperture;
  request.part_top_z = r.part_top_z;
  request.tip_z = DescentTipHeight(gripper, r.part_top_z, r.landing_max_z);
  request.target_body = scene.parts()[static_cast<size_t>(target)].body_id;
  request.part_bodies = part_bodies;
  request.rim_z = scenario.bin.height;
  request.floor_z = 0.0;
  r.execution = ExecutePick(model, data, ids, gripper, request);
  r.outcome = r.execution->outcome;
  r.detail = r.execution->detail;
  r.simulated_time_s += r.execution->sim_time;
  return r;
}

}  // namespace

const char* ClearingEndName(ClearingEnd end) {
  switch (end) {
    case ClearingEnd::kCleared:
      return "cleared";
    case ClearingEnd::kFailures:
      return "failures";
    case ClearingEnd::kPhysicsFailure:
      return "physics_failure";
  }
  return "unknown";
}

ClearingRun::ClearingRun(const Scenario& scenario)
    : scene_(BuildCellScene(scenario)),
      ids_(FindGripperIds(scene_.model())),
      work_(scene_.MakeData()) {}

std::vector<ClearingResult> ClearingRun::Run(std::uint64_t seed, std::int64_t index,
                                             const std::vector<std::string>& criteria,
                                             int max_failures) {
  core::ThrowUnless(max_failures >= 1,
                    "--clear: K must be >= 1, got " + std::to_string(max_failures));
  const auto run_start = Clock::now();
  std::vector<const core::Criterion*> ranked;
  for (const std::string& name : criteria) ranked.push_back(&core::FindCriterion(name));
  const mjModel& model = scene_.model();
  const Scenario& scenario = scene_.scenario();
  const int part_count = static_cast<int>(scene_.parts().size());

  std::vector<ClearingResult> results(criteria.size());
  PileResult pile = GeneratePile(scene_, seed, static_cast<int>(index));
  const double pile_time = Seconds(run_start);
  for (size_t c = 0; c < criteria.size(); ++c) {
    const auto criterion_start = Clock::now();
    ClearingResult& result = results[c];
    result.criterion = criteria[c];
    result.pile_status = PileStatusName(pile.status);
    if (pile.status == PileStatus::kExploded) {
      PickTrialResult failed;
      failed.criterion = criteria[c];
      failed.outcome = PickOutcome::kPhysicsFailure;
      failed.pile_status = result.pile_status;
      failed.detail = "pile: " + pile.detail;
      result.picks.push_back(failed);
      result.end = ClearingEnd::kPhysicsFailure;
      continue;
    }
    mj_copyData(work_.get(), &model, pile.data.get());
    mj_forward(&model, work_.get());
    std::vector<bool> parked(static_cast<size_t>(part_count), false);
    int slots = 0;
    // Parks every part that left the bin; returns the parts still in it.
    const auto tidy = [&]() {
      int in_bin = 0;
      for (int i = 0; i < part_count; ++i) {
        if (parked[static_cast<size_t>(i)]) continue;
        if (InBin(scenario, scene_.PartPosition(*work_, i))) {
          ++in_bin;
        } else {
          Park(scene_, work_.get(), i, slots++);
          parked[static_cast<size_t>(i)] = true;
        }
      }
      return in_bin;
    };
    result.parts_in_bin = tidy();
    int failures_in_a_row = 0;
    for (std::uint64_t attempt = 0;; ++attempt) {
      result.parts_left = tidy();
      if (result.parts_left == 0) {
        result.end = ClearingEnd::kCleared;
        break;
      }
      if (failures_in_a_row >= max_failures) {
        result.end = ClearingEnd::kFailures;
        break;
      }
      std::vector<int> bodies;
      for (int i = 0; i < part_count; ++i) {
        if (!parked[static_cast<size_t>(i)])
          bodies.push_back(scene_.parts()[static_cast<size_t>(i)].body_id);
      }
      PickTrialResult pick =
          PickOnce(scene_, ids_, work_.get(), *ranked[c], bodies, seed, index, c, attempt);
      pick.pile_status = result.pile_status;
      result.points += pick.points;
      result.simulated_time_s += pick.simulated_time_s;
      const PickOutcome outcome = pick.outcome;
      result.picks.push_back(std::move(pick));
      if (outcome == PickOutcome::kPhysicsFailure) {
        result.end = ClearingEnd::kPhysicsFailure;
        result.parts_left = tidy();
        break;
      }
      if (outcome == PickOutcome::kSuccess) {
        ++result.picked;
        failures_in_a_row = 0;
      } else {
        ++failures_in_a_row;
      }
    }
    // Wall time of this criterion's run, with an equal share of the pile's settling.
    result.wall_time_s =
        Seconds(criterion_start) + pile_time / static_cast<double>(criteria.size());
    for (PickTrialResult& pick : result.picks) pick.wall_time_s = -1.0;
    if (!result.picks.empty()) result.picks.front().wall_time_s = result.wall_time_s;
  }
  return results;
}

}  // namespace binpick::sim
